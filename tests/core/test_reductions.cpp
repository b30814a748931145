// The reductions of the executor (include/gransph/core/algorithms.hpp): on the GPU our own two-kernel reduction
// (per-block partials, then one block), on the CPU Thrust's OpenMP one. Checked against host sums and maxima at
// sizes around the block size and the block-count cap, for the struct types of the solver (Sums, Maxima with NaN
// propagation), and the device-output form used by the conjugate gradients.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gransph/core/algorithms.hpp"
#include "gransph/core/buffer.hpp"
#include "gransph/core/maxima.hpp"

using namespace gransph;

namespace {

// Values with no simple pattern, exactly representable sums (multiples of 1/8 below 2^40).
GRANSPH_HD double value(index_t i) { return double((i * 7919u) % 1009u) * 0.125; }

struct Values {
  GRANSPH_HD double operator()(index_t i) const { return value(i); }
};
struct Three {
  GRANSPH_HD Sums<3> operator()(index_t i) const {
    Sums<3> s;
    s.v[0] = value(i);
    s.v[1] = 1;
    s.v[2] = -2 * value(i);
    return s;
  }
};
struct TwoMaxima {
  index_t nan_at;
  GRANSPH_HD Maxima<2> operator()(index_t i) const {
    Maxima<2> m;
    m.v[0] = value(i);
    m.v[1] = i == nan_at ? std::numeric_limits<double>::quiet_NaN() : -1.0;
    return m;
  }
};

const index_t kSizes[] = {0, 1, 255, 256, 257, 1000, 256 * 1024 - 1, 256 * 1024 + 3, 1000003};

}  // namespace

TEST(Reductions, SumsMatchTheHostSum) {
  for (index_t n : kSizes) {
    double expect = 0;
    for (index_t i = 0; i < n; ++i) expect += value(i);
    EXPECT_EQ(reduce_sum<double>(n, Values{}, 0.0), expect) << "n = " << n;
    const Sums<3> s = transform_reduce_index(n, Three{}, Sums<3>::zero(), SumOf<3>());
    EXPECT_EQ(s.v[0], expect) << "n = " << n;
    EXPECT_EQ(s.v[1], double(n)) << "n = " << n;
    EXPECT_EQ(s.v[2], -2 * expect) << "n = " << n;
  }
}

TEST(Reductions, MaximaMatchTheHostMaximumAndPropagateNaN) {
  for (index_t n : kSizes) {
    if (n == 0) continue;
    double expect = 0;
    for (index_t i = 0; i < n; ++i) expect = std::max(expect, value(i));
    EXPECT_EQ(reduce_max<double>(n, Values{}, 0.0), expect) << "n = " << n;
    const Maxima<2> clean = transform_reduce_index(n, TwoMaxima{n}, Maxima<2>::filled(0), MaxOf<2>());
    EXPECT_EQ(clean.v[0], expect);
    EXPECT_EQ(clean.v[1], 0.0);  // all -1: the identity 0 wins, as with an init counted once
    const Maxima<2> bad = transform_reduce_index(n, TwoMaxima{n / 2}, Maxima<2>::filled(0), MaxOf<2>());
    EXPECT_TRUE(std::isnan(bad.v[1])) << "n = " << n << ": a NaN must survive the reduction";
  }
}

TEST(Reductions, IntoDeviceMemoryGivesTheSameResult) {
  DeviceBuffer<Sums<3>> out;
  out.resize(2);
  for (index_t n : kSizes) {
    transform_reduce_index_into(n, Three{}, Sums<3>::zero(), SumOf<3>(), out.data() + 1);
    Sums<3> got;
    out.copy_out(&got, 1, 1);
    const Sums<3> ref = transform_reduce_index(n, Three{}, Sums<3>::zero(), SumOf<3>());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(got.v[k], ref.v[k]) << "n = " << n << ", component " << k;
  }
  Sums<3> none;
  EXPECT_THROW(out.copy_out(&none, 2, 1), std::out_of_range);
}

namespace {
// Reads the reduced result and writes a function of it: run as the epilogue, it must see the finished result.
struct DoubleTheResult {
  const Sums<3>* result;
  double* doubled;
  GRANSPH_HD void operator()(index_t) const { *doubled = 2 * result->v[0] + result->v[1]; }
};
}  // namespace

// The epilogue of a reduction into device memory (the dt choice of the solvers) runs once, after the result is
// written, at every size (on the GPU: in the last block of the one-pass kernel, which also resets its ticket, so
// the reductions that follow are right too).
TEST(Reductions, EpilogueSeesTheFinishedResult) {
  DeviceBuffer<Sums<3>> out;
  out.resize(1);
  DeviceBuffer<double> doubled;
  doubled.resize(1);
  for (int round = 0; round < 2; ++round) {
    for (index_t n : kSizes) {
      double expect = 0;
      for (index_t i = 0; i < n; ++i) expect += value(i);
      transform_reduce_index_into(n, Three{}, Sums<3>::zero(), SumOf<3>(), out.data(),
                                  DoubleTheResult{out.data(), doubled.data()});
      double got = -1;
      doubled.copy_out(&got, 0, 1);
      EXPECT_EQ(got, 2 * expect + double(n)) << "n = " << n << ", round " << round;
    }
  }
}
