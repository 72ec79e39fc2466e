// The two-level preconditioner's coarse correction (sph/coarse_correction.h): exact on its
// coarse space, and the same projection and viscous step as Jacobi in fewer iterations.
#include "sph/channel_lattice.h"
#include "sph/coarse_correction.h"
#include "sph/wcsph_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace magchain::sph;

namespace {

// Scattered points in a periodic strip with a graph Laplacian of random positive pair weights
// within `range`, plus a small positive shift: a symmetric positive definite A like the
// projection's, in CSR.
struct ScatteredSystem {
  double length = 1.0, height = 0.5, range = 0.06;
  std::vector<double> x, y;
  std::vector<int> outer{0}, inner;
  std::vector<double> values;
  explicit ScatteredSystem(std::size_t n) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> ux(0, length), uy(0, height), weight(0.5, 1.5);
    for (std::size_t k = 0; k < n; ++k) {
      x.push_back(ux(random));
      y.push_back(uy(random));
    }
    std::vector<std::vector<std::pair<int, double>>> rows(n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        double dx = x[i] - x[j];
        dx -= length * std::round(dx / length);
        if (std::hypot(dx, y[i] - y[j]) < range) {
          const double w = weight(random);
          rows[i].push_back({static_cast<int>(j), -w});
          rows[j].push_back({static_cast<int>(i), -w});
        }
      }
    for (std::size_t i = 0; i < n; ++i) {
      double diagonal = 1e-3;
      for (const auto& [j, v] : rows[i]) {
        inner.push_back(j);
        values.push_back(v);
        diagonal -= v;
      }
      inner.push_back(static_cast<int>(i));
      values.push_back(diagonal);
      outer.push_back(static_cast<int>(inner.size()));
    }
  }
  std::vector<double> apply(const std::vector<double>& v, int components) const {
    std::vector<double> out(v.size(), 0.0);
    for (std::size_t i = 0; i + 1 < outer.size(); ++i)
      for (int e = outer[i]; e < outer[i + 1]; ++e)
        for (int c = 0; c < components; ++c)
          out[i * components + c] += values[e] * v[inner[e] * components + c];
    return out;
  }
};

} // namespace

TEST(CoarseCorrection, IsExactForAnErrorInItsCoarseSpace) {
  // For e = P e_c (constant on each aggregate) and r = A e, the correction
  // P (P^T A P)^-1 P^T r returns e itself: the Galerkin matrix, the periodic stencil and the
  // restriction must all be right. Two components at once, each its own e_c.
  const ScatteredSystem system(3000);
  CoarseCorrection coarse;
  coarse.set_grid(system.length, 0.0, system.height, 0.1, system.range);
  const std::size_t n = system.x.size();
  coarse.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    coarse.assign(k, system.x[k], system.y[k]);
  coarse.build([&](std::size_t k, const auto& emit) {
    for (int e = system.outer[k]; e < system.outer[k + 1]; ++e)
      emit(static_cast<std::size_t>(system.inner[e]), system.values[e]);
  });
  ASSERT_EQ(coarse.coarse_size(), 50u);
  std::vector<double> error(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const int cell = static_cast<int>(std::floor(system.x[k] / 0.1)) +
                     10 * static_cast<int>(std::floor(system.y[k] / 0.1));
    error[2 * k] = std::sin(1.0 + cell);     // any value per aggregate
    error[2 * k + 1] = std::cos(3.0 * cell); // a second component, another one
  }
  const std::vector<double> residual = system.apply(error, 2);
  std::vector<double> correction(2 * n, 0.0);
  coarse.add_correction(residual.data(), correction.data(), 2);
  double largest = 0;
  for (std::size_t k = 0; k < 2 * n; ++k)
    largest = std::max(largest, std::abs(correction[k] - error[k]));
  EXPECT_LT(largest, 1e-6);
}

namespace {

constexpr double length = 0.02, height = 0.01, rest_density = 1000;

// Couette flow from rest at 600 times the explicit viscous limit (dt nu / h^2 = 77), three
// projection steps; returns the
// velocities and pressures and the two solves' iterations per step.
struct Outcome {
  std::vector<double> vx, vy, pressure;
  double viscous_iterations = 0, pressure_iterations = 0;
};

Outcome couette_start(bool two_level) {
  ChannelLattice lattice;
  lattice.length = length;
  lattice.height = height;
  lattice.spacing = 0.00025;
  lattice.wall_layers = 3;
  lattice.rest_density = rest_density;
  LatticeInfo info;
  ParticleArrays particles = build_channel_particles(lattice, info);
  FluidModel fluid;
  fluid.rest_density = rest_density;
  fluid.viscosity = 1.0;
  fluid.implicit_viscosity = true;
  fluid.implicit_viscous_tolerance = 1e-12;
  fluid.implicit_viscous_two_level = two_level;
  fluid.projection = true;
  fluid.projection_tolerance = 1e-12;
  fluid.speed_of_sound = 1000;
  fluid.projection_preconditioner =
      two_level ? PressurePreconditioner::two_level : PressurePreconditioner::jacobi;
  const double h = 1.3 * lattice.spacing, wall_speed = 0.01, dt = 0.25 * h / wall_speed;
  SolverGeometry geometry{length, info.y_min, info.y_max, h, Kernel::wendland_c2};
  WCSPHSolver solver(std::move(particles), fluid, geometry, 2);
  solver.set_time_step(dt);
  std::vector<RigidMotion> motions(2);
  std::vector<RigidDisplacement> displacements(2);
  motions[0].velocity_x = -wall_speed;
  motions[1].velocity_x = wall_speed;
  displacements[0].dx = -wall_speed * dt;
  displacements[1].dx = wall_speed * dt;
  Outcome outcome;
  const int steps = 3;
  for (int step = 0; step < steps; ++step) {
    EXPECT_TRUE(solver.evaluate(motions).ok);
    EXPECT_TRUE(solver.last_implicit_viscous_step().converged);
    EXPECT_TRUE(solver.last_projection().converged);
    outcome.viscous_iterations += solver.last_implicit_viscous_step().iterations / double(steps);
    outcome.pressure_iterations += solver.last_projection().iterations / double(steps);
    EXPECT_TRUE(solver.advance(dt, displacements, motions).ok);
  }
  // by particle identity: the cell sort may order two runs' particles differently
  const ParticleArrays& p = solver.particles();
  std::vector<std::size_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    by_id[static_cast<std::size_t>(p.id[i])] = i;
  for (const std::size_t i : by_id)
    if (p.is_fluid(i)) {
      outcome.vx.push_back(p.vx[i]);
      outcome.vy.push_back(p.vy[i]);
      outcome.pressure.push_back(p.pressure[i]);
    }
  return outcome;
}

} // namespace

TEST(CoarseCorrection, GivesTheSameStepsAsJacobiInFewerIterations) {
  // A preconditioner changes the path to the solution, not the solution: at tolerance 1e-12
  // both give the same velocities and pressures, and the coarse correction needs fewer
  // iterations (80 x 40 fluid particles: about half of Jacobi's and 0.4 of them here).
  const Outcome jacobi = couette_start(false), two_level = couette_start(true);
  ASSERT_EQ(jacobi.vx.size(), two_level.vx.size());
  double speed = 0, pressure = 0, speed_difference = 0, pressure_difference = 0;
  for (std::size_t k = 0; k < jacobi.vx.size(); ++k) {
    speed = std::max(speed, std::hypot(jacobi.vx[k], jacobi.vy[k]));
    pressure = std::max(pressure, std::abs(jacobi.pressure[k]));
    speed_difference = std::max(speed_difference, std::hypot(jacobi.vx[k] - two_level.vx[k],
                                                             jacobi.vy[k] - two_level.vy[k]));
    pressure_difference =
        std::max(pressure_difference, std::abs(jacobi.pressure[k] - two_level.pressure[k]));
  }
  std::cerr << "iterations per step: viscous " << jacobi.viscous_iterations << " -> "
            << two_level.viscous_iterations << ", pressure " << jacobi.pressure_iterations << " -> "
            << two_level.pressure_iterations << "\n";
  EXPECT_LT(speed_difference, 1e-8 * speed);
  EXPECT_LT(pressure_difference, 1e-6 * pressure);
  EXPECT_LT(two_level.viscous_iterations, 0.6 * jacobi.viscous_iterations);
  EXPECT_LT(two_level.pressure_iterations, 0.6 * jacobi.pressure_iterations);
}
