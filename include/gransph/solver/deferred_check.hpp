/// @file deferred_check.hpp
/// @brief The watchdog over a solver's current state where its last step left that check to the next step
/// (Numerics::end_check_in_dt): for the run loop and for problems that read the state between outputs; and the
/// run loop's advance to its next event.
#pragma once

#include <cstdint>

namespace gransph {

/// Checks the current state of `s` if its last step left the check to the next one (GranularSolver::check_deferred,
/// which throws NumericalError for a bad state); nothing for solvers that never defer it. Call as
/// check_deferred_state(s, 0) before anything reads the state to write it out, so that a state the watchdog would
/// stop is never written as if it were good. Cheap when already checked.
template <class S>
auto check_deferred_state(S& s, int) -> decltype(s.check_deferred(), void()) {
  s.check_deferred();
}
template <class S>
void check_deferred_state(S&, long) {}

/// Steps `s` until its clock reaches `horizon`, `max_steps` are done or keep_going() says stop (asked after every
/// step): GranularSolver::advance (which may launch steps ahead, Numerics::launch_ahead); one step for solvers
/// without it. Returns the steps made. Call as advance_solver(s, 0, ...).
template <class S, class F>
auto advance_solver(S& s, int, double horizon, std::uint64_t max_steps, F&& keep_going)
    -> decltype(s.advance(horizon, max_steps, keep_going)) {
  return s.advance(horizon, max_steps, keep_going);
}
template <class S, class F>
std::uint64_t advance_solver(S& s, long, double, std::uint64_t max_steps, F&&) {
  if (max_steps == 0) return 0;
  s.step();
  return 1;
}

}  // namespace gransph
