/// @file particles.hpp
/// @brief Structure-of-arrays particle storage on the device, allocated per scene features.
///
/// Every particle carries the phases of its scene (model-equations.md §8.2): it moves with the velocity `vel`
/// (the fluid velocity in two-phase scenes, the grain velocity in dry granular ones) and stores the apparent
/// density rho = phi_f * rho_f with a constant mass. Two-phase scenes add the solid velocity and the solid volume
/// Phi = phi_s V, whose conservative update keeps the total solid volume exact. Fields a scene does not use stay
/// unallocated.
#pragma once

#include <cstdint>
#include <vector>

#include "gransph/core/buffer.hpp"
#include "gransph/core/vec.hpp"
#include "gransph/neighbours/neighbour_search.hpp"
#include "gransph/solver/features.hpp"

namespace gransph {

/// Particle kinds; the value enters the sort key.
enum class ParticleType : std::uint8_t {
  fluid = 0,  ///< a moving (fluid or mixture) particle
  wall = 1,   ///< a fixed boundary particle
};

/// Host-side particle set used to build scenes, write frames and checkpoints.
template <int D>
struct HostParticles {
  std::vector<Vec<D, real>> pos, vel;
  std::vector<real> rho, mass, pressure;
  std::vector<std::uint8_t> type;
  std::vector<index_t> id;
  // Two-phase / granular fields (empty when the scene does not use them).
  std::vector<Vec<D, real>> vel_s;
  std::vector<real> solid_volume;  ///< Phi_a = phi_s,a V_a [m^3 in 3D, m^2 in 2D]
  /// Compensation of Phi's updates (Kahan): what the last additions failed to store, to be taken off the next one.
  /// Empty = zeros. In float a bed particle's Phi (~3e-6 m^2 at 2.5 mm) loses any increment below half its ulp, and
  /// the increments of a slowly settling bed are that small: without it the static bed lost 3.6e-3 of its grains in
  /// 10^6 steps.
  std::vector<real> solid_carry;
  /// Compensation of the position updates (Kahan), as solid_carry: in float a step u dt below half the ulp of x is
  /// lost (6e-8 m at x in [0.5, 1) m; u dt = 1e-8 m at 1 mm/s and dt 1e-5 s), and the slow flow then stands still in
  /// x while its density and velocity evolve: spurious motion that grows as dt falls. Empty = zeros.
  std::vector<Vec<D, real>> pos_carry;
  /// The same for the density (rho ~ 1000 kg/m^3 has an ulp of 6e-5 in float, and dt drho is a few ulp at
  /// dt = 1e-5 s: its rounding is a random walk of the pressure). Empty = zeros.
  std::vector<real> rho_carry;
  /// The leapfrog's level n - 1 (Numerics::integrator = verlet, kernels/verlet_integrate.cuh): velocity, density and
  /// its Kahan carry, and the lagged dissipative rates. Saved in checkpoints, so that a resumed run continues the
  /// leapfrog where it stopped (bit-identical); empty = absent (a fresh scene, or a midpoint run): the solver then
  /// starts with a forward Euler step.
  std::vector<Vec<D, real>> vel_prev, acc_diss_prev;
  std::vector<real> rho_prev, rho_carry_prev, drho_diss_prev;
  /// The two-phase leapfrog's level n - 1 of the solid (kernels/two_phase_verlet.cuh): velocity, Phi and its Kahan
  /// carry, the lagged dissipative solid acceleration. Empty = absent, as above.
  std::vector<Vec<D, real>> vel_s_prev, acc_s_diss_prev;
  std::vector<real> solid_prev, solid_carry_prev;
  /// time.lagged_strain (granular leapfrog): the strain-rate norms ||S_s|| and (two-phase with turbulence) ||S_f|| of
  /// the last rates pass, which the next step's closures use. Saved in checkpoints (bit-identical resume); empty =
  /// absent: the next evaluation runs the strain pass.
  std::vector<real> strain_s_prev, strain_f_prev;

  std::size_t size() const { return pos.size(); }
  /// Appends one particle; ids are assigned in order.
  void add(const Vec<D, real>& x, const Vec<D, real>& v, real density, real m, ParticleType t) {
    pos.push_back(x);
    vel.push_back(v);
    rho.push_back(density);
    mass.push_back(m);
    pressure.push_back(real(0));
    type.push_back(static_cast<std::uint8_t>(t));
    id.push_back(static_cast<index_t>(id.size()));
  }
};

/// Raw pointers to the device fields, passed by value into kernels.
template <int D>
struct ParticleView {
  index_t n;
  Vec<D, real>* pos;
  Vec<D, real>* vel;
  real* rho;
  real* mass;
  real* pressure;
  std::uint8_t* type;
  index_t* id;
  Vec<D, real>* acc;
  real* drho;
  Vec<D, real>* vel_ghost;  ///< wall particles: extrapolated no-slip velocity (Adami et al. 2012)
  Vec<D, real>* vel_s;      ///< solid velocity (granular scenes)
  real* solid_volume;       ///< Phi (two-phase scenes)
  real* solid_carry;        ///< Kahan compensation of Phi (two-phase scenes)
  Vec<D, real>* pos_carry;  ///< Kahan compensation of the positions (HostParticles::pos_carry)
  real* rho_carry;          ///< Kahan compensation of the density (HostParticles::rho_carry)
};

/// Device storage of one scene's particles. `Feat` decides which fields exist.
template <class Feat>
class ParticleStore {
 public:
  static constexpr int D = Feat::dim;

  /// Uploads a host particle set, allocating the fields the scene needs.
  void upload(const HostParticles<D>& h) {
    n_ = static_cast<index_t>(h.size());
    pos.upload(h.pos);
    vel.upload(h.vel);
    rho.upload(h.rho);
    mass.upload(h.mass);
    pressure.upload(h.pressure);
    type.upload(h.type);
    id.upload(h.id);
    acc.resize(n_);
    drho.resize(n_);
    vel_ghost.resize(n_);
    pos0.resize(n_);
    vel0.resize(n_);
    rho0.resize(n_);
    upload_or_zero(pos_carry, h.pos_carry, Vec<D, real>::zero());
    upload_or_zero(rho_carry, h.rho_carry, real(0));
    fill(acc, Vec<D, real>::zero());
    fill(drho, real(0));
    fill(vel_ghost, Vec<D, real>::zero());
    if constexpr (Feat::has_solid) {
      vel_s.upload(h.vel_s);
      vel_s0.resize(n_);
    }
    if constexpr (Feat::two_phase) {
      solid_volume.upload(h.solid_volume);
      solid_volume0.resize(n_);
      upload_or_zero(solid_carry, h.solid_carry, real(0));
    }
  }

  /// Copies the state to the host (for frames, checkpoints and tests).
  HostParticles<D> download() const {
    HostParticles<D> h;
    h.pos = pos.download();
    h.vel = vel.download();
    h.rho = rho.download();
    h.mass = mass.download();
    h.pressure = pressure.download();
    h.type = type.download();
    h.id = id.download();
    h.pos_carry = pos_carry.download();
    h.rho_carry = rho_carry.download();
    if constexpr (Feat::has_solid) h.vel_s = vel_s.download();
    if constexpr (Feat::two_phase) {
      h.solid_volume = solid_volume.download();
      h.solid_carry = solid_carry.download();
    }
    if (leapfrog_) {
      h.vel_prev = vel0.download();
      h.acc_diss_prev = acc_diss_prev.download();
      h.rho_prev = rho0.download();
      h.rho_carry_prev = rho_carry_prev.download();
      h.drho_diss_prev = drho_diss_prev.download();
      if constexpr (Feat::two_phase) {
        h.vel_s_prev = vel_s0.download();
        h.acc_s_diss_prev = acc_s_diss_prev.download();
        h.solid_prev = solid_volume0.download();
        h.solid_carry_prev = solid_carry_prev.download();
      }
    }
    if (strain_s_prev.allocated()) h.strain_s_prev = strain_s_prev.download();
    if (strain_f_prev.allocated()) h.strain_f_prev = strain_f_prev.download();
    return h;
  }

  ParticleView<D> view() {
    ParticleView<D> v{};
    v.n = n_;
    v.pos = pos.data();
    v.vel = vel.data();
    v.rho = rho.data();
    v.mass = mass.data();
    v.pressure = pressure.data();
    v.type = type.data();
    v.id = id.data();
    v.acc = acc.data();
    v.drho = drho.data();
    v.vel_ghost = vel_ghost.data();
    v.vel_s = vel_s.data();
    v.solid_volume = solid_volume.data();
    v.solid_carry = solid_carry.data();
    v.pos_carry = pos_carry.data();
    v.rho_carry = rho_carry.data();
    return v;
  }

  /// Allocates the leapfrog's fields (Numerics::integrator = verlet, kernels/verlet_integrate.cuh): level n - 1
  /// lives in vel0/rho0 (the midpoint scheme's predictor copies, unused by the leapfrog) and rho_carry_prev, the
  /// lagged dissipative rates in acc_diss_prev/drho_diss_prev, this step's in acc_diss/drho_diss. From here on the
  /// sort carries level n - 1 and the lagged rates with the particles. 8 (2D) or 10 (3D) more reals per particle;
  /// two-phase (kernels/two_phase_verlet.cuh) also the solid's level n - 1 in vel_s0/solid_volume0 and
  /// solid_carry_prev, and its lagged rates in acc_s_diss_prev/acc_s_diss (5 (2D) or 7 (3D) more).
  /// Returns true when `h` holds a level n - 1 (a leapfrog checkpoint), which is then uploaded.
  bool enable_leapfrog(const HostParticles<D>& h) {
    leapfrog_ = true;
    const std::size_t n = std::size_t(n_);
    bool has_prev = h.vel_prev.size() == n && h.acc_diss_prev.size() == n && h.rho_prev.size() == n &&
                    h.rho_carry_prev.size() == n && h.drho_diss_prev.size() == n;
    if constexpr (Feat::two_phase) {
      has_prev = has_prev && h.vel_s_prev.size() == n && h.acc_s_diss_prev.size() == n && h.solid_prev.size() == n &&
                 h.solid_carry_prev.size() == n;
      acc_s_diss.resize(n_);
      fill(acc_s_diss, Vec<D, real>::zero());
      upload_or_zero(vel_s0, has_prev ? h.vel_s_prev : std::vector<Vec<D, real>>{}, Vec<D, real>::zero());
      upload_or_zero(acc_s_diss_prev, has_prev ? h.acc_s_diss_prev : std::vector<Vec<D, real>>{},
                     Vec<D, real>::zero());
      upload_or_zero(solid_volume0, has_prev ? h.solid_prev : std::vector<real>{}, real(0));
      upload_or_zero(solid_carry_prev, has_prev ? h.solid_carry_prev : std::vector<real>{}, real(0));
    }
    acc_diss.resize(n_);
    drho_diss.resize(n_);
    fill(acc_diss, Vec<D, real>::zero());
    fill(drho_diss, real(0));
    upload_or_zero(vel0, has_prev ? h.vel_prev : std::vector<Vec<D, real>>{}, Vec<D, real>::zero());
    upload_or_zero(acc_diss_prev, has_prev ? h.acc_diss_prev : std::vector<Vec<D, real>>{}, Vec<D, real>::zero());
    upload_or_zero(rho0, has_prev ? h.rho_prev : std::vector<real>{}, real(0));
    upload_or_zero(rho_carry_prev, has_prev ? h.rho_carry_prev : std::vector<real>{}, real(0));
    upload_or_zero(drho_diss_prev, has_prev ? h.drho_diss_prev : std::vector<real>{}, real(0));
    return has_prev;
  }

  /// Allocates the lagged strain rates (time.lagged_strain): this evaluation's norms, written by the rates pass, and the
  /// last step's, which the closures read and the sort carries with the particles; the fluid's (`fluid`) only for
  /// two-phase scenes with turbulence. 2 (or 4) reals per particle. Returns true when `h` holds the last step's norms
  /// (a checkpoint of a run with the option), which are then uploaded.
  bool enable_lagged_strain(const HostParticles<D>& h, bool fluid) {
    const std::size_t n = std::size_t(n_);
    const bool has_prev = h.strain_s_prev.size() == n && (!fluid || h.strain_f_prev.size() == n);
    strain_s.resize(n_);
    fill(strain_s, real(0));
    upload_or_zero(strain_s_prev, has_prev ? h.strain_s_prev : std::vector<real>{}, real(0));
    if (fluid) {
      strain_f.resize(n_);
      fill(strain_f, real(0));
      upload_or_zero(strain_f_prev, has_prev ? h.strain_f_prev : std::vector<real>{}, real(0));
    }
    return has_prev;
  }
  /// The step is over: this evaluation's strain rates become the last step's (a swap; the new scratch is rewritten by
  /// the next rates pass before anything reads it).
  void advance_lagged_strain() {
    strain_s.swap(strain_s_prev);
    if (strain_f.allocated()) strain_f.swap(strain_f_prev);
  }

  /// Puts the particles in the order of the neighbour search's permutation (state fields only: rates and the
  /// predictor copies are recomputed after a sort; the leapfrog's earlier level is state and moves too).
  void reorder(const index_t* perm) {
    reorder_field(pos, tmp_vec_, perm);
    reorder_field(vel, tmp_vec_, perm);
    reorder_field(rho, tmp_real_, perm);
    reorder_field(mass, tmp_real_, perm);
    reorder_field(pressure, tmp_real_, perm);
    reorder_field(type, tmp_u8_, perm);
    reorder_field(id, tmp_idx_, perm);
    reorder_field(vel_ghost, tmp_vec_, perm);
    reorder_field(pos_carry, tmp_vec_, perm);
    reorder_field(rho_carry, tmp_real_, perm);
    if constexpr (Feat::has_solid) reorder_field(vel_s, tmp_vec_, perm);
    if constexpr (Feat::two_phase) {
      reorder_field(solid_volume, tmp_real_, perm);
      reorder_field(solid_carry, tmp_real_, perm);
    }
    if (leapfrog_) {
      reorder_field(vel0, tmp_vec_, perm);
      reorder_field(rho0, tmp_real_, perm);
      reorder_field(rho_carry_prev, tmp_real_, perm);
      reorder_field(acc_diss_prev, tmp_vec_, perm);
      reorder_field(drho_diss_prev, tmp_real_, perm);
      if constexpr (Feat::two_phase) {
        reorder_field(vel_s0, tmp_vec_, perm);
        reorder_field(solid_volume0, tmp_real_, perm);
        reorder_field(solid_carry_prev, tmp_real_, perm);
        reorder_field(acc_s_diss_prev, tmp_vec_, perm);
      }
    }
    reorder_field(strain_s_prev, tmp_real_, perm);  // (absent unless enable_lagged_strain)
    reorder_field(strain_f_prev, tmp_real_, perm);
  }

  index_t size() const { return n_; }

  DeviceBuffer<Vec<D, real>> pos, vel, acc, vel_ghost, pos0, vel0, pos_carry;
  DeviceBuffer<real> rho, mass, pressure, drho, rho0, rho_carry;
  DeviceBuffer<std::uint8_t> type;
  DeviceBuffer<index_t> id;
  DeviceBuffer<Vec<D, real>> vel_s, vel_s0;        // allocated only when Feat::has_solid
  DeviceBuffer<real> solid_volume, solid_volume0, solid_carry;  // allocated only when Feat::two_phase
  DeviceBuffer<Vec<D, real>> acc_diss, acc_diss_prev;           // allocated only by enable_leapfrog()
  DeviceBuffer<real> drho_diss, drho_diss_prev, rho_carry_prev;  // allocated only by enable_leapfrog()
  DeviceBuffer<Vec<D, real>> acc_s_diss, acc_s_diss_prev;  // allocated only by enable_leapfrog(), two-phase
  DeviceBuffer<real> solid_carry_prev;                      // allocated only by enable_leapfrog(), two-phase
  DeviceBuffer<real> strain_s, strain_s_prev, strain_f, strain_f_prev;  // only by enable_lagged_strain()

 private:
  /// A field that may be absent on the host (an older checkpoint, a fresh scene): uploaded, or n_ zeros.
  template <class T>
  void upload_or_zero(DeviceBuffer<T>& f, const std::vector<T>& host, const T& zero) {
    if (host.size() == std::size_t(n_)) {
      f.upload(host);
    } else {
      f.resize(n_);
      fill(f, zero);
    }
  }
  template <class T>
  void reorder_field(DeviceBuffer<T>& f, DeviceBuffer<T>& tmp, const index_t* perm) {
    if (!f.allocated()) return;
    tmp.resize(f.size());
    gather(perm, f.data(), tmp.data(), n_);
    f.swap(tmp);
  }
  index_t n_ = 0;
  bool leapfrog_ = false;
  DeviceBuffer<Vec<D, real>> tmp_vec_;
  DeviceBuffer<real> tmp_real_;
  DeviceBuffer<std::uint8_t> tmp_u8_;
  DeviceBuffer<index_t> tmp_idx_;
};

}  // namespace gransph
