/// @file leaving_particle.hpp
/// @brief Test scenes that go bad in a known way: the watchdog's and the deferred check's tests.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gransph/solver/granular_scene.hpp"

namespace gransph::test_support {

/// Puts the topmost fluid (mixture) particle of `scene` just below the top of the domain, moving up at c0 / 2 (both
/// phases), so that it leaves the domain in the first step; returns its index.
template <int D>
std::size_t send_top_particle_out(GranularScene<D>& scene) {
  auto& parts = scene.particles;
  std::size_t top = 0;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts.type[i] == static_cast<std::uint8_t>(ParticleType::fluid) && parts.pos[i][D - 1] > parts.pos[top][D - 1])
      top = i;
  parts.pos[top][D - 1] = real(scene.domain.hi[D - 1] - 1e-5);
  parts.vel[top][D - 1] = real(0.5 * scene.model.eos.c0);
  if (!parts.vel_s.empty()) parts.vel_s[top] = parts.vel[top];
  return top;
}

}  // namespace gransph::test_support
