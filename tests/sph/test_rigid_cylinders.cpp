// Rigid cylinders: Newton-Euler integration, the contact force, and the fluid-body
// coupling (momentum balance, rigidity) on a small channel.
#include "sph/channel_lattice.h"
#include "sph/contact_force.h"
#include "sph/kernel.h"
#include "sph/rigid_cylinders.h"
#include "sph/wcsph_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

using namespace magchain::sph;

namespace {
// The solver on particles built from `lattice` (h = 1.3 dp); its bodies are the two walls
// and the lattice's cylinders.
std::unique_ptr<WCSPHSolver> channel_solver(const ChannelLattice& lattice, const LatticeInfo& info,
                                            ParticleArrays particles, double viscosity,
                                            double speed_of_sound, bool implicit = false,
                                            double theta = 1.0) {
  FluidModel fluid;
  fluid.implicit_viscosity = implicit;
  fluid.implicit_viscous_theta = theta;
  fluid.rest_density = lattice.rest_density;
  fluid.viscosity = viscosity;
  fluid.speed_of_sound = speed_of_sound;
  SolverGeometry geometry;
  geometry.length = lattice.length;
  geometry.y_min = info.y_min;
  geometry.y_max = info.y_max;
  geometry.smoothing_length = 1.3 * lattice.spacing;
  return std::make_unique<WCSPHSolver>(std::move(particles), fluid, geometry,
                                       2 + lattice.cylinder_centers.size());
}
} // namespace

TEST(RigidCylinders, MassAndInertiaOfTheExactCircle) {
  const RigidCylinder c = make_cylinder(0.01, 0.02, 0.00125, 1000);
  EXPECT_DOUBLE_EQ(c.mass, 1000 * M_PI * 0.00125 * 0.00125);
  EXPECT_DOUBLE_EQ(c.moment_of_inertia, 0.5 * c.mass * 0.00125 * 0.00125);
}

TEST(RigidCylinders, LeapFrogIsExactUnderConstantLoad) {
  // x(t) = a t^2 / 2 and theta(t) = alpha t^2 / 2 hold exactly at every step.
  RigidCylinderDynamics dynamics({make_cylinder(0.3, 0.5, 0.1, 2.0)}, 1.0);
  const auto& c = dynamics.cylinders()[0];
  const Load load{0.4, -0.2, 0.01};
  const double ax = load.force_x / c.mass, ay = load.force_y / c.mass;
  const double alpha = load.torque / c.moment_of_inertia;
  std::vector<RigidDisplacement> displacements;
  const double dt = 1e-2;
  double unwrapped_x = c.x;
  for (int n = 1; n <= 300; ++n) {
    dynamics.advance(dt, {load}, displacements, 0);
    unwrapped_x += displacements[0].dx;
    const double t = n * dt;
    EXPECT_NEAR(c.x, 0.3 + 0.5 * ax * t * t, 1e-12);
    EXPECT_NEAR(c.y, 0.5 + 0.5 * ay * t * t, 1e-12);
    EXPECT_NEAR(c.angle, 0.5 * alpha * t * t, 1e-12);
  }
  EXPECT_NEAR(unwrapped_x, c.x, 1e-12);
  // The motion handed to the fluid: centre wrapped into [0, L), velocity at t_n.
  std::vector<RigidMotion> motions;
  dynamics.motions_at_step(motions, 0);
  EXPECT_GE(motions[0].center_x, 0.0);
  EXPECT_LT(motions[0].center_x, 1.0);
  EXPECT_NEAR(motions[0].center_x, c.x - std::floor(c.x), 1e-12);
  EXPECT_NEAR(motions[0].velocity_x, ax * 300 * dt, 1e-12);
  EXPECT_NEAR(motions[0].angular_velocity, alpha * 300 * dt, 1e-12);
}

TEST(RigidCylinders, LeapFrogWithVaryingStepsIsExactUnderConstantLoad) {
  // The kick (dt_{n-1} + dt_n)/2 keeps V at the half steps, so x = a t^2 / 2 stays exact when
  // the step changes (a divided grid step); a kick of dt_n drifts at each change.
  RigidCylinderDynamics dynamics({make_cylinder(0.3, 0.5, 0.1, 2.0)}, 1.0);
  const auto& c = dynamics.cylinders()[0];
  const Load load{0.4, -0.2, 0.01};
  const double ax = load.force_x / c.mass, alpha = load.torque / c.moment_of_inertia;
  std::vector<RigidDisplacement> displacements;
  double t = 0;
  for (int n = 0; n < 200; ++n) {
    const double dt = n % 7 < 3 ? 1e-2 : 1e-2 / (1 + n % 4); // steps of 1, 1/2, 1/3, 1/4
    dynamics.advance(dt, {load}, displacements, 0);
    t += dt;
    EXPECT_NEAR(c.x, 0.3 + 0.5 * ax * t * t, 1e-12);
    EXPECT_NEAR(c.angle, 0.5 * alpha * t * t, 1e-12);
  }
}

TEST(RigidCylinders, FixedCylindersDoNotMove) {
  RigidCylinder c = make_cylinder(0.3, 0.5, 0.1, 2.0);
  c.fixed = true;
  RigidCylinderDynamics dynamics({c}, 1.0);
  std::vector<RigidDisplacement> d;
  dynamics.advance(0.1, {Load{1, 1, 1}}, d, 0);
  EXPECT_EQ(dynamics.cylinders()[0].x, 0.3);
  EXPECT_EQ(d[0].dx, 0.0);
  EXPECT_EQ(d[0].rotation, 0.0);
}

TEST(ContactForce, ShapeRangeAndSymmetry) {
  ContactModel model{0.01, 2.0, true};
  EXPECT_DOUBLE_EQ(model.force(0.01), 0.0);
  EXPECT_DOUBLE_EQ(model.force(0.02), 0.0);
  EXPECT_DOUBLE_EQ(model.force(0.005), 0.5);  // F_c (1/2)^2
  EXPECT_DOUBLE_EQ(model.force(0.0), 2.0);    // F_c at contact
  EXPECT_DOUBLE_EQ(model.force(-0.01), 8.0);  // keeps growing on overlap
  EXPECT_DOUBLE_EQ(model.stiffness(), 400.0); // 2 F_c / zeta

  // A pair across the periodic boundary x = 0 = L, oblique line of centres.
  const double a = 0.1, L = 1.0, H = 2.0;
  const std::vector<std::array<double, 2>> centers = {{{0.02, 1.0}}, {{0.995 - 0.19, 1.1}}};
  std::vector<std::array<double, 2>> forces;
  // Centre distance through the boundary: dx = 0.02 - (0.805 - 1) = 0.215, dy = -0.1.
  const ContactModel wide{0.05, 2.0, true};
  const ContactSummary s = contact_forces(centers, a, L, H, wide, forces);
  const double distance = std::hypot(0.215, 0.1), gap = distance - 2 * a;
  EXPECT_NEAR(s.min_pair_gap, gap, 1e-14);
  EXPECT_EQ(s.active_contacts, 1);
  const double f = wide.force(gap);
  EXPECT_GT(f, 0.0);
  EXPECT_NEAR(forces[0][0], f * 0.215 / distance, 1e-14); // pushes cylinder 1 towards +x
  EXPECT_NEAR(forces[0][1], -f * 0.1 / distance, 1e-14);
  EXPECT_DOUBLE_EQ(forces[0][0] + forces[1][0], 0.0); // equal and opposite
  EXPECT_DOUBLE_EQ(forces[0][1] + forces[1][1], 0.0);

  // Walls: a cylinder 0.004 above y = 0 is pushed up, nothing near the top wall.
  const std::vector<std::array<double, 2>> one = {{{0.5, a + 0.004}}};
  contact_forces(one, a, L, H, model, forces);
  EXPECT_NEAR(forces[0][1], model.force(0.004), 1e-14);
  model.walls = false;
  contact_forces(one, a, L, H, model, forces);
  EXPECT_DOUBLE_EQ(forces[0][1], 0.0);
}

TEST(ContactForce, StopsAnAttractedPairBeforeContact) {
  // Two cylinders released at gap zeta, pulled together by a constant attraction
  // F_a = F_c / 4 (no fluid). Energy conservation puts the turning point where
  // F_c zeta s^3 / 3 = F_a zeta s, s = 1 - gap/zeta: s = sqrt(3/4), gap = 0.134 zeta > 0.
  const double a = 0.00125, zeta = a / 18.75, density = 1000;
  ContactModel model{zeta, 1.0, false};
  RigidCylinderDynamics dynamics(
      {make_cylinder(0.01, 0.01, a, density), make_cylinder(0.01, 0.01 + 2 * a + zeta, a, density)},
      0.02);
  const double mass = dynamics.cylinders()[0].mass;
  const double dt = 0.2 * std::sqrt(0.5 * mass / model.stiffness()); // the run's contact limit
  std::vector<std::array<double, 2>> centers(2), forces;
  std::vector<RigidDisplacement> displacements;
  double smallest_gap = zeta;
  const double attraction = 0.25 * model.force_scale;
  for (int n = 0; n < 2000; ++n) {
    for (int k = 0; k < 2; ++k)
      centers[k] = {{dynamics.cylinders()[k].x, dynamics.cylinders()[k].y}};
    const ContactSummary s = contact_forces(centers, a, 0.02, 1.0, model, forces);
    smallest_gap = std::min(smallest_gap, s.min_pair_gap);
    dynamics.advance(dt,
                     {Load{forces[0][0], forces[0][1] + attraction, 0},
                      Load{forces[1][0], forces[1][1] - attraction, 0}},
                     displacements, 0);
  }
  const double expected = zeta * (1 - std::sqrt(0.75));
  EXPECT_GT(smallest_gap, 0.0);
  EXPECT_NEAR(smallest_gap / expected, 1.0, 0.05);
}

TEST(ContactForce, ImplicitContactHoldsTheEquilibriumGapAtTenTimesTheExplicitStep) {
  // The same attracted pair with the contact linearised in the body update
  // (add_contact_resistance, Contact/implicit) at 10 times the explicit contact limit: no
  // overlap, the contact oscillation damped (backward Euler), and the pair comes to rest at the
  // static equilibrium F_c s^2 = F_a, s = 1 - gap/zeta = 1/2, gap = zeta/2. The explicit update at
  // that step overshoots into overlap (checked too).
  const double a = 0.00125, zeta = a / 18.75, density = 1000, length = 0.02;
  ContactModel model{zeta, 1.0, false};
  auto run = [&](bool implicit, double& smallest_gap, double& final_gap) {
    RigidCylinderDynamics dynamics({make_cylinder(0.01, 0.01, a, density),
                                    make_cylinder(0.01, 0.01 + 2 * a + zeta, a, density)},
                                   length);
    const double mass = dynamics.cylinders()[0].mass;
    const double dt = 10 * 0.2 * std::sqrt(0.5 * mass / model.stiffness());
    std::vector<std::array<double, 2>> centers(2), forces;
    std::vector<RigidDisplacement> displacements;
    LinearResistance load;
    smallest_gap = zeta;
    const double attraction = 0.25 * model.force_scale;
    for (int n = 0; n < 400; ++n) {
      for (int k = 0; k < 2; ++k)
        centers[k] = {{dynamics.cylinders()[k].x, dynamics.cylinders()[k].y}};
      const ContactSummary s = contact_forces(centers, a, length, 1.0, model, forces);
      smallest_gap = std::min(smallest_gap, s.min_pair_gap);
      final_gap = s.min_pair_gap;
      if (implicit) {
        load.resistance.assign(36, 0.0);
        load.drive = {forces[0][0], forces[0][1], 0, forces[1][0], forces[1][1], 0};
        add_contact_resistance(centers, a, length, 1.0, model, dt, load.resistance);
        dynamics.advance(dt, {Load{0, attraction, 0}, Load{0, -attraction, 0}}, displacements, 0,
                         &load);
      } else {
        dynamics.advance(dt,
                         {Load{forces[0][0], forces[0][1] + attraction, 0},
                          Load{forces[1][0], forces[1][1] - attraction, 0}},
                         displacements, 0);
      }
    }
  };
  double smallest = 0, final = 0;
  run(true, smallest, final);
  // the linearisation at the current gap underestimates the quadratic force's stiffening,
  // so the pair overshoots once (measured: to 0.38 zeta), but stays well clear of contact
  EXPECT_GT(smallest, 0.3 * zeta);
  EXPECT_NEAR(final / (0.5 * zeta), 1.0, 1e-3);
  double explicit_smallest = 0, explicit_final = 0;
  run(false, explicit_smallest, explicit_final);
  EXPECT_LT(explicit_smallest, 0.0); // the explicit update at this step lets them overlap
}

namespace {

// A channel 16 dp x 24 dp, walls at rest, one cylinder of radius 4 dp in the middle.
struct CylinderChannel {
  double length = 0.008, height = 0.012, spacing = 0.0005, radius = 0.002;
  LatticeInfo info;
  std::unique_ptr<WCSPHSolver> solver;
  std::unique_ptr<RigidCylinderDynamics> dynamics;
  double viscosity = 1e-2, rest_density = 1000;
  // SPH/body coupling = monolithic: the cylinder's velocity solved with the fluid's
  bool monolithic = false;
  ImplicitBodySystem bodies;

  explicit CylinderChannel(bool implicit = false, double fluid_viscosity = 1e-2,
                           double cylinder_density = 1000, double theta = 1.0)
      : viscosity(fluid_viscosity) {
    ChannelLattice lattice;
    lattice.length = length;
    lattice.height = height;
    lattice.spacing = spacing;
    lattice.wall_layers = 3;
    lattice.rest_density = rest_density;
    lattice.cylinder_centers = {{{0.5 * length, 0.5 * height}}};
    lattice.cylinder_radius = radius;
    solver = channel_solver(lattice, info, build_channel_particles(lattice, info), viscosity, 0.5,
                            implicit, theta);
    dynamics = std::make_unique<RigidCylinderDynamics>(
        std::vector<RigidCylinder>{
            make_cylinder(0.5 * length, 0.5 * height, radius, cylinder_density)},
        length);
  }
  double time_step() const {
    const double h = 1.3 * spacing;
    return std::min(0.25 * h / 0.5, 0.125 * h * h * rest_density / viscosity);
  }
  // One coupled step: rates, Newton-Euler under the fluid's load, advance.
  // Linear momentum of the fluid and the cylinder (both at half steps).
  std::array<double, 2> momentum() const {
    const ParticleArrays& p = solver->particles();
    const RigidCylinder& cylinder = dynamics->cylinders()[0];
    double px = cylinder.mass * cylinder.vx, py = cylinder.mass * cylinder.vy;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i)) {
        px += p.mass[i] * p.vx[i];
        py += p.mass[i] * p.vy[i];
      }
    return {{px, py}};
  }
  // The cylinder's Newton-Euler rows for the next evaluate() (monolithic coupling): no other
  // load and no traction correction, as the loads step() applies are the pair forces' alone.
  void solve_cylinder_with_fluid() {
    const RigidCylinder& c = dynamics->cylinders()[0];
    bodies.bodies.assign(1, ImplicitBody{});
    ImplicitBody& body = bodies.bodies[0];
    body.body = 2;
    body.free = {{true, true, true}};
    body.inertia = {{c.mass, c.mass, c.moment_of_inertia}};
    body.velocity = {{c.vx, c.vy, c.omega}};
    body.radius = c.radius;
    solver->set_implicit_bodies(&bodies);
  }
  // Adds the walls' impulse of the last step (kick: its length) to `impulse`.
  void add_wall_impulse(double kick, std::array<double, 2>& impulse) const {
    const auto& loads = solver->body_loads();
    impulse[0] -= kick * (loads[0].force_x + loads[1].force_x);
    impulse[1] -= kick * (loads[0].force_y + loads[1].force_y);
  }
  void step(double dt, std::vector<RigidMotion>& motions,
            std::vector<RigidDisplacement>& displacements) {
    solver->set_time_step(dt);
    motions.assign(2, RigidMotion{});
    dynamics->motions_at_step(motions, 2);
    if (monolithic)
      solve_cylinder_with_fluid();
    ASSERT_TRUE(solver->evaluate(motions).ok);
    const BodyLoad& load = solver->body_loads()[2];
    displacements.assign(2, RigidDisplacement{});
    dynamics->advance(dt, {Load{load.force_x, load.force_y, load.torque}}, displacements, 2);
    const StepProblem problem = solver->advance(dt, displacements, motions);
    ASSERT_TRUE(problem.ok) << problem.message;
  }
};

} // namespace

TEST(FluidBodyCoupling, LinearMomentumOfFluidAndCylinderChangesOnlyByTheWallImpulse) {
  // A cylinder launched through fluid at rest between fixed walls: the momentum of fluid
  // plus cylinder (both at half steps) changes only by the impulse the walls exert.
  CylinderChannel channel;
  auto& cylinder = channel.dynamics->cylinders()[0];
  cylinder.vx = 2e-3;
  cylinder.vy = 1e-3;
  cylinder.omega = 0.5;
  auto momentum = [&]() { return channel.momentum(); };
  const auto initial = momentum();
  const double dt = channel.time_step();
  std::array<double, 2> impulse{{0.0, 0.0}};
  std::vector<RigidMotion> motions;
  std::vector<RigidDisplacement> displacements;
  for (int n = 0; n < 200; ++n) {
    const double kick = n == 0 ? 0.5 * dt : dt; // the first kick is a half step
    // The walls' loads at t_n are known after evaluate(): take them inside step().
    channel.step(dt, motions, displacements);
    channel.add_wall_impulse(kick, impulse);
  }
  const auto final = momentum();
  const double scale = cylinder.mass * 2e-3;
  EXPECT_NEAR((final[0] - initial[0] - impulse[0]) / scale, 0.0, 1e-11);
  EXPECT_NEAR((final[1] - initial[1] - impulse[1]) / scale, 0.0, 1e-11);
  // The fluid really took momentum from the cylinder (the test is not vacuous).
  EXPECT_LT(cylinder.vx, 0.9 * 2e-3);
}

TEST(FluidBodyCoupling, ImplicitViscousStepConservesMomentumAtFiveTimesTheViscousLimit) {
  // The same launched cylinder with the implicit viscous step (implicit_viscosity.h)
  // at 5 times the explicit limit 0.125 h^2/nu (dt x the viscous operator's diagonal
  // about 3): the momentum of fluid plus cylinder still changes only by the walls' impulse
  // (the fluid pairs and the fluid-body pairs act equally and oppositely at the solved
  // velocities), the fluid still takes the cylinder's momentum, and nothing blows up.
  // Viscosity 5 Pa s: the explicit limit (1.1e-5 s) is 31 times below the CFL one. The
  // cylinder is 100 times denser than the fluid, since its own update stays explicit: a
  // neutrally buoyant one would need dt 2 K a^2 / I < 2 (BodyLoad::viscous_coupling K).
  // Both theta = 1 (backward Euler) and theta = 1/2 (Crank-Nicolson: the pair forces at
  // the mean velocity are as antisymmetric).
  for (const double theta : {1.0, 0.5}) {
    SCOPED_TRACE("theta = " + std::to_string(theta));
    CylinderChannel channel(/*implicit=*/true, /*viscosity=*/5.0, /*cylinder_density=*/1e5, theta);
    auto& cylinder = channel.dynamics->cylinders()[0];
    cylinder.vx = 2e-3;
    cylinder.vy = 1e-3;
    cylinder.omega = 0.5;
    auto momentum = [&]() { return channel.momentum(); };
    const auto initial = momentum();
    const double h = 1.3 * channel.spacing;
    const double explicit_limit = 0.125 * h * h * channel.rest_density / channel.viscosity;
    const double dt = 5 * explicit_limit;
    ASSERT_LT(dt, 0.25 * h / 0.5); // still within the acoustic CFL limit
    std::array<double, 2> impulse{{0.0, 0.0}};
    double max_speed = 0;
    std::vector<RigidMotion> motions;
    std::vector<RigidDisplacement> displacements;
    for (int n = 0; n < 30; ++n) {
      const double kick = n == 0 ? 0.5 * dt : dt;
      channel.step(dt, motions, displacements);
      channel.add_wall_impulse(kick, impulse);
      const auto& summary = channel.solver->last_implicit_viscous_step();
      EXPECT_TRUE(summary.converged);
      EXPECT_GT(summary.iterations, 1u);
      EXPECT_GT(dt * summary.max_viscous_rate, 2.0); // an explicit step would be unstable
      const ParticleArrays& p = channel.solver->particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i))
          max_speed = std::max(max_speed, std::hypot(p.vx[i], p.vy[i]));
    }
    const auto final = momentum();
    const double scale = cylinder.mass * 2e-3;
    EXPECT_NEAR((final[0] - initial[0] - impulse[0]) / scale, 0.0, 1e-11);
    EXPECT_NEAR((final[1] - initial[1] - impulse[1]) / scale, 0.0, 1e-11);
    EXPECT_LT(cylinder.vx, 0.98 * 2e-3); // the heavy cylinder lost 4 % of its speed
    EXPECT_GT(cylinder.vx, 0.9 * 2e-3);
    // the fluid never moves faster than the cylinder's surface did
    EXPECT_LT(max_speed, std::hypot(2e-3, 1e-3) + 0.5 * channel.radius);
  }
}

TEST(FluidBodyCoupling, MonolithicBodyCouplingConservesMomentumWhereThePartitionedUpdateDiverges) {
  // A neutrally buoyant cylinder launched through fluid of viscosity 5 Pa s at 5 times the
  // explicit viscous limit. Its partitioned update (Newton-Euler after the fluid, under the
  // loads at t_n) is beyond its stability limit dt 2 K a^2 / I < 2 and diverges (checked
  // first). With its velocity solved with the fluid's (SPH/body coupling = monolithic,
  // implicit_viscosity.h), for theta = 1 and 1/2: the momentum of fluid plus cylinder changes
  // only by the walls' impulse, the kick under the reported loads gives the solved velocity
  // (the body rows and the loads are the same pair terms), and the fluid takes the
  // cylinder's momentum without overshoot.
  const double density = 1000, v0x = 2e-3, v0y = 1e-3, omega0 = 0.5;
  auto launch = [&](CylinderChannel& channel) {
    auto& cylinder = channel.dynamics->cylinders()[0];
    cylinder.vx = v0x;
    cylinder.vy = v0y;
    cylinder.omega = omega0;
  };
  auto time_step = [](const CylinderChannel& channel) {
    const double h = 1.3 * channel.spacing;
    return 5 * 0.125 * h * h * channel.rest_density / channel.viscosity;
  };
  {
    CylinderChannel channel(/*implicit=*/true, /*viscosity=*/5.0, density);
    launch(channel);
    const double dt = time_step(channel);
    const RigidCylinder& cylinder = channel.dynamics->cylinders()[0];
    double coupling = 0;
    bool diverged = false;
    std::vector<RigidMotion> motions;
    std::vector<RigidDisplacement> displacements;
    for (int n = 0; n < 60 && !diverged; ++n) {
      channel.solver->set_time_step(dt);
      motions.assign(2, RigidMotion{});
      channel.dynamics->motions_at_step(motions, 2);
      if (!channel.solver->evaluate(motions).ok) {
        diverged = true;
        break;
      }
      const BodyLoad& load = channel.solver->body_loads()[2];
      coupling = std::max(coupling, dt * 2 * load.viscous_coupling * cylinder.radius *
                                        cylinder.radius / cylinder.moment_of_inertia);
      displacements.assign(2, RigidDisplacement{});
      channel.dynamics->advance(dt, {Load{load.force_x, load.force_y, load.torque}}, displacements,
                                2);
      diverged = !channel.solver->advance(dt, displacements, motions).ok ||
                 !(std::abs(cylinder.omega) < 10 * omega0);
    }
    EXPECT_GT(coupling, 2.0);
    EXPECT_TRUE(diverged);
  }
  for (const double theta : {1.0, 0.5}) {
    SCOPED_TRACE("theta = " + std::to_string(theta));
    CylinderChannel channel(/*implicit=*/true, /*viscosity=*/5.0, density, theta);
    channel.monolithic = true;
    launch(channel);
    const auto& cylinder = channel.dynamics->cylinders()[0];
    const auto initial = channel.momentum();
    const double dt = time_step(channel);
    std::array<double, 2> impulse{{0.0, 0.0}};
    double max_speed = 0, max_omega = 0;
    std::vector<RigidMotion> motions;
    std::vector<RigidDisplacement> displacements;
    for (int n = 0; n < 30; ++n) {
      const double kick = n == 0 ? 0.5 * dt : dt;
      channel.step(dt, motions, displacements);
      channel.add_wall_impulse(kick, impulse);
      EXPECT_TRUE(channel.solver->last_implicit_viscous_step().converged);
      const std::vector<double>& solved = channel.bodies.new_velocity;
      EXPECT_NEAR(cylinder.vx, solved[0], 1e-6 * v0x);
      EXPECT_NEAR(cylinder.vy, solved[1], 1e-6 * v0x);
      EXPECT_NEAR(cylinder.omega, solved[2], 1e-6 * omega0);
      max_omega = std::max(max_omega, std::abs(cylinder.omega));
      const ParticleArrays& p = channel.solver->particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i))
          max_speed = std::max(max_speed, std::hypot(p.vx[i], p.vy[i]));
    }
    const auto final = channel.momentum();
    const double scale = cylinder.mass * v0x;
    EXPECT_NEAR((final[0] - initial[0] - impulse[0]) / scale, 0.0, 1e-11);
    EXPECT_NEAR((final[1] - initial[1] - impulse[1]) / scale, 0.0, 1e-11);
    EXPECT_LT(cylinder.vx, 0.5 * v0x); // the fluid took most of its momentum
    EXPECT_LE(max_omega, omega0);      // and its spin decays, no overshoot
    EXPECT_LT(max_speed, std::hypot(v0x, v0y) + omega0 * channel.radius);
  }
}

TEST(FluidBodyCoupling, MonolithicGhostVelocitiesMirrorTheSolvedBodyMotion) {
  // After a monolithic step the ghost velocities of the cylinder's particles are Adami's
  // no-slip mirror (wall_boundary.h) of the solved body velocity q^{n+1/2} and the new fluid
  // velocities: w_j = v_b(r_j) - sum_f W_jf (u_f - v_b(r_f)) / sum_f W_jf, recomputed here
  // over all pairs. This checks the rigid basis the solve uses for the ghosts,
  // (1 + sum beta) V + omega x rho_j, against the boundary condition itself.
  CylinderChannel channel(/*implicit=*/true, /*viscosity=*/5.0);
  channel.monolithic = true;
  auto& cylinder = channel.dynamics->cylinders()[0];
  cylinder.vx = 2e-3;
  cylinder.vy = -1e-3;
  cylinder.omega = 0.8;
  ParticleArrays& start = channel.solver->particles();
  for (std::size_t i = 0; i < start.size(); ++i)
    if (start.is_fluid(i)) // some shear flow, so that the fluid is not at rest
      start.vx[i] = 0.2 * (start.y[i] - 0.5 * channel.height);
  const double h = 1.3 * channel.spacing;
  const double dt = 5 * 0.125 * h * h * channel.rest_density / channel.viscosity;
  channel.solver->set_time_step(dt);
  std::vector<RigidMotion> motions(2);
  channel.dynamics->motions_at_step(motions, 2);
  const RigidCylinder& c = cylinder;
  channel.solve_cylinder_with_fluid();
  ASSERT_TRUE(channel.solver->evaluate(motions).ok);
  const std::vector<double>& q = channel.bodies.new_velocity;
  EXPECT_GT(std::abs(q[2] - c.omega), 0.01 * c.omega); // the solve did change the motion
  const ParticleArrays& p = channel.solver->particles();
  const double kick = 0.5 * dt; // the first step's half kick
  const WendlandC2 kernel(h);
  const double L = channel.length, cx = motions[2].center_x, cy = motions[2].center_y;
  auto periodic = [L](double dx) { return dx - L * std::round(dx / L); };
  auto rigid = [&](double x, double y) { // v_b at the new body velocity
    const double rx = periodic(x - cx), ry = y - cy;
    return std::array<double, 2>{{q[0] - q[2] * ry, q[1] + q[2] * rx}};
  };
  double worst = 0, largest = 0;
  int checked = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.body[j] != 2)
      continue;
    double sum_w = 0, dev_x = 0, dev_y = 0;
    for (std::size_t f = 0; f < p.size(); ++f) {
      if (!p.is_fluid(f))
        continue;
      const double r = std::hypot(periodic(p.x[j] - p.x[f]), p.y[j] - p.y[f]);
      if (!(r < kernel.support))
        continue;
      const double w = kernel.value(r);
      const auto vb = rigid(p.x[f], p.y[f]);
      dev_x += w * (p.vx[f] + kick * p.ax[f] - vb[0]); // u_f = v^{n-1/2} + k a
      dev_y += w * (p.vy[f] + kick * p.ay[f] - vb[1]);
      sum_w += w;
    }
    if (!(sum_w > 0))
      continue;
    const auto vb = rigid(p.x[j], p.y[j]);
    const double wx = vb[0] - dev_x / sum_w, wy = vb[1] - dev_y / sum_w;
    worst = std::max(worst, std::hypot(p.viscous_vx[j] - wx, p.viscous_vy[j] - wy));
    largest = std::max(largest, std::hypot(wx, wy));
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(largest, 1e-3);
  EXPECT_LT(worst, 1e-6 * largest);
}

TEST(FluidBodyCoupling, CylinderParticlesMoveRigidly) {
  // After many steps of translation and rotation the cylinder's particles keep their
  // mutual distances and their distance to the integrated centre.
  CylinderChannel channel;
  auto& cylinder = channel.dynamics->cylinders()[0];
  cylinder.vx = 3e-3;
  cylinder.omega = 2.0;
  auto snapshot = [&]() {
    std::map<std::int64_t, std::array<double, 2>> positions;
    const ParticleArrays& p = channel.solver->particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.body[i] == 2)
        positions[p.id[i]] = {{p.x[i], p.y[i]}};
    return positions;
  };
  const auto before = snapshot();
  ASSERT_GT(before.size(), 30u);
  const double dt = channel.time_step();
  std::vector<RigidMotion> motions;
  std::vector<RigidDisplacement> displacements;
  for (int n = 0; n < 300; ++n)
    channel.step(dt, motions, displacements);
  const auto after = snapshot();
  const double L = channel.length;
  auto periodic = [L](double dx) { return dx - L * std::round(dx / L); };
  const double cx = cylinder.x, cy = cylinder.y;
  EXPECT_GT(std::abs(cylinder.angle), 0.05); // it did rotate
  double worst = 0;
  for (auto i = before.begin(); i != before.end(); ++i) {
    const auto& bi = i->second;
    const auto& ai = after.at(i->first);
    // Distance to the centre, which moved from the initial one.
    const double r0 = std::hypot(bi[0] - 0.5 * L, bi[1] - 0.5 * channel.height);
    const double r1 = std::hypot(periodic(ai[0] - cx), ai[1] - cy);
    worst = std::max(worst, std::abs(r1 - r0));
    for (auto j = std::next(i); j != before.end(); ++j) {
      const auto& bj = j->second;
      const auto& aj = after.at(j->first);
      const double d0 = std::hypot(periodic(bi[0] - bj[0]), bi[1] - bj[1]);
      const double d1 = std::hypot(periodic(ai[0] - aj[0]), ai[1] - aj[1]);
      worst = std::max(worst, std::abs(d1 - d0));
    }
  }
  EXPECT_LT(worst, 1e-12 * channel.length / channel.spacing);
}

namespace {

// Torque on a cylinder of radius a in a channel whose fluid co-rotates rigidly with it at
// Omega = 1 about its centre (one evaluation, a/dp given), with the traction correction.
double co_rotation_torque(double particles_per_radius) {
  const double a = 0.00125, H = 0.01, L = 0.01, dp = a / particles_per_radius;
  const double eta = 1, rho = 32000;
  ChannelLattice lattice;
  lattice.length = L;
  lattice.height = H;
  lattice.spacing = dp;
  lattice.wall_layers = 3;
  lattice.rest_density = rho;
  lattice.cylinder_centers = {{{L / 2, H / 2}}};
  lattice.cylinder_radius = a;
  LatticeInfo info;
  ParticleArrays p = build_channel_particles(lattice, info);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      p.vx[i] = -(p.y[i] - H / 2);
      p.vy[i] = p.x[i] - L / 2;
    }
  const auto solver = channel_solver(lattice, info, std::move(p), eta, 0.2);
  std::vector<RigidMotion> motions(3);
  motions[2].center_x = L / 2;
  motions[2].center_y = H / 2;
  motions[2].angular_velocity = 1;
  EXPECT_TRUE(solver->evaluate(motions).ok);
  return solver->body_loads()[2].torque + laplacian_traction_torque_correction(eta, a, 1.0);
}

} // namespace

TEST(FluidBodyCoupling, CoRotatingFluidExertsAlmostNoTorque) {
  // Newtonian fluid in rigid co-rotation exerts no torque. The Laplacian viscous form's
  // pair forces alone give +2 pi eta a^2 Omega (half the rotational resistance 4 pi eta
  // a^2); with the traction correction the residual is a discretisation error (measured:
  // 1.7, 1.7, 0.5 % of 4 pi eta a^2 at a/dp = 4, 8, 16 with the pair forces applied at the
  // pair midpoints; 12, 7, 3 % with the fluid particles' lever arms, fluid_forces.h).
  const double scale = 4 * M_PI * 1.0 * 0.00125 * 0.00125;
  const double r4 = co_rotation_torque(4) / scale, r8 = co_rotation_torque(8) / scale,
               r16 = co_rotation_torque(16) / scale;
  std::cerr << "residual torque / (4 pi eta a^2 Omega): a/dp = 4: " << r4 << ", 8: " << r8
            << ", 16: " << r16 << "\n";
  EXPECT_LT(std::abs(r4), 0.03);
  EXPECT_LT(std::abs(r8), 0.03);
  EXPECT_LT(std::abs(r16), 0.01);
  EXPECT_LT(std::abs(r16), std::abs(r8));
}

// Plane Couette flow u = gdot y between walls at y = 0 and y = H (the bottom one at rest):
// the fluid exerts the traction eta gdot along +x on the bottom wall, at y = 0. Its moment
// about a point c = (x, -D) below the surface is -D F_x for every D; the body torque (pair
// forces applied at the pair midpoints) has -(D + y_e) F_x with an effective lever height
// y_e, which should be small against dp (measured 0.019 dp; with the fluid particle's
// position as the lever arm it was 0.57 dp, about half a pair distance).
TEST(FluidBodyCoupling, WallTractionActsAtTheWallSurface) {
  const double H = 0.01, L = 0.005, dp = H / 32, eta = 1, rho = 1000, gdot = 1;
  ChannelLattice lattice;
  lattice.length = L;
  lattice.height = H;
  lattice.spacing = dp;
  lattice.wall_layers = 3;
  lattice.rest_density = rho;
  LatticeInfo info;
  ParticleArrays p = build_channel_particles(lattice, info);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i))
      p.vx[i] = gdot * p.y[i];
  const auto solver = channel_solver(lattice, info, std::move(p), eta, 0.2);
  std::vector<RigidMotion> motions(2);
  const double D = 0.002;
  motions[0].center_y = -D;
  motions[1].velocity_x = gdot * H;
  ASSERT_TRUE(solver->evaluate(motions).ok);
  const BodyLoad& bottom = solver->body_loads()[0];
  EXPECT_NEAR(bottom.force_x / (eta * gdot * L), 1, 0.02); // the traction itself
  const double lever_height = -bottom.torque / bottom.force_x - D;
  std::cerr << "effective lever height / dp = " << lever_height / dp << "\n";
  EXPECT_LT(std::abs(lever_height), 0.1 * dp);
}

TEST(RigidCylinders, FixedCylinderTurnsAtItsPrescribedRate) {
  RigidCylinder c = make_cylinder(0.3, 0.5, 0.1, 2.0);
  c.fixed = true;
  c.omega = -0.5;
  RigidCylinderDynamics dynamics({c}, 1.0);
  std::vector<RigidMotion> motions;
  std::vector<RigidDisplacement> d;
  for (int n = 0; n < 3; ++n) {
    dynamics.motions_at_step(motions, 0);
    EXPECT_EQ(motions[0].angular_velocity, -0.5); // whatever the load
    EXPECT_EQ(motions[0].velocity_x, 0.0);
    dynamics.advance(0.1, {Load{1, 1, 1}}, d, 0);
    EXPECT_EQ(d[0].dx, 0.0);
    EXPECT_DOUBLE_EQ(d[0].rotation, -0.05);
  }
  EXPECT_EQ(dynamics.cylinders()[0].x, 0.3);
  EXPECT_DOUBLE_EQ(dynamics.cylinders()[0].angle, -0.15);
}
