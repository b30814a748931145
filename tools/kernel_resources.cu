/// @file kernel_resources.cu
/// @brief Instantiates the solver's per-particle kernels, 2D and 3D, so that tools/kernel-resources.sh can read their
/// registers and stack frames from ptxas without building a problem. Not linked into anything.
///
/// A stack frame larger than the executor's own (24-40 B) means a local object lives in local memory: session 22 found
/// the two-phase strain pass at 96 B (a conditional that selected between a global and a record member's address),
/// which cost it 55 % on the H200 (docs/performance.md).
#include "gransph/core/backend.hpp"
#include "fluid_pressure.cuh"
#include "fluid_rates.cuh"
#include "two_phase_rates.cuh"
#include "two_phase_verlet.cuh"
#include "two_phase_walls.cuh"
#include "verlet_integrate.cuh"

namespace gransph {

template <int D>
void instantiate_kernels(kernels::FluidRates<D> fr, kernels::EosPressure<D> eos, kernels::AdamiWallState<D> adami,
                         kernels::VerletStep<D> vs, kernels::GranularStrain<D, true, true, true> strain,
                         kernels::GranularRates<D, true, true> rates, kernels::GranularWallsA<D, true> wa,
                         kernels::GranularWallsB<D, true> wb, kernels::GranularVerletStep<D, true> gv,
                         kernels::TwoPhaseState<D> state, kernels::GranularRates<D, true, true, 2> rates_strain,
                         kernels::GranularLaggedClosures<D, true, true, true> lagged,
                         kernels::GranularVerletStep<D, true, true, true, true> gv_closures,
                         kernels::GranularWalls<D, true> walls) {
  parallel_for_lanes("fluid_rates", 1, 1, fr);
  parallel_for("eos_pressure", 1, eos);
  parallel_for_lanes("adami_wall_state", 1, 1, adami);
  parallel_for("verlet_step", 1, vs);
  parallel_for_lanes("granular_strain", 1, 1, strain);
  parallel_for_lanes("granular_rates", 1, 1, rates);
  parallel_for_lanes("granular_walls_a", 1, 1, wa);
  parallel_for_lanes("granular_walls_b", 1, 1, wb);
  parallel_for("granular_verlet", 1, gv);
  parallel_for("two_phase_state", 1, state);
  parallel_for_lanes("granular_rates_strain", 1, 1, rates_strain);  // time.lagged_strain's rates pass
  parallel_for("granular_lagged_closures", 1, lagged);
  parallel_for("granular_verlet_closures", 1, gv_closures);  // time.lagged_strain's update
  parallel_for_lanes("granular_walls", 1, 1, walls);  // time.lagged_strain's walls, A and B in one walk
}

// Taking the specialisations' addresses instantiates them, and with them their kernels (the functors hold kernel
// objects without a default constructor, so they are parameters rather than built here).
[[maybe_unused]] auto* const kernels_2d = &instantiate_kernels<2>;
[[maybe_unused]] auto* const kernels_3d = &instantiate_kernels<3>;

}  // namespace gransph
