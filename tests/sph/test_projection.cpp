// The pressure projection (sph/projection_step.h): an exact projection and momentum balance.
#include "sph/channel_lattice.h"
#include "sph/wcsph_solver.h"
#include "tests/sph/momentum_balance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace magchain::sph;

namespace {

constexpr double length = 0.02, height = 0.01, rest_density = 1000;

// Fluid between two walls (40 x 20 particles at the default spacing) with the projection step.
WCSPHSolver projection_solver(ParticleArrays particles, const LatticeInfo& info, double viscosity,
                              double dt, double spacing = 0.0005) {
  FluidModel fluid;
  fluid.rest_density = rest_density;
  fluid.viscosity = viscosity;
  fluid.implicit_viscosity = true;
  fluid.projection = true;
  fluid.projection_tolerance = 1e-10;
  fluid.speed_of_sound = 1000; // the implicit equation of state: incompressible in effect
  SolverGeometry geometry{length, info.y_min, info.y_max, 1.3 * spacing, Kernel::wendland_c2};
  WCSPHSolver solver(std::move(particles), fluid, geometry, 2);
  solver.set_time_step(dt);
  return solver;
}

ParticleArrays channel_particles(LatticeInfo& info, double spacing = 0.0005) {
  ChannelLattice lattice;
  lattice.length = length;
  lattice.height = height;
  lattice.spacing = spacing;
  lattice.wall_layers = 3;
  lattice.rest_density = rest_density;
  return build_channel_particles(lattice, info);
}

} // namespace

TEST(Projection, RemovesAGradientFieldAndRecoversItsPressure) {
  // u* = A sin(kx) e_x (periodic, no normal velocity at the walls) is the gradient of
  // phi = -(A/k) cos(kx), which meets dphi/dn = 0 at the walls: the projection removes it
  // entirely, u = u* - (tau/rho) grad p = 0, with p = (rho/tau) phi (tau the kick). The
  // viscosity is small enough that the predictor leaves u* as it is (nu tau k^2 = 4e-8).
  // The projection is approximate: the pressure error must fall like (k h)^2 (k h = 0.2,
  // 0.1), the velocity left at least like k h (its largest values are in the wall rows, where
  // the Laplacian's mirror and the gradient's Shepard pressure differ).
  const double amplitude = 0.01, k = 2 * M_PI / length, dt = 0.02; // the first kick is dt/2
  const double tau = 0.5 * dt, pressure_scale = rest_density * amplitude / (k * tau);
  auto errors = [&](double spacing) {
    LatticeInfo info;
    ParticleArrays particles = channel_particles(info, spacing);
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.is_fluid(i))
        particles.vx[i] = amplitude * std::sin(k * particles.x[i]);
    WCSPHSolver solver = projection_solver(std::move(particles), info, 1e-6, dt, spacing);
    std::vector<RigidMotion> motions(2);
    EXPECT_TRUE(solver.evaluate(motions).ok);
    EXPECT_TRUE(solver.last_projection().converged);
    const ParticleArrays& p = solver.particles();
    double max_speed = 0, max_pressure_error = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i))
        continue;
      const double ux = p.vx[i] + tau * p.ax[i], uy = p.vy[i] + tau * p.ay[i];
      max_speed = std::max(max_speed, std::hypot(ux, uy));
      max_pressure_error = std::max(
          max_pressure_error, std::abs(p.pressure[i] + pressure_scale * std::cos(k * p.x[i])));
    }
    // the walls carry no net normal load (the pressure is odd about x = L/4)
    const auto& loads = solver.body_loads();
    EXPECT_NEAR(loads[0].force_y + loads[1].force_y, 0.0, 1e-9 * pressure_scale * length);
    std::cerr << "dp = " << spacing << ": max |u| / A = " << max_speed / amplitude
              << ", max |p - p_exact| / scale = " << max_pressure_error / pressure_scale << "\n";
    return std::pair{max_speed / amplitude, max_pressure_error / pressure_scale};
  };
  const auto [speed_coarse, pressure_coarse] = errors(0.0005);
  const auto [speed_fine, pressure_fine] = errors(0.00025);
  EXPECT_LT(speed_coarse, 0.02);
  EXPECT_LT(pressure_coarse, 0.005);
  EXPECT_LT(speed_fine, speed_coarse / 1.6);
  EXPECT_LT(pressure_fine, pressure_coarse / 3);
}

TEST(Projection, FluidAndWallsExchangeExactlyOppositeForces) {
  // Disordered fluid with random velocities between moving walls: every pair of the
  // predictor, the viscous solve and the pressure correction is antisymmetric, and the
  // fluid-wall pairs are the walls' loads, so sum m a + sum of the wall loads = 0.
  LatticeInfo info;
  ParticleArrays particles = channel_particles(info);
  const double spacing = 0.0005;
  std::mt19937 random(13);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), speed(-0.01, 0.01);
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.is_fluid(i)) {
      particles.x[i] += jitter(random) * spacing;
      particles.y[i] += jitter(random) * spacing;
      particles.vx[i] = speed(random);
      particles.vy[i] = speed(random);
    }
  WCSPHSolver solver = projection_solver(std::move(particles), info, 1e-2, 0.01);
  std::vector<RigidMotion> motions(2);
  std::vector<RigidDisplacement> displacements(2);
  motions[0].velocity_x = -0.01;
  motions[1].velocity_x = 0.01;
  // the second step carries p^n in the predictor (more steps of this white-noise field on
  // jittered particles grow: the approximate projection's known limitation, projection_step.h)
  for (int step = 0; step < 2; ++step) {
    ASSERT_TRUE(solver.evaluate(motions).ok);
    const ParticleArrays& p = solver.particles();
    const auto [px, py, scale] = magchain::test::fluid_momentum_rate(p);
    const auto& loads = solver.body_loads();
    EXPECT_GT(scale, 0);
    EXPECT_NEAR(px + loads[0].force_x + loads[1].force_x, 0.0, 1e-11 * scale);
    EXPECT_NEAR(py + loads[0].force_y + loads[1].force_y, 0.0, 1e-11 * scale);
    EXPECT_GT(solver.last_projection().iterations, 0u);
    ASSERT_TRUE(solver.advance(0.01, displacements, motions).ok);
  }
}

TEST(Projection, KeepsTheVelocityDivergenceFreeOverManySteps) {
  // Steady Couette flow started from rest at a step 60 times the viscous limit: the
  // projection keeps the particles' volume (no compression, no escape), and the profile
  // reaches the linear one, u(y) = U (2y/H - 1), with the wall stress 2 eta U / H.
  LatticeInfo info;
  ParticleArrays particles = channel_particles(info);
  const double spacing = 0.0005, viscosity = 0.1, wall_speed = 0.01;
  const double h = 1.3 * spacing, dt = 0.25 * h / wall_speed; // the advection CFL
  WCSPHSolver solver = projection_solver(std::move(particles), info, viscosity, dt);
  std::vector<RigidMotion> motions(2);
  std::vector<RigidDisplacement> displacements(2);
  motions[0].velocity_x = -wall_speed;
  motions[1].velocity_x = wall_speed;
  displacements[0].dx = -wall_speed * dt;
  displacements[1].dx = wall_speed * dt;
  for (int step = 0; step < 150; ++step) { // H^2 / (pi^2 nu) = 0.1 s = 6 steps
    ASSERT_TRUE(solver.evaluate(motions).ok);
    ASSERT_TRUE(solver.advance(dt, displacements, motions).ok);
  }
  ASSERT_TRUE(solver.evaluate(motions).ok);
  const ParticleArrays& p = solver.particles();
  double max_error = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i))
      max_error = std::max(max_error, std::abs(p.vx[i] - wall_speed * (2 * p.y[i] / height - 1)));
  const double stress = 2 * viscosity * wall_speed / height;
  const auto& loads = solver.body_loads();
  std::cerr << "max |u - u_exact| / U = " << max_error / wall_speed << ", wall stress "
            << -loads[1].force_x / length / stress << " of exact\n";
  EXPECT_LT(max_error, 0.01 * wall_speed);
  EXPECT_NEAR(-loads[1].force_x / length, stress, 0.01 * stress);
  EXPECT_NEAR(loads[0].force_x / length, stress, 0.01 * stress);
}

TEST(Projection, DensityInvarianceRelaxesAtOneRateWhateverTheSubStep) {
  // Jittered fluid at rest: the first step's only drive is the density-invariance term, and
  // the velocity it makes is the rate at which the number-density error relaxes. With
  // alpha per scene step dt_alpha (FluidModel::projection_relaxation_step) a step of dt/2
  // makes the same velocity as a step of dt; with alpha per step (0) it makes twice as much.
  auto relaxation_speed = [](double dt, double relaxation_step) {
    LatticeInfo info;
    ParticleArrays particles = channel_particles(info);
    std::mt19937 random(5);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.is_fluid(i)) {
        particles.x[i] += jitter(random) * 0.0005;
        particles.y[i] += jitter(random) * 0.0005;
      }
    FluidModel fluid;
    fluid.rest_density = rest_density;
    fluid.viscosity = 1e-3;
    fluid.implicit_viscosity = true;
    fluid.projection = true;
    fluid.projection_tolerance = 1e-12;
    fluid.projection_relaxation_step = relaxation_step;
    fluid.speed_of_sound = 1e4; // the implicit equation of state's term negligible
    SolverGeometry geometry{length, info.y_min, info.y_max, 1.3 * 0.0005, Kernel::wendland_c2};
    WCSPHSolver solver(std::move(particles), fluid, geometry, 2);
    solver.set_time_step(dt);
    std::vector<RigidMotion> motions(2);
    std::vector<RigidDisplacement> displacements(2);
    EXPECT_TRUE(solver.evaluate(motions).ok);
    EXPECT_TRUE(solver.advance(dt, displacements, motions).ok);
    double fastest = 0;
    const ParticleArrays& p = solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i))
        fastest = std::max(fastest, std::hypot(p.vx[i], p.vy[i]));
    return fastest;
  };
  const double dt = 0.01;
  const double full = relaxation_speed(dt, dt);
  ASSERT_GT(full, 0.0);
  EXPECT_NEAR(relaxation_speed(0.5 * dt, dt), full, 1e-4 * full);
  EXPECT_NEAR(relaxation_speed(0.5 * dt, 0.0), 2 * full, 1e-3 * full);
}
