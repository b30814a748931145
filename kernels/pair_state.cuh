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

/// The single-phase fluid's record (FluidRates, AdamiWallState): mass (negative for walls), density, pressure and
/// velocity; 32 B in 2D and 3D in float. Written by EosPressure for every particle; AdamiWallState rewrites an
/// Adami wall's density and pressure.
template <int D>
struct alignas(16) FluidPairState {
  real m;    ///< mass, negative for wall particles
  real rho;  ///< density
  real p;    ///< pressure
  Vec<D, real> v;  ///< velocity (walls: the wall's own; the no-slip ghost is read apart)
  GRANSPH_INLINE bool wall() const { return m < real(0); }
  GRANSPH_INLINE real mass() const { return m < real(0) ? -m : m; }
};

}  // namespace gransph::kernels
