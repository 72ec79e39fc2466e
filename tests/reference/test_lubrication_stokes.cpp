// The sub-grid lubrication film of sph/lubrication_force.h against Stokes flow: the loads of
// the same unit motions at the gap h0 = 0.03 a in the Table 1 channel
// (verification/reference/stokes_chain.h, solve_channel_resistance). The film's own
// constants and symmetries are tests/sph/test_lubrication.cpp; the full study, gaps 0.3 a
// to 0.003 a, is `./magchain verify lubrication` (verification/results/lubrication.md).
#include "sph/lubrication_force.h"
#include "verification/reference/stokes_chain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace magchain;

namespace {

constexpr double a = 0.00125, H = 0.025, L = 0.0125, pi = 3.14159265358979323846;

// The full Reynolds film (h_c = 1e30 m: nothing subtracted) of the gaps narrower than a (the
// far wall gaps, 7.9 a and more, dropped, as in the study): R (row-major 3N x 3N), drive.
struct Film {
  std::vector<double> R, drive;
  std::size_t n3 = 0;
  double r(std::size_t row, std::size_t column) const { return R[row * n3 + column]; }
};
Film film(const std::vector<std::array<double, 2>>& centers, double bottom_wall_velocity = 0) {
  sph::LubricationModel m;
  m.viscosity = 1;
  m.cutoff_gap = 1e30;
  m.minimum_gap = 1e-12;
  m.walls = true;
  std::vector<sph::LubricatedGap> gaps, narrow;
  sph::find_lubricated_gaps(centers, a, L, H, m, gaps);
  for (const auto& g : gaps)
    if (g.gap < a)
      narrow.push_back(g);
  Film f;
  f.n3 = 3 * centers.size();
  sph::assemble_lubrication(narrow, centers.size(), bottom_wall_velocity, 0, f.R, f.drive);
  return f;
}

reference::ChannelResistance stokes(const std::vector<std::array<double, 2>>& centers) {
  reference::ChainChannel channel;
  channel.radius = a;
  channel.height = H;
  channel.length = L;
  channel.viscosity = 1;
  channel.centers = centers;
  reference::StokesChainOptions o;
  o.stokes.degree = 2;
  o.stokes.refinements = 1;
  return reference::solve_channel_resistance(channel, o);
}

} // namespace

// Q2 with one refinement (the study's two refinements agree to 1e-4): the squeeze force of
// the vertical pair exceeds c_n by 5.3 % (its relative correction is O(h0/a), 1.74 h0/a),
// the sliding force c_t by 9.5 % (O((h0/a)^(1/2)): an O(1) outer-flow remainder of
// 1.73 eta U), with the film's signs. At the wall: approach +3.2 %, sliding -3.6 %, the
// force of the moving wall on the cylinder at rest -4.6 % (against `drive`); the Stokes
// resistance is symmetric (reciprocal theorem).
TEST(LubricationStokes, FilmAgainstStokesAtGap003) {
  const double h0 = 0.03 * a;
  const auto pair_centers = reference::vertical_chain_centers(2, a, h0, L, H);
  const auto pair = stokes(pair_centers);
  const Film pf = film(pair_centers);
  // lower (0) and upper (1) cylinder, F = -R q on the lower one. Squeeze: lower +e_y/2,
  // upper -e_y/2; the film resists with c_n (R = a/2).
  const double stokes_squeeze = -(0.5 * pair.volume[1][1] - 0.5 * pair.volume[1][4]);
  const double film_squeeze = -(0.5 * pf.r(1, 1) - 0.5 * pf.r(1, 4));
  EXPECT_NEAR(film_squeeze, -3 * std::sqrt(2.0) * pi * std::pow(0.5 * a / h0, 1.5),
              1e-12 * std::abs(film_squeeze));
  EXPECT_NEAR(stokes_squeeze / film_squeeze, 1.053, 0.003); // 1.05302
  // Sliding: lower -e_x/2, upper +e_x/2: the upper drags the lower along +x with c_t.
  const double stokes_sliding = -(-0.5 * pair.volume[0][0] + 0.5 * pair.volume[0][3]);
  const double film_sliding = -(-0.5 * pf.r(0, 0) + 0.5 * pf.r(0, 3));
  EXPECT_NEAR(film_sliding, pi * std::sqrt(a / h0), 1e-12 * film_sliding);
  EXPECT_NEAR(stokes_sliding / film_sliding, 1.095, 0.003); // 1.09521

  const std::vector<std::array<double, 2>> wall_center = {{{0.5 * L, a + h0}}};
  const auto wall = stokes(wall_center);
  const Film wf = film(wall_center, 1);
  EXPECT_NEAR(wall.volume[1][1] / wf.r(1, 1), 1.0317, 0.002); // approach, 1.03166
  EXPECT_NEAR(wall.volume[0][0] / wf.r(0, 0), 0.9636, 0.002); // sliding, 0.96363
  // The bottom wall at u_x = 1 m/s (generalized slot 3): F_x = -R_03 = +2 c_t, the drive.
  EXPECT_NEAR(wf.drive[0], 2 * pi * std::sqrt(2 * a / h0), 1e-12 * wf.drive[0]);
  EXPECT_NEAR(-wall.volume[0][3] / wf.drive[0], 0.954, 0.002); // 0.953992
  for (std::size_t l = 0; l < 5; ++l)
    for (std::size_t k = 0; k < l; ++k)
      EXPECT_NEAR(wall.volume[l][k], wall.volume[k][l],
                  1e-10 * std::sqrt(std::abs(wall.volume[l][l] * wall.volume[k][k])));
}
