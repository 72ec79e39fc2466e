// Kernel normalisation, gradient consistency, and lattice moments at h = 1.3 dp.
#include "sph/kernel.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace magchain::sph;

namespace {
template <typename Kernel> double radial_integral(const Kernel& kernel, int power, bool gradient) {
  // 2 pi int_0^support f(r) r^(power+1) dr by Simpson's rule.
  const int n = 20000;
  const double b = kernel.support, dr = b / n;
  double sum = 0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr;
    const double f = gradient ? kernel.gradient_factor(r) * r : kernel.value(r); // dW/dr or W
    const double weight = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    sum += weight * f * std::pow(r, power + 1);
  }
  return 2 * M_PI * sum * dr / 3;
}
} // namespace

template <typename Kernel> class KernelTest : public ::testing::Test {};
using Kernels = ::testing::Types<WendlandC2, QuinticSpline>;
TYPED_TEST_SUITE(KernelTest, Kernels);

TYPED_TEST(KernelTest, IntegratesToOne) {
  const TypeParam kernel(0.37);
  EXPECT_NEAR(radial_integral(kernel, 0, false), 1.0, 1e-9);
}

TYPED_TEST(KernelTest, GradientMatchesFiniteDifference) {
  const double h = 0.5;
  const TypeParam kernel(h);
  for (double r = 0.05; r < kernel.support; r += 0.0731) {
    const double eps = 1e-6;
    const double fd = (kernel.value(r + eps) - kernel.value(r - eps)) / (2 * eps);
    EXPECT_NEAR(kernel.gradient_factor(r) * r, fd, 1e-6 * std::abs(fd) + 1e-9) << "r = " << r;
  }
  EXPECT_EQ(kernel.value(kernel.support * 1.0001), 0.0);
  EXPECT_EQ(kernel.gradient_factor(kernel.support * 1.0001), 0.0);
}

TYPED_TEST(KernelTest, SecondMomentOfGradientIsMinusIdentity) {
  // int (r . grad W) d^2r = -2 (divergence theorem), the moment the Morris operator relies on.
  const TypeParam kernel(1.0);
  EXPECT_NEAR(radial_integral(kernel, 1, true), -2.0, 1e-8);
}

TEST(KernelLattice, WendlandPartitionOfUnityOnSquareLattice) {
  // Discrete sums at h = 1.3 dp: close to, but not exactly, their continuous values.
  const double dp = 1.0;
  const WendlandC2 kernel(1.3 * dp);
  double sum_w = 0, grad_x = 0, moment_xx = 0, moment_xy = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double x = i * dp, y = j * dp, r = std::hypot(x, y);
      sum_w += dp * dp * kernel.value(r);
      if (r > 0) {
        grad_x += dp * dp * kernel.gradient_factor(r) * x;
        moment_xx += dp * dp * kernel.gradient_factor(r) * x * x;
        moment_xy += dp * dp * kernel.gradient_factor(r) * x * y;
      }
    }
  EXPECT_NEAR(sum_w, 1.0, 0.02);
  EXPECT_NEAR(grad_x, 0.0, 1e-14);    // symmetry
  EXPECT_NEAR(moment_xx, -1.0, 0.03); // 0.974: why the viscous operator is corrected
  EXPECT_NEAR(moment_xy, 0.0, 1e-14);
}
