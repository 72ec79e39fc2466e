// The sub-grid lubrication film (sph/lubrication_force.h): Reynolds' constants by
// quadrature of the film flow, conservation and frame invariance of the pair resistance,
// the cut-off, a moving wall, and the implicit body update of a stiff film.
#include "sph/lubrication_force.h"
#include "sph/rigid_cylinders.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace magchain::sph;

namespace {
constexpr double a = 0.00125; // cylinder radius [m]
constexpr double eta = 0.8;   // viscosity [Pa s]

// int f(h(x)) dx over the parabolic film h = h0 + x^2/(2R), by x = sqrt(2 R h0) tan(theta)
// (midpoint rule in theta on (-pi/2, pi/2): smooth, so the error is far below the tests').
template <class F> double film_integral(double h0, double R, F f) {
  const int n = 20000;
  const double scale = std::sqrt(2.0 * R * h0), dtheta = M_PI / n;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double theta = -0.5 * M_PI + (k + 0.5) * dtheta;
    const double x = scale * std::tan(theta), c = std::cos(theta);
    sum += f(x, h0 + x * x / (2.0 * R)) * scale / (c * c) * dtheta;
  }
  return sum;
}

LubricationModel full_reynolds() { // no cut-off subtraction: the leading-order film itself
  LubricationModel m;
  m.viscosity = eta;
  m.cutoff_gap = 1e30;
  m.minimum_gap = 1e-15;
  m.walls = false; // the walls are far, but an infinite cut-off would reach them
  return m;
}

// Fixed-size Eigen only (no heap blocks: sph/CMakeLists.txt on Eigen's alignment).
using Pair = Eigen::Matrix<double, 6, 1>;
using Single = Eigen::Matrix<double, 3, 1>;

// The film's load drive - R q on N = q.size() / 3 cylinders, and R itself.
template <int N3>
Eigen::Matrix<double, N3, 1>
loads(const std::vector<LubricatedGap>& gaps, const Eigen::Matrix<double, N3, 1>& q,
      double bottom = 0, double top = 0, Eigen::Matrix<double, N3, N3>* resistance_out = nullptr) {
  std::vector<double> R, drive;
  assemble_lubrication(gaps, N3 / 3, bottom, top, R, drive);
  const Eigen::Matrix<double, N3, N3> resistance =
      Eigen::Map<const Eigen::Matrix<double, N3, N3, Eigen::RowMajor>>(R.data());
  if (resistance_out)
    *resistance_out = resistance;
  return Eigen::Map<const Eigen::Matrix<double, N3, 1>>(drive.data()) - resistance * q;
}

std::vector<double> as_vector(const Single& q) {
  return {q(0), q(1), q(2)};
}
} // namespace

TEST(Lubrication, SqueezeCoefficientIsReynoldsFilmIntegral) {
  // Squeeze at rate V: q = V x, p' = -12 eta V x / h^3, F = int p dx = int 12 eta V x^2/h^3.
  for (double R : {a, 0.5 * a})
    for (double h0 : {1e-3 * a, 1e-2 * a}) {
      const double force =
          film_integral(h0, R, [](double x, double h) { return 12.0 * eta * x * x / (h * h * h); });
      EXPECT_NEAR(reynolds_gap_resistance(eta, R, h0).normal / force, 1.0, 1e-6);
    }
}

TEST(Lubrication, TangentialDissipationIsReynoldsFilmIntegral) {
  // Surfaces sliding at U1, U2 over a steady film: flux q = (U1 + U2)/2 I2/I3, the
  // dissipation int eta (U1 - U2)^2 / h + h^3 p'^2 / (12 eta) equals 2 c_t (U1^2 + U2^2).
  const double R = 0.5 * a, h0 = 3e-3 * a;
  const double i2 = film_integral(h0, R, [](double, double h) { return 1.0 / (h * h); });
  const double i3 = film_integral(h0, R, [](double, double h) { return 1.0 / (h * h * h); });
  for (auto [u1, u2] : {std::pair{1.0, 0.0}, {0.3, -0.7}, {0.5, 0.5}}) {
    const double q = 0.5 * (u1 + u2) * i2 / i3;
    const double dissipation = film_integral(h0, R, [&](double, double h) {
      const double dpdx = 12.0 * eta * (0.5 * (u1 + u2) * h - q) / (h * h * h);
      return eta * (u1 - u2) * (u1 - u2) / h + h * h * h * dpdx * dpdx / (12.0 * eta);
    });
    const double c_t = reynolds_gap_resistance(eta, R, h0).tangential;
    EXPECT_NEAR(2.0 * c_t * (u1 * u1 + u2 * u2) / dissipation, 1.0, 1e-6);
  }
}

TEST(Lubrication, PairConservesMomentumAndIsFrameInvariant) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double L = 0.0125, H = 0.025;
  for (int trial = 0; trial < 5; ++trial) {
    const double angle = M_PI * unit(random), gap = 0.05 * a * (1.5 + unit(random));
    const double d = 2 * a + gap;
    // Across the periodic boundary: the first centre near x = 0, the second near x = L.
    const std::vector<std::array<double, 2>> centers = {
        {{0.2 * a, 0.5 * H}}, {{0.2 * a - d * std::cos(angle) + L, 0.5 * H - d * std::sin(angle)}}};
    std::vector<LubricatedGap> gaps;
    find_lubricated_gaps(centers, a, L, H, full_reynolds(), gaps);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_NEAR(gaps[0].gap, gap, 1e-12);
    Pair q;
    for (int k = 0; k < 6; ++k)
      q(k) = unit(random) * (k % 3 == 2 ? 10.0 : 0.01);
    Eigen::Matrix<double, 6, 6> R;
    const Pair f = loads<6>(gaps, q, 0, 0, &R);
    const double scale = f.cwiseAbs().maxCoeff();
    EXPECT_NEAR(f(0) + f(3), 0.0, 1e-12 * scale); // Newton's third law
    EXPECT_NEAR(f(1) + f(4), 0.0, 1e-12 * scale);
    // Angular momentum about the first centre: T1 + T2 + (x2 - x1) x F2 = 0.
    const double rx = -d * std::cos(angle), ry = -d * std::sin(angle);
    EXPECT_NEAR(f(2) + f(5) + rx * f(4) - ry * f(3), 0.0, 1e-12 * scale * a);
    // Dissipative: the film does negative work, and R is symmetric positive semi-definite.
    EXPECT_LT(f.dot(q), 0.0);
    EXPECT_LT((R - R.transpose()).norm(), 1e-12 * R.norm());
    using Resistance = Eigen::Matrix<double, 6, 6>;
    const double smallest_eigenvalue =
        Eigen::SelfAdjointEigenSolver<Resistance>(R).eigenvalues().minCoeff();
    EXPECT_GT(smallest_eigenvalue, -1e-12 * R.norm());
    // A common translation, and a rigid rotation of the pair about its mid-point, exert none.
    Pair rigid;
    const double omega = 3.0, ux = 0.02, uy = -0.01;
    rigid << ux - omega * (-0.5 * ry), uy + omega * (-0.5 * rx), omega, //
        ux - omega * (0.5 * ry), uy + omega * (0.5 * rx), omega;
    EXPECT_LT(loads<6>(gaps, rigid).norm(), 1e-9 * f.norm());
  }
}

TEST(Lubrication, SqueezeAndSlidingHaveTheReynoldsMagnitudes) {
  // Two cylinders one above the other, gap h0: approaching at V, the film pushes them apart
  // with c_n V; sliding past each other at U (no rotation), the film drags them with c_t U.
  const double h0 = 0.02 * a, L = 0.0125, H = 0.025;
  const std::vector<std::array<double, 2>> centers = {{{0.5 * L, 0.5 * H + a + 0.5 * h0}},
                                                      {{0.5 * L, 0.5 * H - a - 0.5 * h0}}};
  std::vector<LubricatedGap> gaps;
  find_lubricated_gaps(centers, a, L, H, full_reynolds(), gaps);
  ASSERT_EQ(gaps.size(), 1u);
  const GapResistance c = reynolds_gap_resistance(eta, 0.5 * a, h0);
  Pair squeeze, slide;
  squeeze << 0, -0.5, 0, 0, 0.5, 0; // approach at V = 1 m/s
  slide << 0.5, 0, 0, -0.5, 0, 0;   // top at +1/2, bottom at -1/2: U = 1 m/s
  const Pair fs = loads<6>(gaps, squeeze), ft = loads<6>(gaps, slide);
  EXPECT_NEAR(fs(1), c.normal, 1e-9 * c.normal); // the top one pushed up
  EXPECT_NEAR(ft(0), -c.tangential, 1e-9 * c.tangential);
  EXPECT_NEAR(fs(0), 0.0, 1e-12 * c.normal);
  EXPECT_NEAR(ft(1), 0.0, 1e-12 * c.tangential);
}

TEST(Lubrication, FilmOnlyBelowTheCutOffAndContinuousThere) {
  LubricationModel m = full_reynolds();
  m.cutoff_gap = 0.1 * a;
  m.minimum_gap = 0.001 * a;
  EXPECT_EQ(subgrid_gap_resistance(m, a, 0.1 * a).normal, 0.0);
  EXPECT_EQ(subgrid_gap_resistance(m, a, 0.2 * a).tangential, 0.0);
  const GapResistance just_below = subgrid_gap_resistance(m, a, 0.1 * a * (1 - 1e-8));
  EXPECT_LT(just_below.normal, 1e-6 * reynolds_gap_resistance(eta, a, 0.1 * a).normal);
  // Frozen below h_min, and the sub-grid part is the Reynolds film less its value at h_c.
  EXPECT_EQ(subgrid_gap_resistance(m, a, 1e-6 * a).normal,
            subgrid_gap_resistance(m, a, 0.001 * a).normal);
  EXPECT_NEAR(subgrid_gap_resistance(m, a, 0.01 * a).normal,
              reynolds_gap_resistance(eta, a, 0.01 * a).normal -
                  reynolds_gap_resistance(eta, a, 0.1 * a).normal,
              1e-9 * reynolds_gap_resistance(eta, a, 0.01 * a).normal);
  std::vector<LubricatedGap> gaps;
  find_lubricated_gaps({{{0.005, 0.0125}}, {{0.005 + 2.2 * a, 0.0125}}}, a, 0.0125, 0.025, m, gaps);
  EXPECT_TRUE(gaps.empty()) << "gap 0.2 a is above the cut-off 0.1 a";
}

TEST(Lubrication, MovingWallDragsACylinderAndFeelsTheReaction) {
  // A cylinder at rest at gap h0 above the bottom wall moving at U: dragged along with
  // 2 c_t U (Reynolds, R = a), the wall held back by as much; no torque at leading order.
  const double h0 = 0.01 * a, U = 0.003, H = 0.025;
  LubricationModel with_walls = full_reynolds();
  with_walls.cutoff_gap = 0.1 * a;
  with_walls.walls = true;
  const double c_t = reynolds_gap_resistance(eta, a, h0).tangential -
                     reynolds_gap_resistance(eta, a, with_walls.cutoff_gap).tangential;
  std::vector<LubricatedGap> gaps;
  find_lubricated_gaps({{{0.004, a + h0}}}, a, 0.0125, H, with_walls, gaps);
  ASSERT_EQ(gaps.size(), 1u);
  const Single at_rest = Single::Zero();
  const Single f = loads<3>(gaps, at_rest, U, 0.0);
  EXPECT_NEAR(f(0), 2.0 * c_t * U, 1e-9 * c_t * U);
  EXPECT_NEAR(f(1), 0.0, 1e-15);
  EXPECT_NEAR(f(2), 0.0, 1e-15);
  EXPECT_NEAR(wall_lubrication_forces(gaps, as_vector(at_rest), U, 0.0)[0], -f(0), 1e-12 * f(0));
  // Carried along with the wall (not turning), the cylinder feels nothing.
  Single with_wall;
  with_wall << U, 0, 0;
  EXPECT_NEAR(loads<3>(gaps, with_wall, U, 0.0).norm(), 0.0, 1e-12 * f(0));
  EXPECT_NEAR(wall_lubrication_forces(gaps, as_vector(with_wall), U, 0.0)[0], 0.0, 1e-12 * f(0));
  // The top wall: the same drag along x.
  find_lubricated_gaps({{{0.004, H - a - h0}}}, a, 0.0125, H, with_walls, gaps);
  EXPECT_NEAR(loads<3>(gaps, at_rest, 0.0, U)(0), 2.0 * c_t * U, 1e-9 * c_t * U);
}

TEST(Lubrication, ImplicitUpdateOfAStiffFilmDecaysWithoutRingingAndConservesMomentum) {
  // Two free cylinders approaching along y through a film much stiffer than the step
  // (dt c_n / m_reduced = 200): backward Euler lets the approach speed decay monotonically
  // to the quasi-steady balance, and the pair's momentum is that of the start.
  const double rho = 1000, h0 = 0.005 * a, dt = 1e-4;
  std::vector<RigidCylinder> cylinders = {make_cylinder(0.005, 0.0125 + a + 0.5 * h0, a, rho),
                                          make_cylinder(0.005, 0.0125 - a - 0.5 * h0, a, rho)};
  cylinders[0].vy = -1e-4;
  cylinders[1].vy = 3e-4;
  const double momentum = cylinders[0].mass * (cylinders[0].vy + cylinders[1].vy);
  LubricationModel film = full_reynolds();
  film.viscosity =
      200.0 * 0.5 * cylinders[0].mass / (dt * reynolds_gap_resistance(1.0, 0.5 * a, h0).normal);
  RigidCylinderDynamics dynamics(cylinders, 0.0125);
  dynamics.set_started(true);
  dynamics.set_last_time_step(dt);
  std::vector<Load> no_other_load(2);
  std::vector<RigidDisplacement> displacements;
  LinearResistance film_load;
  double previous_approach = 4e-4;
  for (int step = 0; step < 5; ++step) {
    std::vector<std::array<double, 2>> centers;
    for (const auto& c : dynamics.cylinders())
      centers.push_back({{c.x, c.y}});
    std::vector<LubricatedGap> gaps;
    find_lubricated_gaps(centers, a, 0.0125, 0.025, film, gaps);
    assemble_lubrication(gaps, 2, 0, 0, film_load.resistance, film_load.drive);
    dynamics.advance(dt, no_other_load, displacements, 0, &film_load);
    const auto& c = dynamics.cylinders();
    const double approach = c[1].vy - c[0].vy;
    EXPECT_GT(approach, 0.0) << "step " << step << ": the relative velocity changed sign";
    EXPECT_LT(approach, std::max(previous_approach / 100.0, 1e-12)) << "step " << step;
    previous_approach = approach;
    EXPECT_NEAR(c[0].mass * (c[0].vy + c[1].vy), momentum, 1e-12 * std::abs(momentum));
  }
}
