// The generalised wall condition (Adami et al. 2012) and momentum balance.
#include "sph/channel_lattice.h"
#include "sph/wall_boundary.h"
#include "sph/wcsph_solver.h"
#include "tests/sph/momentum_balance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace magchain::sph;

namespace {

struct Box {
  ParticleArrays particles;
  LatticeInfo info;
  double length = 0.02, height = 0.01, spacing = 0.0005;
};

Box make_box(int wall_layers = 3) {
  Box box;
  ChannelLattice lattice;
  lattice.length = box.length;
  lattice.height = box.height;
  lattice.spacing = box.spacing;
  lattice.wall_layers = wall_layers;
  lattice.rest_density = 1000;
  box.particles = build_channel_particles(lattice, box.info);
  return box;
}

// A cell list for the box, with its particles permuted into the list's order.
CellList sort_into_cells(Box& box, double support) {
  CellList cells;
  cells.setup(box.length, box.info.y_min, box.info.y_max, support);
  std::vector<std::uint32_t> order;
  cells.build(box.particles.x, box.particles.y, order);
  ParticleArrays scratch;
  box.particles.permute(order, scratch);
  return cells;
}

// Fluid with jittered positions, random velocities and densities between walls at rest.
WCSPHSolver disordered_solver(unsigned seed, double jitter_fraction, double viscosity,
                              double speed_of_sound) {
  Box box = make_box();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-jitter_fraction, jitter_fraction),
      speed(-0.01, 0.01), rho(990, 1010);
  for (std::size_t i = 0; i < box.particles.size(); ++i)
    if (box.particles.is_fluid(i)) {
      box.particles.x[i] += jitter(random) * box.spacing;
      box.particles.y[i] += jitter(random) * box.spacing;
      box.particles.vx[i] = speed(random);
      box.particles.vy[i] = speed(random);
      box.particles.rho[i] = rho(random);
    }
  FluidModel fluid;
  fluid.rest_density = 1000;
  fluid.viscosity = viscosity;
  fluid.speed_of_sound = speed_of_sound;
  SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                          Kernel::wendland_c2};
  return WCSPHSolver(std::move(box.particles), fluid, geometry, 2);
}

// Fluid between the walls of `box` under gravity g, damped by its viscosity (the speed of
// sound 10 sqrt(g H) keeps the hydrostatic compression at 1 %).
FluidModel fluid_under_gravity(const Box& box, double g) {
  FluidModel fluid;
  fluid.rest_density = 1000;
  fluid.viscosity = 0.1; // damps the acoustic start-up oscillation
  fluid.body_force_y = -g;
  fluid.speed_of_sound = 10 * std::sqrt(g * box.height);
  return fluid;
}

// Runs `steps` steps with the walls at rest; the weight the walls carry, averaged over the
// last `averaged` steps (NaN after a failed step).
double weight_carried_by_walls(WCSPHSolver& solver, int steps, int averaged) {
  std::vector<RigidMotion> motions(2);
  std::vector<RigidDisplacement> displacements(2);
  const double dt = solver.stable_time_step(0.25, 0.125);
  double weight_carried = 0;
  for (int step = 0; step < steps; ++step) {
    if (!solver.evaluate(motions).ok) {
      ADD_FAILURE() << "step " << step << " failed";
      return std::nan("");
    }
    if (step >= steps - averaged) // the loads of the evaluation at t_n
      weight_carried -=
          (solver.body_loads()[0].force_y + solver.body_loads()[1].force_y) / averaged;
    if (!solver.advance(dt, displacements, motions).ok) {
      ADD_FAILURE() << "step " << step << " failed";
      return std::nan("");
    }
  }
  return weight_carried;
}

} // namespace

TEST(ChannelLattice, FillsChannelAndWalls) {
  Box box = make_box();
  std::size_t fluid = 0, bottom = 0, top = 0;
  for (std::size_t i = 0; i < box.particles.size(); ++i) {
    if (box.particles.is_fluid(i)) {
      ++fluid;
      EXPECT_GT(box.particles.y[i], 0);
      EXPECT_LT(box.particles.y[i], box.height);
    } else if (box.particles.body[i] == 0) {
      ++bottom;
      EXPECT_LT(box.particles.y[i], 0);
    } else {
      ++top;
      EXPECT_GT(box.particles.y[i], box.height);
    }
  }
  EXPECT_EQ(fluid, 40u * 20u);
  EXPECT_EQ(bottom, 3u * 40u);
  EXPECT_EQ(top, 3u * 40u);
}

TEST(WallBoundary, HydrostaticPressureExtrapolationIsExact) {
  // p_f = rho0 g (H - y_f) under gravity -g e_y: eq. (27) gives p_w = rho0 g (H - y_w) exactly.
  Box box = make_box();
  ParticleArrays& p = box.particles;
  const double g = 9.81, rho0 = 1000;
  const WendlandC2 kernel(1.3 * box.spacing);
  const CellList cells = sort_into_cells(box, kernel.support);
  const LinearEquationOfState eos{rho0, 10.0, 0.0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.pressure[i] = rho0 * g * (box.height - p.y[i]);
    p.density[i] = rho0; // the exactness needs uniform density in the r_wf term
    p.velocity_x[i] = p.velocity_y[i] = 0;
  }
  std::vector<RigidMotion> motions(2);
  extrapolate_boundary_state(p, cells, kernel, eos, motions, 0.0, -g);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i) || p.body[i] != 0 || p.y[i] < -2.0 * box.spacing)
      continue; // the two wall rows with fluid within the support
    EXPECT_NEAR(p.pressure[i], rho0 * g * (box.height - p.y[i]), 1e-9 * rho0 * g * box.height);
    ++checked;
  }
  EXPECT_EQ(checked, 2 * 40);
}

TEST(WallBoundary, NoSlipVelocityMirrorsTheFluid) {
  // Uniform fluid velocity U_f next to a wall moving with V: v_w = 2 V - U_f (eq. 22).
  Box box = make_box();
  ParticleArrays& p = box.particles;
  const WendlandC2 kernel(1.3 * box.spacing);
  const CellList cells = sort_into_cells(box, kernel.support);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity_x[i] = 0.3;
    p.velocity_y[i] = -0.1;
    p.pressure[i] = 0;
    p.density[i] = 1000;
  }
  std::vector<RigidMotion> motions(2);
  motions[0].velocity_x = 0.05;
  extrapolate_boundary_state(p, cells, kernel, LinearEquationOfState{1000, 10, 0}, motions, 0, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i) || p.body[i] != 0 || p.y[i] < -1.0 * box.spacing)
      continue;
    EXPECT_NEAR(p.viscous_vx[i], 2 * 0.05 - 0.3, 1e-12);
    EXPECT_NEAR(p.viscous_vy[i], 0.1, 1e-12);
    EXPECT_NEAR(p.velocity_x[i], 0.05,
                1e-15); // the continuity equation sees the wall's own velocity
  }
}

TEST(Momentum, FluidAndWallsExchangeExactlyOppositeForces) {
  // Disordered fluid with random velocities between walls: the rate of change of the
  // fluid momentum equals minus the sum of the loads on the walls (Newton's third law).
  WCSPHSolver solver = disordered_solver(7, 0.2, 1e-3, 0.5);
  std::vector<RigidMotion> motions(2);
  motions[0].velocity_x = -0.01;
  motions[1].velocity_x = 0.01;
  motions[1].acceleration_x = 0.3;
  ASSERT_TRUE(solver.evaluate(motions).ok);
  const ParticleArrays& p = solver.particles();
  const auto [px, py, scale] = magchain::test::fluid_momentum_rate(p);
  const auto& loads = solver.body_loads();
  EXPECT_GT(scale, 0);
  EXPECT_NEAR(px + loads[0].force_x + loads[1].force_x, 0.0, 1e-12 * scale);
  EXPECT_NEAR(py + loads[0].force_y + loads[1].force_y, 0.0, 1e-12 * scale);
}

TEST(Momentum, FluidAtRestStaysAtRestUnderGravity) {
  // Hydrostatic balance: walls carry the weight, the fluid does not start to move.
  Box box = make_box();
  const double g = 0.1;
  const FluidModel fluid = fluid_under_gravity(box, g);
  for (std::size_t i = 0; i < box.particles.size(); ++i)
    if (box.particles.is_fluid(i))
      box.particles.rho[i] = 1000 + 1000 * g * (box.height - box.particles.y[i]) /
                                        (fluid.speed_of_sound * fluid.speed_of_sound);
  SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                          Kernel::wendland_c2};
  WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
  const double weight_carried = weight_carried_by_walls(solver, 800, 400);
  const double weight = 1000 * g * box.length * box.height;
  EXPECT_LT(solver.last_rates().max_speed, 1e-3 * std::sqrt(g * box.height));
  EXPECT_NEAR(weight_carried, weight, 0.01 * weight); // the walls carry the fluid's weight
}

TEST(Momentum, PushedFluidFollowsTheExactMotionWhenTheStepVaries) {
  // A body force g along x on fluid at rest: until the walls' boundary layer (thickness
  // ~ sqrt(nu t)) reaches it, the centre moves as x = g t^2 / 2 whatever the sequence of
  // steps. The leapfrog's kick (dt_{n-1} + dt_n)/2 keeps that exact.
  Box box = make_box();
  FluidModel fluid;
  fluid.rest_density = 1000;
  fluid.viscosity = 1e-4;     // nu t = 1e-9 m^2 at t = 0.01 s: 0.03 mm, far from the centre
  fluid.speed_of_sound = 0.5; // the acoustic CFL 0.25 h / c = 3.3e-4 s above the longest step
  fluid.body_force_x = 0.5;
  SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                          Kernel::wendland_c2};
  std::size_t centre = 0;
  for (std::size_t i = 0; i < box.particles.size(); ++i)
    if (box.particles.is_fluid(i) && std::abs(box.particles.y[i] - 0.5 * box.height) <
                                         std::abs(box.particles.y[centre] - 0.5 * box.height))
      centre = i;
  const long centre_id = box.particles.id[centre];
  WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
  auto x_of_centre = [&]() -> double {
    const ParticleArrays& p = solver.particles(); // the solver sorts: find the particle by id
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.id[i] == centre_id)
        return p.x[i];
    return NAN;
  };
  const double x_start = x_of_centre();
  std::vector<RigidMotion> motions(2);
  std::vector<RigidDisplacement> displacements(2);
  double t = 0;
  for (int n = 0; n < 60; ++n) {
    const double dt = n % 5 < 2 ? 2e-4 : 2e-4 / (1 + n % 3); // steps of 1, 1/2, 1/3
    solver.set_time_step(dt);
    ASSERT_TRUE(solver.evaluate(motions).ok);
    ASSERT_TRUE(solver.advance(dt, displacements, motions).ok);
    t += dt;
  }
  const double exact = 0.5 * fluid.body_force_x * t * t;
  const double moved = std::remainder(x_of_centre() - x_start, box.length);
  EXPECT_NEAR(moved, exact, 1e-6 * exact);
}
TEST(Momentum, SymmetricPairLoopAgreesWithGatherForm) {
  // The solver evaluates each pair once (compute_fluid_rates_symmetric); the gather form
  // evaluates it from both sides independently. Both must give the same rates and loads.
  WCSPHSolver solver = disordered_solver(11, 0.25, 2e-3, 0.3);
  const double spacing = 0.0005;
  std::vector<RigidMotion> motions(2);
  motions[0].velocity_x = -0.01;
  motions[1].velocity_x = 0.01;
  ASSERT_TRUE(solver.evaluate(motions).ok); // symmetric form, sets the state at t_n
  const WendlandC2 kernel(1.3 * spacing);
  const ViscousModel viscous{2e-3, 1.3 * spacing, true};
  // Evaluate again at the same positions: the 1/K in use is now that of these positions,
  // the one the gather form below reads.
  ASSERT_TRUE(solver.evaluate(motions).ok);
  ParticleArrays gather = solver.particles();
  compute_fluid_rates(gather, solver.cells(), kernel, viscous, 0.0, 0.0);
  std::vector<BodyLoad> gather_loads(2), scratch;
  compute_boundary_loads(gather, solver.cells(), kernel, viscous, motions, gather_loads, scratch);
  const ParticleArrays& p = solver.particles();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    scale = std::max(scale, std::hypot(p.ax[i], p.ay[i]));
  ASSERT_GT(scale, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i))
      continue;
    ASSERT_NEAR(gather.ax[i], p.ax[i], 1e-11 * scale) << i;
    ASSERT_NEAR(gather.ay[i], p.ay[i], 1e-11 * scale) << i;
    ASSERT_NEAR(gather.drho_dt[i], p.drho_dt[i], 1e-11 * std::abs(p.drho_dt[i]) + 1e-14) << i;
  }
  for (int b = 0; b < 2; ++b) {
    const double load_scale =
        std::hypot(solver.body_loads()[b].force_x, solver.body_loads()[b].force_y);
    EXPECT_NEAR(gather_loads[b].force_x, solver.body_loads()[b].force_x, 1e-10 * load_scale);
    EXPECT_NEAR(gather_loads[b].force_y, solver.body_loads()[b].force_y, 1e-10 * load_scale);
  }
}

namespace {

// A disordered solver with random transport-velocity corrections dv~ on the fluid
// particles (as left by a previous advance) and the transport velocity switched on.
WCSPHSolver disordered_transport_solver(unsigned seed, double transport_pressure) {
  WCSPHSolver base = disordered_solver(seed, 0.25, 2e-3, 0.3);
  ParticleArrays p = base.particles();
  std::mt19937 random(seed + 1);
  std::uniform_real_distribution<double> shift(-2e-3, 2e-3);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      p.shift_vx[i] = shift(random);
      p.shift_vy[i] = shift(random);
    }
  FluidModel fluid = base.fluid();
  fluid.transport_pressure = transport_pressure;
  return WCSPHSolver(std::move(p), fluid, base.geometry(), 2);
}

// rms over fluid particles of |sum_j V_j grad W_ij| dp: zero on a perfect lattice.
double lattice_disorder(const WCSPHSolver& solver, double transport_pressure) {
  const ParticleArrays& p = solver.particles();
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      // b_i = -(2 p_t / rho_i) sum_j V_j grad W
      const double scale = p.density[i] / (2 * transport_pressure);
      sum += (p.transport_ax[i] * p.transport_ax[i] + p.transport_ay[i] * p.transport_ay[i]) *
             scale * scale;
      ++count;
    }
  return std::sqrt(sum / count) * 0.0005;
}

} // namespace

TEST(TransportVelocity, SymmetricPairLoopAgreesWithGatherForm) {
  // With the transport velocity (continuity with v~, the A = rho v (x) dv~ stress and the
  // background-pressure acceleration b) the pair-once loop and the gather form agree.
  const double transport_pressure = 90; // rho c^2
  WCSPHSolver solver = disordered_transport_solver(5, transport_pressure);
  std::vector<RigidMotion> motions(2);
  motions[0].velocity_x = -0.01;
  motions[1].velocity_x = 0.01;
  ASSERT_TRUE(solver.evaluate(motions).ok);
  ASSERT_TRUE(solver.evaluate(motions).ok); // 1/K of these positions in use (see above)
  const WendlandC2 kernel(1.3 * 0.0005);
  const ViscousModel viscous{2e-3, 1.3 * 0.0005, true};
  const TransportVelocity transport{transport_pressure};
  ParticleArrays gather = solver.particles();
  compute_fluid_rates(gather, solver.cells(), kernel, viscous, 0.0, 0.0, transport);
  std::vector<BodyLoad> gather_loads(2), scratch;
  compute_boundary_loads(gather, solver.cells(), kernel, viscous, motions, gather_loads, scratch,
                         transport);
  // The same state without dv~ and p_t: the transport terms really change the rates.
  ParticleArrays plain = solver.particles();
  std::fill(plain.shift_vx.begin(), plain.shift_vx.end(), 0.0);
  std::fill(plain.shift_vy.begin(), plain.shift_vy.end(), 0.0);
  compute_fluid_rates(plain, solver.cells(), kernel, viscous, 0.0, 0.0);
  const ParticleArrays& p = solver.particles();
  double scale = 0, transport_scale = 0, change = 0, density_change = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    scale = std::max(scale, std::hypot(p.ax[i], p.ay[i]));
    transport_scale = std::max(transport_scale, std::hypot(p.transport_ax[i], p.transport_ay[i]));
    change = std::max(change, std::hypot(p.ax[i] - plain.ax[i], p.ay[i] - plain.ay[i]));
    density_change = std::max(density_change, std::abs(p.drho_dt[i] - plain.drho_dt[i]) /
                                                  (std::abs(p.drho_dt[i]) + 1e-14));
  }
  ASSERT_GT(transport_scale, 0);
  EXPECT_GT(change, 1e-6 * scale); // the A term is there
  EXPECT_GT(density_change, 1e-3); // continuity uses v~
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) {
      EXPECT_EQ(p.transport_ax[i], 0.0);
      continue;
    }
    ASSERT_NEAR(gather.ax[i], p.ax[i], 1e-11 * scale) << i;
    ASSERT_NEAR(gather.ay[i], p.ay[i], 1e-11 * scale) << i;
    ASSERT_NEAR(gather.drho_dt[i], p.drho_dt[i], 1e-11 * std::abs(p.drho_dt[i]) + 1e-14) << i;
    ASSERT_NEAR(gather.transport_ax[i], p.transport_ax[i], 1e-11 * transport_scale) << i;
    ASSERT_NEAR(gather.transport_ay[i], p.transport_ay[i], 1e-11 * transport_scale) << i;
  }
  for (int b = 0; b < 2; ++b) {
    const double load_scale =
        std::hypot(solver.body_loads()[b].force_x, solver.body_loads()[b].force_y);
    EXPECT_NEAR(gather_loads[b].force_x, solver.body_loads()[b].force_x, 1e-10 * load_scale);
    EXPECT_NEAR(gather_loads[b].force_y, solver.body_loads()[b].force_y, 1e-10 * load_scale);
  }
}

TEST(TransportVelocity, FluidAndWallsStillExchangeExactlyOppositeForces) {
  // The A-stress term is a symmetric pair term: Newton's third law still holds exactly.
  WCSPHSolver solver = disordered_transport_solver(9, 90);
  std::vector<RigidMotion> motions(2);
  motions[0].velocity_x = -0.01;
  motions[1].velocity_x = 0.01;
  ASSERT_TRUE(solver.evaluate(motions).ok);
  const ParticleArrays& p = solver.particles();
  const auto [px, py, scale] = magchain::test::fluid_momentum_rate(p);
  const auto& loads = solver.body_loads();
  EXPECT_NEAR(px + loads[0].force_x + loads[1].force_x, 0.0, 1e-12 * scale);
  EXPECT_NEAR(py + loads[0].force_y + loads[1].force_y, 0.0, 1e-12 * scale);
}

TEST(TransportVelocity, PerfectLatticeFeelsNoBackgroundPressure) {
  // On the initial lattice (fluid and walls) sum_j V_j grad W_ij vanishes by symmetry:
  // the transport velocity leaves an undisturbed shear flow exactly as it is.
  Box box = make_box();
  FluidModel fluid;
  fluid.rest_density = 1000;
  fluid.viscosity = 1e-3;
  fluid.speed_of_sound = 0.3;
  fluid.transport_pressure = 90;
  SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                          Kernel::wendland_c2};
  WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
  std::vector<RigidMotion> motions(2);
  ASSERT_TRUE(solver.evaluate(motions).ok);
  // dp |sum_j V_j grad W_ij| is about 0.4 for a particle with neighbours on one side only
  // and 0.1 for the jittered fluid of the next test; the lattice gives round-off.
  EXPECT_LT(lattice_disorder(solver, 90), 1e-12);
}

namespace {
// A box of fluid at rest whose interior particles are jittered by up to 0.2 dp (uniform
// density), and the fluid model of the transport-velocity tests with background pressure p_t.
Box jittered_box(unsigned seed) {
  Box box = make_box();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (std::size_t i = 0; i < box.particles.size(); ++i)
    if (box.particles.is_fluid(i) && box.particles.y[i] > 4 * box.spacing &&
        box.particles.y[i] < box.height - 4 * box.spacing) {
      box.particles.x[i] += jitter(random) * box.spacing;
      box.particles.y[i] += jitter(random) * box.spacing;
    }
  return box;
}

FluidModel resting_fluid(double transport_pressure) {
  FluidModel fluid;
  fluid.rest_density = 1000;
  fluid.viscosity = 1e-3;
  fluid.speed_of_sound = 0.3;
  fluid.transport_pressure = transport_pressure;
  return fluid;
}
} // namespace

TEST(TransportVelocity, RelaxesADisorderedFluidTowardsAUniformDistribution) {
  // Fluid at rest with jittered positions and uniform density: nothing drives the
  // particles without the transport velocity; with it the background pressure p_t moves
  // them towards a uniform arrangement (AHA 2013), at fixed momentum (no stress added).
  auto run = [](double transport_pressure) {
    Box box = jittered_box(3);
    const FluidModel fluid = resting_fluid(transport_pressure);
    SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                            Kernel::wendland_c2};
    WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
    // Measure the disorder with a probe p_t on a copy (the plain run has p_t = 0).
    auto disorder = [&]() {
      FluidModel probe_fluid = fluid;
      probe_fluid.transport_pressure = 90;
      WCSPHSolver probe(solver.particles(), probe_fluid, geometry, 2);
      std::vector<RigidMotion> rest(2);
      EXPECT_TRUE(probe.evaluate(rest).ok);
      return lattice_disorder(probe, 90);
    };
    const double before = disorder();
    std::cerr << "initial disorder " << before << "\n";
    std::vector<RigidMotion> motions(2);
    std::vector<RigidDisplacement> displacements(2);
    const double dt = solver.stable_time_step(0.25, 0.125);
    for (int step = 0; step < 300; ++step) {
      EXPECT_TRUE(solver.evaluate(motions).ok);
      EXPECT_TRUE(solver.advance(dt, displacements, motions).ok);
    }
    return disorder() / before;
  };
  const double with_transport = run(90), without = run(0);
  std::cerr << "disorder after 300 steps / initial: transport velocity " << with_transport
            << ", none " << without << "\n";
  EXPECT_LT(with_transport, 0.5);
  EXPECT_LT(with_transport, 0.6 * without);
}

TEST(TransportVelocity, ShiftTimeSetsTheShiftWhateverTheStep) {
  // The particles move by dt (v + tau/2 b): with tau = dt (the default) the shift velocity
  // grows with the step, with a fixed tau (FluidModel::transport_shift_time, SPH/transport
  // shift time = explicit) it does not. One step of a jittered fluid at rest (v = 0 on the
  // first kick up to dt/2 a), the displacement compared with dt (v^{1/2} + tau/2 b) per particle.
  const Box box = jittered_box(5);
  const FluidModel fluid = resting_fluid(90);
  const SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                                Kernel::wendland_c2};
  auto largest_shift_speed = [&](double dt, double tau) -> double {
    FluidModel shifted = fluid;
    shifted.transport_shift_time = tau;
    WCSPHSolver solver(box.particles, shifted, geometry, 2);
    std::vector<RigidMotion> motions(2);
    std::vector<RigidDisplacement> displacements(2);
    EXPECT_TRUE(solver.evaluate(motions).ok);
    const ParticleArrays before = solver.particles();
    EXPECT_TRUE(solver.advance(dt, displacements, motions).ok);
    const ParticleArrays& p = solver.particles();
    const double shift_time = tau > 0 ? tau : dt;
    double largest = 0, worst = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!p.is_fluid(k))
        continue;
      const std::size_t i = k; // evaluate() sorted the arrays, advance() keeps their order
      EXPECT_EQ(p.id[k], before.id[i]);
      double dx = p.x[k] - before.x[i];
      dx -= box.length * std::round(dx / box.length);
      const double dy = p.y[k] - before.y[i];
      const double expected_x = dt * (p.vx[k] + 0.5 * shift_time * before.transport_ax[i]);
      const double expected_y = dt * (p.vy[k] + 0.5 * shift_time * before.transport_ay[i]);
      worst = std::max(worst, std::hypot(dx - expected_x, dy - expected_y));
      largest = std::max(largest, std::hypot(dx / dt - p.vx[k], dy / dt - p.vy[k]));
    }
    EXPECT_LT(worst, 1e-12 * box.spacing);
    return largest;
  };
  const double dt = 1e-4, tau = 2.5e-5;
  const double by_step = largest_shift_speed(dt, 0),
               by_step_double = largest_shift_speed(2 * dt, 0);
  const double fixed = largest_shift_speed(dt, tau),
               fixed_double = largest_shift_speed(2 * dt, tau);
  EXPECT_GT(by_step, 0.0);
  EXPECT_NEAR(by_step_double / by_step, 2.0, 1e-9); // the shift velocity grows with dt
  EXPECT_NEAR(fixed_double / fixed, 1.0, 1e-9);     // not with a fixed tau
  EXPECT_NEAR(fixed / by_step, tau / dt, 1e-9);
}

TEST(SummationDensity, TheInitialLatticeHasTheRestDensity) {
  // rho_i = m_i sum_j W_ij / S with S the square lattice's own sum: every fluid particle of
  // the channel lattice, next to the walls too (their layers complete its support), has rho0.
  for (const Kernel kernel : {Kernel::wendland_c2, Kernel::quintic_spline}) {
    Box box = make_box(kernel == Kernel::wendland_c2 ? 3 : 4);
    FluidModel fluid = resting_fluid(0);
    fluid.summation_density = true;
    SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing, kernel};
    WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
    std::vector<RigidMotion> motions(2);
    ASSERT_TRUE(solver.evaluate(motions).ok);
    const ParticleArrays& p = solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i))
        ASSERT_NEAR(p.density[i], fluid.rest_density, 1e-10 * fluid.rest_density);
  }
}

TEST(SummationDensity, TheFluidCompressesUnderGravityUntilTheWallsCarryItsWeight) {
  // From the uniform lattice, gravity compresses the fluid until p = c^2 (rho - rho0) balances
  // it: the summed density then grows downwards by rho0 g / c^2 per unit depth (hydrostatics),
  // and the walls carry the weight.
  Box box = make_box();
  const double g = 0.1;
  FluidModel fluid = fluid_under_gravity(box, g);
  fluid.summation_density = true;
  SolverGeometry geometry{box.length, box.info.y_min, box.info.y_max, 1.3 * box.spacing,
                          Kernel::wendland_c2};
  WCSPHSolver solver(std::move(box.particles), fluid, geometry, 2);
  const double weight_carried = weight_carried_by_walls(solver, 3000, 1000);
  const double weight = 1000 * g * box.length * box.height;
  EXPECT_NEAR(weight_carried, weight, 0.01 * weight);
  // the density gradient: a least-squares slope over the fluid away from the walls
  const ParticleArrays& p = solver.particles();
  double sy = 0, sr = 0, syy = 0, syr = 0, count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && p.y[i] > 0.2 * box.height && p.y[i] < 0.8 * box.height) {
      sy += p.y[i], sr += p.density[i], syy += p.y[i] * p.y[i], syr += p.y[i] * p.density[i];
      ++count;
    }
  const double slope = (count * syr - sy * sr) / (count * syy - sy * sy);
  const double hydrostatic =
      -fluid.rest_density * g / (fluid.speed_of_sound * fluid.speed_of_sound);
  EXPECT_NEAR(slope, hydrostatic, 0.05 * std::abs(hydrostatic));
}
