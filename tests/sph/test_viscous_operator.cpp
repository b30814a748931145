// What the solid's shear term approximates. GranularRates (kernels/two_phase_rates.cuh) sums the Morris form
//   sum_b V_b eta_ab F_ab (u_a - u_b),   eta_ab = solid_pair_eta(eta_a, eta_b),
// which tends to div(eta grad u), not to the model's div(2 eta S) (docs/model-equations.md §8.5). For a linear velocity
// field u = A x, with eta varying in space, the two differ by div(eta grad u^T) = (A^T grad eta):
//   Morris:  A grad eta            tensor:  (A + A^T) grad eta   (A traceless)
// So in a pure extension the Morris form gives half of the tensor form's force, and in a shear over the floor it
// misses the vertical force d/dx(eta du/dz). docs/stability.md (session 27) names this as a candidate for the held
// deposit's creep. These tests pin the behaviour: they fail if the pair term changes without the docs.
#include <gtest/gtest.h>

#include <cmath>

#include "gransph/core/vec.hpp"
#include "gransph/sph/smoothing_kernels.hpp"
#include "two_phase_closures.cuh"

using namespace gransph;

namespace {
/// A g, or A^T g with `transpose`.
Vec<2, double> times(const double A[2][2], const Vec<2, double>& g, bool transpose) {
  Vec<2, double> v;
  for (int i = 0; i < 2; ++i) v[i] = transpose ? A[0][i] * g[0] + A[1][i] * g[1] : A[i][0] * g[0] + A[i][1] * g[1];
  return v;
}
/// The discrete shear term at a lattice particle at the origin (2D, Wendland, h = 1.5 dp): u_b = A x_b and
/// eta_b = eta0 + g . x_b.
Vec<2, double> morris_sum(const double A[2][2], double eta0, const Vec<2, double>& g) {
  const double dp = 1e-3;
  SmoothingKernel<2, double> K(KernelType::wendland_c2, 1.5 * dp);
  const int m = static_cast<int>(std::ceil(K.support() / dp)) + 1;
  const double V = dp * dp;
  Vec<2, double> sum = Vec<2, double>::zero();
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      if (i == 0 && j == 0) continue;
      Vec<2, double> xb;
      xb[0] = i * dp;
      xb[1] = j * dp;
      const double r = norm(xb);
      if (r >= K.support()) continue;
      const Vec<2, double> ub = times(A, xb, false);  // u_a = 0 at the origin
      const double eta_b = eta0 + dot(g, xb);
      const double eta_ab =
          static_cast<double>(kernels::solid_pair_eta(static_cast<real>(eta0), static_cast<real>(eta_b)));
      sum = sum + (Vec<2, double>::zero() - ub) * (V * eta_ab * K.F(r));
    }
  return sum;
}
}  // namespace

// A pile spreading: u = eps (x, -z), eta growing with depth (eta ~ mu p_s / |S|). The vertical force is A grad eta,
// half of the tensor form's 2 A grad eta.
TEST(SolidShearTerm, ExtensionGivesHalfTheTensorForm) {
  const double eps = 1e-3, eta0 = 100.0;
  const double A[2][2] = {{eps, 0}, {0, -eps}};
  Vec<2, double> g;
  g[0] = 0;
  g[1] = -2e3;  // eta falls 2 Pa s per mm upwards: a 10 % change over the support
  const Vec<2, double> got = morris_sum(A, eta0, g);
  const Vec<2, double> morris = times(A, g, false);
  const Vec<2, double> tensor = morris + times(A, g, true);
  EXPECT_NEAR(got[1] / morris[1], 1.0, 0.02) << "the Morris form: div(eta grad u)";
  EXPECT_NEAR(got[1] / tensor[1], 0.5, 0.01) << "half of div(2 eta S)";
  EXPECT_NEAR(got[0], 0.0, 1e-9 * std::fabs(morris[1]));
}

// A shear over the floor, u = (gamma z, 0), eta falling towards the toe (along x): the horizontal force of both forms
// is zero here, the tensor form's vertical force gamma d(eta)/dx is missing from the Morris form.
TEST(SolidShearTerm, ShearMissesTheVerticalForce) {
  const double gamma = 4e-3, eta0 = 100.0;
  const double A[2][2] = {{0, gamma}, {0, 0}};
  Vec<2, double> g;
  g[0] = -2e3;
  g[1] = 0;
  const Vec<2, double> got = morris_sum(A, eta0, g);
  const Vec<2, double> tensor = times(A, g, false) + times(A, g, true);
  ASSERT_GT(std::fabs(tensor[1]), 0.0);
  EXPECT_NEAR(got[1], 0.0, 0.02 * std::fabs(tensor[1])) << "no vertical force in the Morris form";
  EXPECT_NEAR(got[0], 0.0, 0.02 * std::fabs(tensor[1]));
  // With eta varying along z instead, the horizontal force gamma d(eta)/dz is the same in both forms.
  g[0] = 0;
  g[1] = -2e3;
  const Vec<2, double> got_z = morris_sum(A, eta0, g);
  const Vec<2, double> tensor_z = times(A, g, false) + times(A, g, true);
  EXPECT_NEAR(got_z[0] / tensor_z[0], 1.0, 0.02);
}
