#include "src/run/channel_flow.h"

#include <algorithm>
#include <cmath>

namespace magchain {

namespace {
// Velocity scale: the wall speed, the centreline speed of the body-force-driven flow or the
// surface speed of prescribed rotating cylinders.
double flow_velocity_scale(const Scene& scene) {
  return std::max({scene.flow.wall_speed(scene.domain.height),
                   scene.flow.poiseuille_speed(scene.domain.height, scene.kinematic_viscosity()),
                   std::abs(scene.particles.angular_velocity) * scene.particles.radius, 1e-12});
}
} // namespace

double speed_of_sound_for(const Scene& scene, double body_acceleration) {
  if (scene.sph.speed_of_sound > 0)
    return scene.sph.speed_of_sound;
  const double delta = scene.sph.density_variation;
  const double nu = scene.kinematic_viscosity();
  const double velocity = flow_velocity_scale(scene);
  double length_scale = scene.domain.height;
  if (scene.particles.count() > 0)
    length_scale = std::min(length_scale, scene.particles.radius);
  // Morris et al. (1997) eq. (4): c^2 >= max(V^2, nu V / L, F L) / delta, F the largest body
  // force per unit mass (the fluid's g or the cylinders' magnetic loads).
  const double force = std::max(body_acceleration, std::abs(scene.flow.body_force));
  return std::sqrt(
      std::max({velocity * velocity, nu * velocity / length_scale, force * length_scale}) / delta);
}

ChannelFlow build_channel_flow(const Scene& scene, double body_acceleration) {
  ChannelFlow flow;
  flow.spacing = scene.particle_spacing();
  flow.smoothing_length = scene.sph.smoothing_length_factor * flow.spacing;
  const sph::Kernel kernel = scene.sph.kernel;
  const double support_factor = sph::support_factor(kernel);

  sph::ChannelLattice lattice;
  lattice.length = scene.domain.length;
  lattice.height = scene.domain.height;
  lattice.spacing = flow.spacing;
  lattice.wall_layers =
      static_cast<int>(std::ceil(support_factor * flow.smoothing_length / flow.spacing));
  lattice.rest_density = scene.fluid.density;
  lattice.cylinder_centers = scene.particles.centers;
  lattice.cylinder_radius = scene.particles.radius;
  lattice.cylinder_shell = support_factor * flow.smoothing_length + 2.0 * flow.spacing;
  sph::ParticleArrays particles = sph::build_channel_particles(lattice, flow.lattice);
  flow.bodies = ChannelFlow::first_cylinder_body + scene.particles.count();
  std::vector<sph::RigidCylinder> cylinders;
  for (const auto& c : scene.particles.centers) {
    cylinders.push_back(
        sph::make_cylinder(c[0], c[1], scene.particles.radius, scene.cylinder_density()));
    cylinders.back().fixed = scene.particles.fixed;
    cylinders.back().hold_center = scene.particles.hold_centers;
    if (scene.particles.fixed)
      cylinders.back().omega = scene.particles.angular_velocity;
  }
  flow.cylinders = sph::RigidCylinderDynamics(std::move(cylinders), scene.domain.length);
  flow.contact.range = scene.contact_range();
  flow.contact.force_scale = scene.contact_force_scale();
  flow.contact.walls = scene.contact.walls;
  if (scene.particles.count() > 0 && !scene.particles.fixed) {
    flow.lubrication.viscosity = scene.fluid.viscosity;
    flow.lubrication.cutoff_gap = scene.lubrication.cutoff_in_spacings * flow.spacing;
    flow.lubrication.minimum_gap = scene.lubrication.minimum_gap_in_spacings * flow.spacing;
    flow.lubrication.walls = scene.lubrication.walls;
  }

  flow.walls = WallKinematics::from_scene(scene);
  if (scene.flow.initial_velocity == InitialVelocity::linear_shear) {
    const double u0 = flow.walls.speed(0.0);
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.is_fluid(i))
        particles.vx[i] = u0 * (2.0 * particles.y[i] / scene.domain.height - 1.0);
  }

  flow.speed_of_sound = speed_of_sound_for(scene, body_acceleration);
  sph::FluidModel fluid;
  fluid.rest_density = scene.fluid.density;
  fluid.viscosity = scene.fluid.viscosity;
  fluid.speed_of_sound = flow.speed_of_sound;
  fluid.background_pressure = scene.sph.background_pressure * scene.fluid.density *
                              flow.speed_of_sound * flow.speed_of_sound;
  // Transport pressure p_t = factor x rho c_flow^2, c_flow the speed of sound of the flow
  // alone (Morris' conditions without the cylinders' magnetic loads): those loads raise c
  // but not the flow's deformation, which is what disorders the particles, and the shift
  // dv~ = tau/2 b grows like p_t (docs/method.md, "Particle transport").
  flow.transport_speed_of_sound = speed_of_sound_for(scene, 0.0);
  if (scene.sph.transport_velocity)
    fluid.transport_pressure = scene.sph.transport_pressure * scene.fluid.density *
                               flow.transport_speed_of_sound * flow.transport_speed_of_sound;
  fluid.corrected_viscosity = scene.sph.corrected_viscosity;
  fluid.implicit_viscosity = scene.sph.implicit_viscosity;
  fluid.implicit_viscous_theta = scene.sph.implicit_viscous_theta;
  fluid.implicit_viscous_tolerance = scene.sph.implicit_viscous_tolerance;
  fluid.implicit_viscous_two_level = scene.sph.implicit_viscous_two_level;
  fluid.projection = scene.sph.projection;
  fluid.summation_density = scene.sph.summation_density;
  fluid.projection_tolerance = scene.sph.projection_tolerance;
  fluid.projection_density_relaxation = scene.sph.projection_density_relaxation;
  fluid.projection_incremental = scene.sph.projection_incremental;
  fluid.projection_preconditioner = scene.sph.projection_preconditioner == "incomplete cholesky"
                                        ? sph::PressurePreconditioner::incomplete_cholesky
                                    : scene.sph.projection_preconditioner == "two-level"
                                        ? sph::PressurePreconditioner::two_level
                                        : sph::PressurePreconditioner::jacobi;
  fluid.body_force_x = scene.flow.body_force;
  // Constant time step: acoustic CFL with the wall speed, and the viscous limit. The explicit
  // step (all limits) is also the transport shift's tau with SPH/transport shift time = explicit.
  const double h = flow.smoothing_length;
  const double nu = scene.kinematic_viscosity();
  // projection: the advection CFL dt <= CFL h / U instead of the acoustic one, and the force
  // condition for the cylinders' loads as well (with them in body_acceleration)
  auto time_step = [&](bool viscous_limit, bool contact_limit, bool incompressible = false) {
    double dt = scene.sph.cfl_number * h / (flow.speed_of_sound + flow.walls.wall_speed);
    if (incompressible) {
      dt = scene.sph.cfl_number * h / std::max(flow_velocity_scale(scene), flow.walls.wall_speed);
      if (body_acceleration > 0)
        dt = std::min(dt, 0.25 * std::sqrt(h / body_acceleration));
    }
    if (viscous_limit)
      dt = std::min(dt, scene.sph.viscous_time_step_factor * h * h / nu);
    if (scene.flow.body_force != 0) // force condition, dt <= 0.25 sqrt(h / |g|) (Morris et al.)
      dt = std::min(dt, 0.25 * std::sqrt(h / std::abs(scene.flow.body_force)));
    if (contact_limit && flow.contact_time_step > 0)
      dt = std::min(dt, flow.contact_time_step);
    if (scene.flow.mode == FlowMode::saos) {
      // A whole number of steps per period keeps the sampling phase-locked.
      const double period = 2.0 * M_PI / scene.flow.angular_frequency;
      dt = period / std::ceil(period / dt);
    }
    return dt;
  };
  if (scene.particles.count() > 0 && !scene.particles.fixed && flow.contact.stiffness() > 0) {
    // Explicit contact: 0.2 sqrt(m_reduced / k) resolves the contact oscillation (period
    // 2 pi sqrt(m_reduced / k)) with about 30 steps; m_reduced = m/2 for a pair.
    const double mass =
        scene.cylinder_density() * M_PI * scene.particles.radius * scene.particles.radius;
    flow.contact_time_step = 0.2 * std::sqrt(0.5 * mass / flow.contact.stiffness());
  }
  // the implicit viscous step has no viscous limit; Contact/implicit (linearised in the body
  // update) no contact limit
  const double dt =
      time_step(!scene.sph.implicit_viscosity, !scene.contact.implicit, scene.sph.projection);
  flow.time_step = dt;
  fluid.projection_relaxation_step = dt; // alpha per step of the scene (a divided step's share)
  if (scene.sph.transport_shift_explicit_step && fluid.transport_pressure > 0)
    fluid.transport_shift_time = time_step(true, true);
  else if (scene.sph.projection && fluid.transport_pressure > 0) {
    // The weakly compressible run's dt (the same shift per unit time, so the same ordering),
    // but at most 0.25 rho h^2 / (p_t dt): the shift dt tau/2 b is an explicit diffusion of
    // the particle positions with coefficient tau p_t dt / rho, stable below about h^2 / 2
    // (Lind et al. 2012).
    const double weakly_compressible_step =
        time_step(!scene.sph.implicit_viscosity, !scene.contact.implicit);
    fluid.transport_shift_time =
        std::min(weakly_compressible_step,
                 0.25 * scene.fluid.density * h * h / (fluid.transport_pressure * dt));
  }
  sph::SolverGeometry geometry;
  geometry.length = scene.domain.length;
  geometry.y_min = flow.lattice.y_min;
  geometry.y_max = flow.lattice.y_max;
  geometry.smoothing_length = flow.smoothing_length;
  geometry.kernel = kernel;
  flow.solver =
      std::make_unique<sph::WCSPHSolver>(std::move(particles), fluid, geometry, flow.bodies);
  flow.solver->set_time_step(flow.time_step);

  return flow;
}

void ChannelFlow::wall_motions(double t, std::vector<sph::RigidMotion>& motions) const {
  motions.resize(bodies);
  const double u = walls.speed(t), a = walls.acceleration(t);
  motions[0] = sph::RigidMotion{};
  motions[0].velocity_x = -u;
  motions[0].acceleration_x = -a;
  motions[1] = sph::RigidMotion{};
  motions[1].velocity_x = u;
  motions[1].acceleration_x = a;
}

void ChannelFlow::wall_displacements(double t, double dt,
                                     std::vector<sph::RigidDisplacement>& d) const {
  d.resize(bodies);
  const double s = walls.displacement(t, dt);
  d[0] = {-s, 0.0, 0.0};
  d[1] = {s, 0.0, 0.0};
}

void wall_shear_stress(const std::vector<sph::BodyLoad>& loads, double length, double& sigma_bottom,
                       double& sigma_top) {
  sigma_bottom = loads[0].force_x / length;
  sigma_top = -loads[1].force_x / length;
}

} // namespace magchain
