// Square-array Rayleigh reference (verification/reference/multipole_lattice.cpp): lattice sums,
// the effective-permeability table of shared/reference/magnetics_references.md, Maxwell-Garnett
// and Keller's reciprocal theorem, and exponential convergence in the truncation order.
#include "verification/reference/multipole.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

using namespace magchain::reference;

namespace {
constexpr double pi = 3.14159265358979323846;

// Direct lattice sum sum'_{|p1|,|p2| <= extent} (p1 + i p2)^(-l), absolutely convergent l >= 3.
double direct_lattice_sum(int l, int extent) {
  std::complex<double> sum = 0;
  for (int p1 = -extent; p1 <= extent; ++p1)
    for (int p2 = -extent; p2 <= extent; ++p2)
      if (p1 != 0 || p2 != 0)
        sum += std::pow(std::complex<double>(p1, p2), -l);
  return sum.real();
}
} // namespace

TEST(SquareLattice, DipoleAndQuadrupoleSumsMatchRowByRowClosedForms) {
  // Row by row: sum_p1 (z - p1)^-2 = pi^2 csc^2(pi z), sum_p1 (z - p1)^-4 = pi^4 (csc^4 - 2/3
  // csc^2); at z = -i p2, csc^2 = -1/sinh^2(pi p2). So G_2 = pi^2/3 - 2 pi^2 sum 1/sinh^2(pi k)
  // and G_4 = pi^4/45 + 2 pi^4 sum (1/sinh^4 + (2/3)/sinh^2)(pi k).
  double g2 = pi * pi / 3, g4 = pi * pi * pi * pi / 45;
  for (int k = 1; k <= 20; ++k) {
    const double inverse_square = 1 / std::pow(std::sinh(pi * k), 2);
    g2 -= 2 * pi * pi * inverse_square;
    g4 += 2 * std::pow(pi, 4) * (inverse_square * inverse_square + 2.0 / 3 * inverse_square);
  }
  const std::vector<double> sums = square_lattice_sums(8);
  EXPECT_NEAR(sums[2], g2, 1e-14);
  EXPECT_NEAR(sums[4], g4, 1e-14);
  EXPECT_NEAR(sums[8], 3 * sums[4] * sums[4] / 7, 1e-13); // g3 = 0 recurrence, first step
  EXPECT_EQ(sums[6], 0);
}

TEST(SquareLattice, RecurrenceMatchesDirectSummation) {
  const std::vector<double> sums = square_lattice_sums(200);
  for (int l : {8, 12, 16, 20, 40, 100, 200}) {
    const double direct = direct_lattice_sum(l, 60);
    EXPECT_NEAR(sums[l], direct, 1e-12 * std::abs(direct)) << "l = " << l;
  }
  for (int l : {10, 14, 18, 22}) // l = 2 mod 4 vanish by four-fold symmetry
    EXPECT_NEAR(direct_lattice_sum(l, 30), 0, 1e-14);
  EXPECT_NEAR(sums[200], 4, 1e-12); // dominated by the four nearest points
}

TEST(SquareArray, ReproducesReferenceTable) {
  // shared/reference/magnetics_references.md: mu_eff/mu0, beta = mu/mu0 rows, f columns.
  const std::vector<double> betas = {2, 11, 101, 1001};
  const std::vector<double> fractions = {0.1, 0.3, 0.5, 0.7, 0.75};
  const double table[4][5] = {
      {1.0689658, 1.2222902, 1.4010255, 1.6153845, 1.6766999},
      {1.1818224, 1.6682000, 2.4620644, 4.2283543, 5.2156486},
      {1.2173984, 1.8361550, 2.9955870, 6.8428356, 10.911280},
      {1.2217370, 1.8577229, 3.0714122, 7.3682789, 12.535870},
  };
  double max_relative_error = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < betas.size(); ++i)
    for (std::size_t j = 0; j < fractions.size(); ++j) {
      const SquareArrayResult result = square_array_solve(betas[i], fractions[j]);
      const double relative_error = std::abs(result.effective_permeability / table[i][j] - 1);
      EXPECT_LT(relative_error, 1e-7)
          << "beta " << betas[i] << " f " << fractions[j] << ": " << result.effective_permeability;
      EXPECT_LT(result.last_change, 1e-12);
      max_relative_error = std::max(max_relative_error, relative_error);
      EXPECT_DOUBLE_EQ(square_array_effective_permeability(betas[i], fractions[j]),
                       result.effective_permeability);
    }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[square array table] 20 entries, max relative error %.2e (%.3f s)\n",
              max_relative_error, seconds);
}

TEST(SquareArray, DiluteLimitIsMaxwellGarnett) {
  // mu_eff = (1 + K f)/(1 - K f) + O(f^4); the dipole-only truncation is exactly that formula.
  for (double beta : {2.0, 1001.0}) {
    const double contrast = (beta - 1) / (beta + 1);
    for (double fraction : {1e-3, 1e-2}) {
      const double maxwell_garnett = (1 + contrast * fraction) / (1 - contrast * fraction);
      MultipoleOptions dipole_only;
      dipole_only.order = 1;
      EXPECT_NEAR(square_array_effective_permeability(beta, fraction, dipole_only), maxwell_garnett,
                  1e-14);
      const double full = square_array_effective_permeability(beta, fraction);
      EXPECT_NEAR(full, maxwell_garnett, (maxwell_garnett - 1) * 10 * std::pow(fraction, 3));
      EXPECT_GT(full, 1);
    }
  }
}

TEST(SquareArray, KellerReciprocalTheoremAndMonotonicity) {
  // Keller (1964): for a square array, mu_eff(beta) mu_eff(1/beta) = 1 exactly.
  for (double beta : {2.0, 11.0, 1001.0})
    for (double fraction : {0.3, 0.7, 0.75}) {
      const double product = square_array_effective_permeability(beta, fraction) *
                             square_array_effective_permeability(1 / beta, fraction);
      EXPECT_NEAR(product, 1, 1e-11) << "beta " << beta << " f " << fraction;
    }
  EXPECT_NEAR(square_array_effective_permeability(1, 0.5), 1, 1e-15);
  double previous = 1;
  for (double fraction : {0.1, 0.3, 0.5, 0.7, 0.75, 0.78}) {
    const double value = square_array_effective_permeability(101, fraction);
    EXPECT_GT(value, previous);
    EXPECT_LT(value, 101);
    previous = value;
  }
}

TEST(SquareArray, ErrorDecreasesExponentiallyWithTruncationOrder) {
  // beta = 1001, f = 0.75 (gap 0.047 a): error against order 301.
  MultipoleOptions options;
  options.order = 301;
  const double converged = square_array_effective_permeability(1001, 0.75, options);
  std::vector<double> errors;
  for (int order : {11, 21, 31, 41, 51}) {
    options.order = order;
    errors.push_back(
        std::abs(square_array_effective_permeability(1001, 0.75, options) / converged - 1));
  }
  for (std::size_t i = 1; i < errors.size(); ++i)
    EXPECT_LT(errors[i], 0.05 * errors[i - 1]);
  EXPECT_LT(errors.back(), 1e-10);
  std::printf("[convergence beta=1001 f=0.75] errors at orders 11..51: %.1e %.1e %.1e %.1e "
              "%.1e\n",
              errors[0], errors[1], errors[2], errors[3], errors[4]);
}

TEST(SquareArray, RejectsInvalidInput) {
  EXPECT_THROW(square_array_effective_permeability(2, 0.8), std::invalid_argument);
  EXPECT_THROW(square_array_effective_permeability(2, 0), std::invalid_argument);
  EXPECT_THROW(square_array_effective_permeability(-1, 0.3), std::invalid_argument);
}
