/// @file deferred_check.hpp
/// @brief The watchdog over a solver's current state where its last step left that check to the next step
/// (Numerics::end_check_in_dt): for the run loop and for problems that read the state between outputs.
#pragma once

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

}  // namespace gransph
