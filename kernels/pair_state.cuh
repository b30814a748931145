/// @file pair_state.cuh
/// @brief What the neighbour loops read of a neighbour, packed per particle so that a pair costs a few wide loads
/// instead of one narrow load per field (numerics.pair_records).
///
/// Two-phase: the strain and rates passes read, for every neighbour b, its type, mass, density, pressure, phi_s and
/// both velocities: eight (2D) or ten (3D) numbers from seven arrays, each a separate load whose latency the loop
/// waits for. The state pass (TwoPhaseState) copies them into one 16-byte-aligned record per particle, which the loops
/// load whole (two 128-bit loads in 2D, in float). Single-phase: FluidPairState, written by EosPressure. The values
/// are copies, so every sum is the same to the bit. Walls are flagged by a negative mass: every scene gives a wall
/// particle the positive mass rho0 dp^D.
#pragma once

#include "gransph/core/vec.hpp"

namespace gransph::kernels {

/// One particle's record. The wall flag is the sign of the mass (walls store -m): one field less, and the mass of a
/// pair is |m| exactly.
template <int D>
struct alignas(16) PairState {
  real m;    ///< mass, negative for wall particles
  real rho;  ///< rho~ (walls: from the extrapolated pressure, rewritten by GranularWallsA)
  real p;    ///< fluid pressure (walls: rewritten by GranularWallsA)
  real phi;  ///< solid volume fraction (0 for walls)
  Vec<D, real> uf;  ///< fluid velocity (walls: the wall's own velocity; the no-slip ghosts are read apart)
  Vec<D, real> us;  ///< solid velocity (walls: unused)
  GRANSPH_INLINE bool wall() const { return m < real(0); }
  GRANSPH_INLINE real mass() const { return m < real(0) ? -m : m; }
};

/// The single-phase fluid's record (FluidRates, AdamiWallState): position, mass (negative for walls), density,
/// pressure, velocity, and the two quotients of the pair sums that depend on b alone, p/rho^2 and |m|/rho, computed
/// once per particle instead of once per pair (the same IEEE operations, so the sums keep their bits); 48 B in 2D and
/// 3D in float. The position comes first so that the Verlet-list loop (for_each_listed_record) reads a candidate's
/// position and the rest in one go: one wide load after the row's index instead of a position load, the distance test
/// and then the record (a dependent load fewer per candidate). Written by EosPressure for every particle after the
/// step's drift and sort; AdamiWallState rewrites an Adami wall's density and pressure (and the quotients) with
/// set_state.
template <int D>
struct alignas(16) FluidPairState {
  Vec<D, real> x;  ///< position (a copy of pos: the distance test gives the same r to the bit)
  real m;       ///< mass, negative for wall particles
  real rho;     ///< density
  real p;       ///< pressure
  real p_rho2;  ///< p / (rho rho)
  real vol;     ///< |m| / rho
  Vec<D, real> v;  ///< velocity (walls: the wall's own; the no-slip ghost is read apart)
  GRANSPH_INLINE bool wall() const { return m < real(0); }
  GRANSPH_INLINE real mass() const { return m < real(0) ? -m : m; }
  /// The record of a particle at `pos` of mass `mass` (negative for walls), density rho, pressure pr and velocity vel.
  static GRANSPH_INLINE FluidPairState make(const Vec<D, real>& pos, real mass, real density, real pr,
                                            const Vec<D, real>& vel) {
    FluidPairState s;
    s.x = pos;
    s.m = mass;
    s.v = vel;
    s.set_state(density, pr, mass < real(0) ? -mass : mass);
    return s;
  }
  /// Sets density and pressure and the quotients that follow from them; `abs_mass` is |m| (passed in, so that a
  /// pass that rewrites the record need not read it back first).
  GRANSPH_INLINE void set_state(real density, real pr, real abs_mass) {
    rho = density;
    p = pr;
    p_rho2 = pr / (density * density);
    vol = abs_mass / density;
  }
};

}  // namespace gransph::kernels
