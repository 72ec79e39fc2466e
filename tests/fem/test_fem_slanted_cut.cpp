// Slanted periodic cut of the channel mesh: a tilted chain that meets every vertical line
// is meshed and solved, and the forces do not depend on where (or how slanted) the cut is.
// The Table 1 cell in SI units: a = 1.25 mm, L = 10 a, H = 20 a, chi = 1, coarse Q2.
#include "fem/magnetostatics.h"
#include "fem/mesh_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace magchain::fem;

namespace {

constexpr double a = 1.25e-3, L = 10 * a, H = 20 * a;

// N cylinders on a straight chain through (xc, H/2), tilted by `tilt` from H0 (along y),
// with `gap` between neighbouring surfaces.
ProblemDescription tilted_chain(double tilt, double gap, double xc, unsigned int n = 8) {
  ProblemDescription p;
  p.geometry = Geometry::channel;
  p.length = L;
  p.height = H;
  p.radius = a;
  p.susceptibility = {1.0};
  p.applied_field = 1.0;
  const double pitch = 2 * a + gap;
  for (unsigned int i = 0; i < n; ++i) {
    const double t = (i - 0.5 * (n - 1)) * pitch;
    p.centers.push_back({{xc + t * std::sin(tilt), 0.5 * H + t * std::cos(tilt)}});
  }
  return p;
}

// the largest clearance of a vertical cut x = x0 (x0 sampled finely)
double vertical_clearance(const ProblemDescription& p) {
  double best = -1e300;
  for (int k = 0; k < 10000; ++k) {
    double clearance = 1e300;
    for (const auto& c : p.centers) {
      const double dx = L * k / 10000 - c[0];
      clearance = std::min(clearance, std::abs(dx - L * std::round(dx / L)) - a);
    }
    best = std::max(best, clearance);
  }
  return best;
}

double max_force(const std::vector<Load>& loads) {
  double m = 0;
  for (const auto& l : loads)
    m = std::max(m, std::hypot(l.force_x, l.force_y));
  return m;
}

// max_i |F_i - G_i| / max_i |F_i|
double relative_difference(const std::vector<Load>& f, const std::vector<Load>& g) {
  double d = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    d = std::max(d, std::hypot(f[i].force_x - g[i].force_x, f[i].force_y - g[i].force_y));
  return d / max_force(f);
}

} // namespace

// Gaps 0.05 a, tilt 40 deg: the chain spans 9.2 a + 2 a > L in x, so only a slanted cut
// avoids it. Physics: the chain is point-symmetric about the cell centre (F_{N-1-i} =
// -F_i: no net force), the field turns it back towards H0 (counter-clockwise torque of
// the forces about the chain centre), and neighbours attract along the chain.
TEST(FESlantedCut, TiltedChainSolves) {
  const double tilt = 40 * M_PI / 180;
  const ProblemDescription p = tilted_chain(tilt, 0.05 * a, 0.5 * L);
  EXPECT_LT(vertical_clearance(p), 0); // every vertical line meets a cylinder
  const auto r = solve_magnetostatics(p, FEOptions());
  EXPECT_NEAR(r.periodic_cut_slope, std::tan(tilt), 0.01); // the cut runs along the chain
  const auto& f = r.loads;
  const double scale = max_force(f);
  EXPECT_GT(scale, 0.1 * p.mu0 * a); // mu0 H0^2 a
  double torque = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    // the mesh is not point-symmetric: equal to its discretisation error (measured 7e-5)
    EXPECT_NEAR(f[i].force_x, -f[7 - i].force_x, 5e-4 * scale) << i;
    EXPECT_NEAR(f[i].force_y, -f[7 - i].force_y, 5e-4 * scale) << i;
    const double dx = p.centers[i][0] - 0.5 * L, dy = p.centers[i][1] - 0.5 * H;
    torque += dx * f[i].force_y - dy * f[i].force_x;
  }
  EXPECT_GT(torque, 0.1 * scale * a);
  EXPECT_LT(f[7].force_x, 0); // the top cylinder is pulled back towards the vertical
  EXPECT_LT(f[7].force_x * std::sin(tilt) + f[7].force_y * std::cos(tilt), 0); // and inwards
}

// The same chain shifted by 0.37 L and 0.81 L (cylinders straddle x = 0): the cut moves
// with the cylinders (the same slope, x0 + shift), so the mesh is the translate of the
// first one and the forces agree to round-off and the CG tolerance (measured 1e-11).
TEST(FESlantedCut, ShiftedChainGivesSameForces) {
  const ProblemDescription p = tilted_chain(40 * M_PI / 180, 0.05 * a, 0.5 * L);
  const auto r0 = solve_magnetostatics(p, FEOptions());
  for (const double fraction : {0.37, 0.81}) {
    ProblemDescription q = p;
    for (auto& c : q.centers)
      c[0] = std::fmod(c[0] + fraction * L, L);
    const auto r1 = solve_magnetostatics(q, FEOptions());
    EXPECT_EQ(r0.periodic_cut_slope, r1.periodic_cut_slope);
    EXPECT_NEAR(std::remainder(r1.periodic_cut - r0.periodic_cut - fraction * L, L), 0, 1e-12 * L);
    EXPECT_EQ(r0.cells, r1.cells);
    const double d = relative_difference(r0.loads, r1.loads);
    std::printf("shift %.2f L: max |dF| / max |F| = %.3g\n", fraction, d);
    EXPECT_LT(d, 1e-8);
  }
}

// Gaps 0.05 a, tilt 30 deg: the chain spans 7.2 a + 2 a < L in x, so the vertical cut
// is taken; forcing a slanted one gives another mesh, and the same forces to the
// discretisation error of these coarse meshes.
TEST(FESlantedCut, VerticalAndSlantedCutsAgree) {
  const double tilt = 30 * M_PI / 180;
  const ProblemDescription p = tilted_chain(tilt, 0.05 * a, 0.5 * L);
  EXPECT_GT(vertical_clearance(p), 0.02 * a);
  FEOptions o;
  const auto vertical = solve_magnetostatics(p, o);
  o.force_slanted_cut = true;
  const auto slanted = solve_magnetostatics(p, o);
  EXPECT_EQ(vertical.periodic_cut_slope, 0.0);
  EXPECT_GT(std::abs(slanted.periodic_cut_slope), 0.3);
  const double d = relative_difference(vertical.loads, slanted.loads);
  std::printf("vertical vs slanted cut: max |dF| / max |F| = %.3g\n", d);
  EXPECT_LT(d, 2e-3); // measured 4.6e-4
}

// Mesh reuse across a slanted cut: a small rotation of the chain (0.2 deg: neighbours slide
// past each other by 0.14 of their gap) moves the mesh (the cut stays matched to its image)
// and agrees with a fresh mesh. (0.5 deg, a slide of 0.36 gaps, is regenerated; on the
// moved mesh it was 1.3e-4 off.)
TEST(FESlantedCut, MovedMeshAgreesWithFreshMesh) {
  const ProblemDescription p = tilted_chain(40 * M_PI / 180, 0.05 * a, 0.5 * L);
  const ProblemDescription q = tilted_chain(40.2 * M_PI / 180, 0.05 * a, 0.5 * L);
  MagnetostaticSolver solver(p, FEOptions());
  const auto first = solver.solve(p.centers);
  const auto moved = solver.solve(q.centers);
  EXPECT_FALSE(moved.remeshed) << moved.mesh_decision;
  const auto fresh = solve_magnetostatics(q, FEOptions());
  const double d = relative_difference(fresh.loads, moved.loads);
  std::printf("moved vs fresh mesh: max |dF| / max |F| = %.3g\n", d);
  EXPECT_LT(d, 2e-5); // measured 2.5e-6
  EXPECT_NE(first.periodic_cut_slope, 0.0);
}

// An irregularly staggered array (4 cylinders in each of 8 rows) meets every straight line
// up to 70 deg (the best cut would overlap a cylinder by 0.23 a): still rejected, with
// the same one-line error.
TEST(FESlantedCut, NoCutThroughADenseArrayIsRejected) {
  ProblemDescription p = tilted_chain(0, 0.05 * a, 0.5 * L);
  p.centers.clear();
  const double offset[8] = {0, 1.3, 0.4, 1.9, 0.9, 2.2, 0.2, 1.6};
  for (int row = 0; row < 8; ++row)
    for (int column = 0; column < 4; ++column)
      p.centers.push_back({{(2.5 * column + offset[row] + 0.5) * a, (1.6 + 2.4 * row) * a}});
  try {
    solve_magnetostatics(p, FEOptions());
    FAIL() << "no periodic cut exists, but the solve went on";
  } catch (const FEInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no periodic cut"), std::string::npos);
  }
}

// The steady Mn = 0.16 Table 1 chain (mean centres of a run, tilt 33 deg) spans the period
// to within 0.021 a: a vertical cut would pass that close to the end cylinders and squeeze
// the cells between (97 CG iterations, end-cylinder torques 3.5e-4 F a). The cut with more
// room is taken, and the mesh is a normal one. Physics: an isotropic circular cylinder's
// field energy does not depend on its orientation, so its magnetic torque is zero.
TEST(FESlantedCut, ChainSpanningThePeriodTakesTheRoomierCut) {
  ProblemDescription p = tilted_chain(0, a, 0.5 * L);
  p.centers = {{{1.27588518e-03, 5.06425150e-03}}, {{2.82293637e-03, 7.10948921e-03}},
               {{4.15804013e-03, 9.28826886e-03}}, {{5.56769009e-03, 1.14211025e-02}},
               {{6.93254894e-03, 1.35802977e-02}}, {{8.34203263e-03, 1.57132459e-02}},
               {{9.67664284e-03, 1.78923360e-02}}, {{1.12228581e-02, 1.99382596e-02}}};
  const double vertical = vertical_clearance(p);
  EXPECT_GT(vertical, 0.02 * a);
  EXPECT_LT(vertical, 0.03 * a);
  const PeriodicCut cut = choose_periodic_cut(p);
  EXPECT_NE(cut.slope, 0.0);
  EXPECT_GT(cut.clearance, 0.25 * a);

  const auto r = solve_magnetostatics(p, FEOptions{});
  EXPECT_NE(r.periodic_cut_slope, 0.0);
  EXPECT_LT(r.cg_iterations, 40u); // measured 18
  double torque = 0;
  for (const auto& l : r.loads)
    torque = std::max(torque, std::abs(l.torque));
  std::printf("largest torque / (max |F| a) = %.3g\n", torque / (max_force(r.loads) * a));
  EXPECT_LT(torque, 1e-4 * max_force(r.loads) * a); // measured 2.1e-5
}
