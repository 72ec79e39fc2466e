// The cell-linked list against an all-pairs search with the periodic wrap in x.
#include "sph/cell_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace magchain::sph;

TEST(CellList, MatchesBruteForceIncludingPeriodicWrap) {
  const double length = 1.0, y_min = -0.2, y_max = 0.7, support = 0.13;
  std::mt19937 random(42);
  std::uniform_real_distribution<double> ux(0, length), uy(y_min, y_max);
  std::vector<double> x(1500), y(1500);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = ux(random);
    y[i] = uy(random);
  }
  // Some particles hugging the periodic boundary.
  for (int k = 0; k < 50; ++k) {
    x[k] = 1e-9 * k;
    x[50 + k] = length - 1e-9 * (k + 1);
  }
  CellList cells;
  cells.setup(length, y_min, y_max, support);
  std::vector<std::uint32_t> order;
  EXPECT_EQ(cells.build(x, y, order), 0u);
  std::vector<double> xs(x.size()), ys(y.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    xs[k] = x[order[k]];
    ys[k] = y[order[k]];
  }
  std::size_t pairs = 0, wrapped = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    std::set<std::size_t> found;
    cells.for_each_neighbour(xs[i], ys[i], cells.cell_of_particle(i), support * support, xs.data(),
                             ys.data(), i, [&](std::size_t j, double dx, double dy, double r2) {
                               found.insert(j);
                               EXPECT_NEAR(dx * dx + dy * dy, r2, 1e-15);
                               double expected_dx = xs[i] - xs[j];
                               expected_dx -= length * std::round(expected_dx / length);
                               EXPECT_NEAR(dx, expected_dx, 1e-12);
                               EXPECT_NEAR(dy, ys[i] - ys[j], 1e-15);
                             });
    std::set<std::size_t> brute;
    for (std::size_t j = 0; j < xs.size(); ++j) {
      if (j == i)
        continue;
      double dx = xs[i] - xs[j];
      dx -= length * std::round(dx / length);
      const double dy = ys[i] - ys[j];
      if (dx * dx + dy * dy < support * support) {
        brute.insert(j);
        if (std::abs(xs[i] - xs[j]) > length / 2)
          ++wrapped;
      }
    }
    ASSERT_EQ(found, brute) << "particle " << i;
    pairs += brute.size();
  }
  EXPECT_GT(pairs, 10000u);
  EXPECT_GT(wrapped, 100u); // the periodic wrap was exercised
}

TEST(CellList, CountsParticlesOutsideTheBand) {
  CellList cells;
  cells.setup(1.0, 0.0, 1.0, 0.3);
  std::vector<double> x{0.5, 0.5, 0.5}, y{0.5, -0.1, 1.5};
  std::vector<std::uint32_t> order;
  EXPECT_EQ(cells.build(x, y, order), 2u); // y = -0.1 below, y = 1.5 above the rows (to 1.05)
}

TEST(CellList, RejectsPeriodTooShort) {
  CellList cells;
  EXPECT_THROW(cells.setup(0.45, 0, 1, 0.2), std::invalid_argument); // 4 cells < 5
  EXPECT_NO_THROW(cells.setup(0.5, 0, 1, 0.2));
}
