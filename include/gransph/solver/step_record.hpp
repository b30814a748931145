/// @file step_record.hpp
/// @brief The time step chosen where the state lives: the adaptive limits as a pure function shared by the host
/// and the device, the one-thread kernel that applies them to a reduction left in device memory, and what the
/// integration stages read their dt from.
///
/// With Numerics::dt_on_device a step makes one host round trip instead of two: the dt reduction and its choice
/// stay on the device (the stages read the dt there), and the host reads the chosen dt back together with the
/// end-of-step reduction (watchdog and skin check) in one copy. The arithmetic is the host's, in double, so both ways
/// give the same dt to the bit. A dt that collapses stops the stages (the state stays that of the step's start) and
/// is reported at the end of the step with the message the host path gives.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "gransph/core/backend.hpp"
#include "gransph/core/buffer.hpp"
#include "gransph/core/config.hpp"
#include "gransph/core/maxima.hpp"

namespace gransph {

/// Which limit set the time step (reported in the log).
enum class DtLimit { acoustic, force, viscous, fixed };
inline const char* to_string(DtLimit l) {
  switch (l) {
    case DtLimit::acoustic: return "acoustic CFL";
    case DtLimit::force: return "force";
    case DtLimit::viscous: return "viscous";
    case DtLimit::fixed: return "fixed";
  }
  return "?";
}

/// The time-step rule of Numerics, as plain numbers a kernel can take.
struct DtRule {
  double cfl_acoustic, cfl_force, cfl_viscous;  ///< C of h/(c+|u|), sqrt(h/|a|), h^2/nu
  double fixed_dt;                              ///< > 0: the step taken (the limits are still computed)
  double dt_min;                                ///< an adaptive dt below this (or not finite) stops the run
};

/// The time step from the acoustic (c), force (a) and viscous (nu) limits, or the fixed dt; shared by the solvers.
struct TimeStepChoice {
  double dt, dt_adaptive;
  DtLimit limit;
};

/// The limits of `rule` for the sound speed c, the largest speed, acceleration and viscosity; a pure function of
/// its arguments, the same on the host and the device.
GRANSPH_HD inline TimeStepChoice time_step_limits(const DtRule& rule, double h, double c, double vmax, double amax,
                                                  double numax) {
  const double inf = std::numeric_limits<double>::infinity();  // constexpr: usable in device code
  TimeStepChoice r{0, c + vmax > 0 ? rule.cfl_acoustic * h / (c + vmax) : inf, DtLimit::acoustic};
  const double dt_f = amax > 0 ? rule.cfl_force * sqrt(h / amax) : inf;
  const double dt_v = numax > 0 ? rule.cfl_viscous * h * h / numax : inf;
  if (dt_f < r.dt_adaptive) r = TimeStepChoice{0, dt_f, DtLimit::force};
  if (dt_v < r.dt_adaptive) r = TimeStepChoice{0, dt_v, DtLimit::viscous};
  // A NaN maximum (a non-finite speed, acceleration or viscosity somewhere) would drop out of the comparisons above
  // and leave the other limits to choose; it makes the adaptive dt NaN instead, which stops the run.
  if (!(c == c) || !(vmax == vmax) || !(amax == amax) || !(numax == numax)) r.dt_adaptive = c + vmax + amax + numax;
  if (rule.fixed_dt > 0) return TimeStepChoice{rule.fixed_dt, r.dt_adaptive, DtLimit::fixed};
  r.dt = r.dt_adaptive;
  return r;
}

/// The wave speed of a granular scene's acoustic limit: max(c0, cs) of the fluid's sound speed and the largest solid
/// wave speed, except that a NaN cs is returned (std::max(c0, NaN) is c0, which dropped a NaN wave speed out of the
/// limit; it now makes the dt NaN, as a NaN maximum does).
GRANSPH_HD inline double granular_wave_speed(double c0, double cs) { return (c0 < cs || !(cs == cs)) ? cs : c0; }

/// True when an adaptive choice must stop the run: below dt_min or not finite (x - x is 0 only for finite x).
GRANSPH_HD inline bool time_step_collapsed(const DtRule& rule, const TimeStepChoice& c) {
  return c.limit != DtLimit::fixed && (!(c.dt >= rule.dt_min) || !(c.dt - c.dt == 0));
}

/// The message of a collapsed time step (the solver throws it as a NumericalError).
inline std::string time_step_collapse_message(const DtRule& rule, const TimeStepChoice& c, std::uint64_t step,
                                              double time, const std::string& context) {
  std::ostringstream s;
  s << "time step collapsed to " << c.dt << " s (< dt_min " << rule.dt_min << " s) at step " << step << ", t = "
    << time << " s; active limit: " << to_string(c.limit) << " (" << context << ")";
  return s.str();
}

/// What a time-step choice saw, for the messages: the largest speed and acceleration, and in granular scenes the
/// largest viscosity and the solid wave speed.
inline std::string time_step_context(double vmax, double amax) {
  std::ostringstream s;
  s << "|u|max " << vmax << " m/s, |a|max " << amax << " m/s^2";
  return s.str();
}
inline std::string time_step_context(double vmax, double amax, double numax, double cs) {
  std::ostringstream s;
  s << time_step_context(vmax, amax) << ", nu max " << numax << " m^2/s, solid wave speed " << cs << " m/s";
  return s.str();
}

/// What one step leaves in device memory for the host to read in one copy at its end: the reduction the dt is
/// chosen from (K maxima: |u|^2, |a|^2 and, granular, the viscosity and the solid wave speed^2), the choice, and
/// the end-of-step reduction (watchdog and skin check).
template <int K>
struct StepRecord {
  Maxima<K> dt_maxima;
  Maxima<4> end;
  double dt, dt_adaptive;
  double vmax, amax, numax, c_solid;  ///< what the choice saw, for the messages
  int limit;                          ///< DtLimit
  /// 1: the dt collapsed, 2: held (end_of_step_failed), 3: held because the step before was (a step launched
  /// before that one's record was read, GranularSolver::advance); the stages did nothing
  int collapsed;

  TimeStepChoice choice() const { return TimeStepChoice{dt, dt_adaptive, static_cast<DtLimit>(limit)}; }
  /// What the choice saw (time_step_context): the fluid's two maxima, or the granular four.
  std::string context() const {
    return K >= 4 ? time_step_context(vmax, amax, numax, c_solid) : time_step_context(vmax, amax);
  }
};

/// True when an end-of-step reduction {bad, displacement^2, |u|^2, |u|^2 of the mixture} says that the run must stop:
/// a bad particle, or (speed_bound2 > 0) a mixture particle faster than sqrt(speed_bound2). Shared by the host's
/// watchdog and the device's hold (ChooseStepOnDevice::hold_on_failed_end), so both decide alike.
GRANSPH_HD inline bool end_of_step_failed(const Maxima<4>& end, double speed_bound2) {
  return !(end.v[0] == 0) || (speed_bound2 > 0 && !(end.v[3] <= speed_bound2));
}

/// One thread: the dt of `rule` from the reduction in rec->dt_maxima. K = 2 (fluid): sound speed c0 and the
/// viscosity nu given; K = 4 (granular): c = max(c0, solid wave speed) and nu the reduced maximum.
/// With hold_on_failed_end (the end-of-step check of the state this step starts from came in the same reduction,
/// into rec->end) a failed check holds the step: `collapsed` is set to 2, so its stages leave the state as it is and
/// the host reports the failure of that state.
template <int K>
struct ChooseStepOnDevice {
  StepRecord<K>* rec;
  DtRule rule;
  double h, c0, nu;
  bool hold_on_failed_end = false;
  double speed_bound2 = 0;  ///< with hold_on_failed_end: end_of_step_failed()'s bound (0: none)
  /// The record of the step before (a step launched before that one was read back), or null: a step after one that
  /// collapsed or was held is held too, so the state stays the one the host reports.
  const StepRecord<K>* previous = nullptr;
  /// Where the finished record is also written, in host memory the device can write (StepRecordBuffer::mirror), or
  /// null: the host then reads it without a copy in the stream (the record is whole here when the end-of-step check
  /// came in the same reduction).
  StepRecord<K>* mirror = nullptr;
  GRANSPH_HD void operator()(index_t) const {
    const Maxima<K>& m = rec->dt_maxima;
    const double vmax = sqrt(m.v[0]);
    const double amax = sqrt(m.v[1]);
    double numax = nu, cs = 0, c = c0;
    if constexpr (K >= 4) {
      numax = m.v[2];
      cs = sqrt(m.v[3]);
      c = granular_wave_speed(c0, cs);  // as the host path
    }
    const TimeStepChoice ch = time_step_limits(rule, h, c, vmax, amax, numax);
    rec->dt = ch.dt;
    rec->dt_adaptive = ch.dt_adaptive;
    rec->limit = static_cast<int>(ch.limit);
    rec->collapsed = time_step_collapsed(rule, ch) ? 1 : 0;
    if (hold_on_failed_end && end_of_step_failed(rec->end, speed_bound2)) rec->collapsed = 2;
    if (previous && previous->collapsed) rec->collapsed = 3;
    rec->vmax = vmax;
    rec->amax = amax;
    rec->numax = numax;
    rec->c_solid = cs;
    if (mirror) {
      *mirror = *rec;
#if defined(__CUDA_ARCH__)
      __threadfence_system();
#endif
    }
  }
};

/// A stage's time step: `host` (a dt chosen on the host), or `fraction` of the dt in the step record when the
/// device chose it (fraction 0.5 in the predictor); `skip()` when that choice collapsed.
struct StageDt {
  real host = 0;
  const double* device_dt = nullptr;  ///< &StepRecord::dt, or null
  const int* collapsed = nullptr;     ///< &StepRecord::collapsed, or null
  double fraction = 1;
  GRANSPH_HD bool skip() const { return collapsed && *collapsed; }
  GRANSPH_HD real value() const { return device_dt ? real(fraction * *device_dt) : host; }
};

/// The step records in device memory (two per solver: a step may be launched while the record of the one before is
/// still to be read, GranularSolver::advance) and the device addresses of their fields, for the reductions and kernels
/// that fill and read them without a host round trip. Slot s % 2 serves step s. A record is read back either at once
/// (read) or by an asynchronous copy queued behind the step (post) that the host waits for later (collect), so the
/// work queued after it runs meanwhile.
template <int K>
class StepRecordBuffer {
 public:
  static constexpr int kSlots = 2;
  StepRecordBuffer() : buf_(kSlots) {
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(
        cudaHostAlloc(reinterpret_cast<void**>(&host_), kSlots * sizeof(StepRecord<K>), cudaHostAllocMapped));
    for (auto& e : posted_) GRANSPH_CUDA_CHECK(cudaEventCreateWithFlags(&e, cudaEventDisableTiming));
#else
    host_ = new StepRecord<K>[kSlots];
#endif
    mirror_ = host_;
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaHostGetDevicePointer(reinterpret_cast<void**>(&mirror_), host_, 0));
#endif
    clear();
  }
  StepRecordBuffer(const StepRecordBuffer&) = delete;
  StepRecordBuffer& operator=(const StepRecordBuffer&) = delete;
  ~StepRecordBuffer() {
#if defined(GRANSPH_BACKEND_CUDA)
    for (auto& e : posted_) cudaEventDestroy(e);
    cudaFreeHost(host_);
#else
    delete[] host_;
#endif
  }
  /// Zeroes both records (no step collapsed, no dt): at the start and when the clock is set from a checkpoint.
  void clear() {
    StepRecord<K> z[kSlots];
    std::memset(static_cast<void*>(z), 0, sizeof z);
    buf_.copy_in(z, kSlots);
  }
  Maxima<K>* dt_maxima(int slot = 0) { return field<Maxima<K>>(slot, offsetof(StepRecord<K>, dt_maxima)); }
  Maxima<4>* end(int slot = 0) { return field<Maxima<4>>(slot, offsetof(StepRecord<K>, end)); }
  /// dt_maxima and end as one Maxima<K + 4> (they are adjacent), for a reduction that fills both in one pass.
  Maxima<K + 4>* dt_and_end_maxima(int slot = 0) {
    static_assert(offsetof(StepRecord<K>, end) == offsetof(StepRecord<K>, dt_maxima) + sizeof(Maxima<K>) &&
                      sizeof(Maxima<K>) + sizeof(Maxima<4>) == sizeof(Maxima<K + 4>),
                  "dt_maxima and end must be adjacent doubles");
    return field<Maxima<K + 4>>(slot, offsetof(StepRecord<K>, dt_maxima));
  }
  const double* dt(int slot = 0) { return field<double>(slot, offsetof(StepRecord<K>, dt)); }
  const int* collapsed(int slot = 0) { return field<int>(slot, offsetof(StepRecord<K>, collapsed)); }
  StepRecord<K>* data(int slot = 0) { return buf_.data() + slot; }
  /// A stage's dt, `fraction` of the step's: read from record `slot` when the device chose it (`from_record`), else
  /// `fraction` of the host's `host_dt`.
  StageDt stage_dt(double fraction, bool from_record, double host_dt, int slot = 0) {
    return from_record ? StageDt{real(0), dt(slot), collapsed(slot), fraction} : StageDt{real(fraction * host_dt)};
  }
  /// The whole record on the host (on the GPU it waits for all the work queued before it).
  StepRecord<K> read(int slot = 0) const {
    StepRecord<K> r;
    buf_.copy_out(&r, static_cast<std::size_t>(slot), 1);
    return r;
  }
  /// Queues the copy of record `slot` to the host behind the work queued so far (on the CPU: copies it now).
  void post(int slot) {
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMemcpyAsync(host_ + slot, buf_.data() + slot, sizeof(StepRecord<K>),
                                       cudaMemcpyDeviceToHost, 0));
    GRANSPH_CUDA_CHECK(cudaEventRecord(posted_[slot], 0));
#else
    host_[slot] = *data(slot);
#endif
  }
  /// Record `slot` in host memory that kernels may write (pinned, mapped: on the GPU its device address is the
  /// host's under unified addressing), for ChooseStepOnDevice::mirror.
  StepRecord<K>* mirror(int slot) { return mirror_ + slot; }
  /// Marks the point in the stream after which the kernels have written record `slot` into mirror(slot): collect()
  /// then waits for it, with no copy in the stream (on the CPU the kernels have written it already).
  void mark(int slot) {
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaEventRecord(posted_[slot], 0));
#else
    (void)slot;
#endif
  }
  /// The record that post(slot) copied (or the kernels wrote into mirror(slot) before mark(slot)), once that copy
  /// (and the work before it) is done; work queued after it goes on meanwhile.
  StepRecord<K> collect(int slot) const {
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaEventSynchronize(posted_[slot]));
#endif
    return host_[slot];
  }

 private:
  template <class T>
  T* field(int slot, std::size_t offset) {
    return reinterpret_cast<T*>(reinterpret_cast<char*>(buf_.data() + slot) + offset);
  }
  DeviceBuffer<StepRecord<K>> buf_;
  StepRecord<K>* host_ = nullptr;    // pinned on the GPU, so that post() is asynchronous
  StepRecord<K>* mirror_ = nullptr;  // host_ as the device addresses it
#if defined(GRANSPH_BACKEND_CUDA)
  cudaEvent_t posted_[kSlots]{};
#endif
};

}  // namespace gransph
