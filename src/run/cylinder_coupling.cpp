#include "src/run/cylinder_coupling.h"

#include "src/run/run_messages.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace magchain {

namespace {

constexpr std::size_t first_body = ChannelFlow::first_cylinder_body;

void accumulate(sph::Load& sum, const sph::Load& load) {
  sum.force_x += load.force_x;
  sum.force_y += load.force_y;
  sum.torque += load.torque;
}

void divide(sph::Load& sum, long count) {
  const double scale = count > 0 ? 1.0 / count : NAN;
  sum.force_x *= scale;
  sum.force_y *= scale;
  sum.torque *= scale;
}

} // namespace

CylinderCoupling::CylinderCoupling(const Scene& scene, const RunOptions& options, ChannelFlow& flow,
                                   double time_step, double average_end, RunResult& result)
    : scene_(scene), options_(options), flow_(flow), result_(result), dt_(time_step),
      count_(flow.cylinders.cylinders().size()),
      implicit_contact_(scene.contact.implicit && count_ > 0),
      monolithic_(scene.sph.monolithic_body_coupling && count_ > 0),
      late_from_(0.5 * (options.load_average_from + average_end)), centers_(count_),
      initial_centers_(count_), contact_(count_), loads_(count_), total_loads_(count_),
      body_velocities_(3 * count_, 0.0) {
  for (std::size_t k = 0; k < count_; ++k)
    initial_centers_[k] = {{flow.cylinders.cylinders()[k].x, flow.cylinders.cylinders()[k].y}};
  contact_summary_.min_pair_gap = contact_summary_.min_wall_gap = INFINITY;
  implicit_bodies_.bodies.resize(count_);
  if (monolithic_)
    flow.solver->set_implicit_bodies(&implicit_bodies_);
  if (options.load_average_from >= 0) {
    result.hydrodynamic_mean.assign(count_, sph::Load{});
    result.hydrodynamic_mean_late.assign(count_, sph::Load{});
    result.rotation_rate_mean.assign(count_, 0.0);
  }
}

sph::StepProblem CylinderCoupling::position_loads(double t,
                                                  const std::vector<sph::RigidMotion>& motions,
                                                  MagneticCoupling& magnetic,
                                                  dealii::TimerOutput& timer,
                                                  double& smallest_gap) {
  sph::StepProblem problem;
  const auto& cylinders = flow_.cylinders.cylinders();
  for (std::size_t k = 0; k < count_; ++k)
    centers_[k] = {{cylinders[k].x, cylinders[k].y}};
  contact_summary_ = sph::contact_forces(centers_, scene_.particles.radius, scene_.domain.length,
                                         scene_.domain.height, flow_.contact, contact_);
  magnetic_loads_ = nullptr;
  if (magnetic.active()) {
    dealii::TimerOutput::Scope scope(timer, magnetic_stage_name(magnetic));
    try {
      magnetic_loads_ = &magnetic.loads(centers_, t);
    } catch (const std::exception& error) {
      // e.g. no valid mesh for this configuration: stop like an unstable run (the summary
      // and everything written so far are kept)
      problem = {false, magnetic_failure_message(error, smallest_current_gap(), flow_.spacing)};
    }
  }
  sph::find_lubricated_gaps(centers_, scene_.particles.radius, scene_.domain.length,
                            scene_.domain.height, flow_.lubrication, lubricated_gaps_);
  film_loads(motions);
  if (implicit_contact_)
    implicit_contact_load();
  smallest_gap =
      std::min({smallest_gap, contact_summary_.min_pair_gap, contact_summary_.min_wall_gap});
  if (monolithic_)
    monolithic_rows();
  return problem;
}

// The films below h_c: their linear load (applied implicitly) and their reaction on the walls.
void CylinderCoupling::film_loads(const std::vector<sph::RigidMotion>& motions) {
  film_wall_force_ = {{0.0, 0.0}};
  if (lubricated_gaps_.empty())
    return;
  ++film_steps_;
  const double bottom_wall_velocity = motions[0].velocity_x;
  const double top_wall_velocity = motions[1].velocity_x;
  sph::assemble_lubrication(lubricated_gaps_, count_, bottom_wall_velocity, top_wall_velocity,
                            film_load_.resistance, film_load_.drive);
  for (std::size_t k = 0; k < count_; ++k) {
    body_velocities_[3 * k] = motions[first_body + k].velocity_x;
    body_velocities_[3 * k + 1] = motions[first_body + k].velocity_y;
    body_velocities_[3 * k + 2] = motions[first_body + k].angular_velocity;
  }
  film_wall_force_ = sph::wall_lubrication_forces(lubricated_gaps_, body_velocities_,
                                                  bottom_wall_velocity, top_wall_velocity);
}

// Contact/implicit: drive F^n and resistance dt K (sph/contact_force.h), added to the film's.
void CylinderCoupling::implicit_contact_load() {
  const std::size_t unknowns = 3 * count_;
  if (lubricated_gaps_.empty()) {
    body_implicit_load_.resistance.assign(unknowns * unknowns, 0.0);
    body_implicit_load_.drive.assign(unknowns, 0.0);
  } else {
    body_implicit_load_.resistance = film_load_.resistance; // capacity kept: no allocation
    body_implicit_load_.drive = film_load_.drive;
  }
  sph::add_contact_resistance(centers_, scene_.particles.radius, scene_.domain.length,
                              scene_.domain.height, flow_.contact, dt_,
                              body_implicit_load_.resistance);
  for (std::size_t k = 0; k < count_; ++k) {
    body_implicit_load_.drive[3 * k] += contact_[k][0];
    body_implicit_load_.drive[3 * k + 1] += contact_[k][1];
  }
}

// The cylinders' Newton-Euler rows of the implicit viscous step: everything but the fluid's
// load (and, with Contact/implicit, the contact, which is in R).
void CylinderCoupling::monolithic_rows() {
  const double explicit_contact = implicit_contact_ ? 0.0 : 1.0;
  const sph::FluidModel& fluid = flow_.solver->fluid();
  const auto& cylinders = flow_.cylinders.cylinders();
  for (std::size_t k = 0; k < count_; ++k) {
    const sph::RigidCylinder& c = cylinders[k];
    sph::ImplicitBody& body = implicit_bodies_.bodies[k];
    body.body = first_body + k;
    body.free = {{!c.fixed && !c.hold_center, !c.fixed && !c.hold_center, !c.fixed}};
    body.inertia = {{c.mass, c.mass, c.moment_of_inertia}};
    body.velocity = {
        {c.fixed || c.hold_center ? 0.0 : c.vx, c.fixed || c.hold_center ? 0.0 : c.vy, c.omega}};
    const double magnetic_force_x = magnetic_loads_ ? (*magnetic_loads_)[k].force_x : 0.0;
    const double magnetic_force_y = magnetic_loads_ ? (*magnetic_loads_)[k].force_y : 0.0;
    const double magnetic_torque = magnetic_loads_ ? (*magnetic_loads_)[k].torque : 0.0;
    body.external_load = {
        {magnetic_force_x + explicit_contact * contact_[k][0] + c.mass * fluid.body_force_x,
         magnetic_force_y + explicit_contact * contact_[k][1] + c.mass * fluid.body_force_y,
         magnetic_torque}};
    body.rotational_damping = 2.0 * M_PI * scene_.fluid.viscosity * c.radius * c.radius;
    body.radius = c.radius;
  }
  implicit_bodies_.resistance = implicit_contact_          ? &body_implicit_load_
                                : lubricated_gaps_.empty() ? nullptr
                                                           : &film_load_;
}

// The angular velocity of the traction correction: Omega^n, or with monolithic coupling the
// solve's omegabar = theta Omega^{n+1/2} + (1 - theta) Omega^{n-1/2}.
double
CylinderCoupling::traction_angular_velocity(std::size_t k,
                                            const std::vector<sph::RigidMotion>& motions) const {
  if (!monolithic_)
    return motions[first_body + k].angular_velocity;
  const double theta = scene_.sph.implicit_viscous_theta;
  return theta * implicit_bodies_.new_velocity[3 * k + 2] +
         (1.0 - theta) * implicit_bodies_.bodies[k].velocity[2];
}

sph::StepProblem CylinderCoupling::body_loads(bool first_step_of_run, bool sample, double t,
                                              const std::vector<sph::RigidMotion>& motions) {
  const sph::WCSPHSolver& solver = *flow_.solver;
  const auto& cylinders = flow_.cylinders.cylinders();
  const bool averaging =
      sample && options_.load_average_from >= 0 && t >= options_.load_average_from;
  sph::StepProblem problem;
  for (std::size_t k = 0; k < count_; ++k) {
    const sph::BodyLoad& hydro = solver.body_loads()[first_body + k];
    CylinderLoads& l = loads_[k];
    // Pair-force torque (Laplacian viscous form) + its traction correction.
    l.hydrodynamic = {hydro.force_x, hydro.force_y,
                      hydro.torque + sph::laplacian_traction_torque_correction(
                                         scene_.fluid.viscosity, scene_.particles.radius,
                                         traction_angular_velocity(k, motions))};
    if (averaging) {
      accumulate(result_.hydrodynamic_mean[k], l.hydrodynamic);
      result_.rotation_rate_mean[k] += motions[first_body + k].angular_velocity;
      if (t >= late_from_)
        accumulate(result_.hydrodynamic_mean_late[k], l.hydrodynamic);
    }
    l.magnetic = magnetic_loads_ ? (*magnetic_loads_)[k] : sph::Load{};
    l.contact = {contact_[k][0], contact_[k][1], 0.0};
    // The film at t_n (reported; advance() applies it at q^{n+1/2}).
    l.lubrication =
        lubricated_gaps_.empty() ? sph::Load{} : film_load_.on_cylinder(k, body_velocities_);
    record_coupling_numbers(first_step_of_run, k, hydro);
    if (!cylinders[k].fixed)
      record_work(first_step_of_run, k, motions[first_body + k]);
    // (with Contact/implicit the contact force is in body_implicit_load_ instead)
    const double explicit_contact = implicit_contact_ ? 0.0 : 1.0;
    const double mass = cylinders[k].mass;
    total_loads_[k] = {
        l.hydrodynamic.force_x + l.magnetic.force_x + explicit_contact * l.contact.force_x +
            mass * solver.fluid().body_force_x,
        l.hydrodynamic.force_y + l.magnetic.force_y + explicit_contact * l.contact.force_y +
            mass * solver.fluid().body_force_y,
        l.hydrodynamic.torque + l.magnetic.torque};
    if (monolithic_ && implicit_bodies_.resistance)
      // the film and implicit contact at the solved q^{n+1/2} (backward Euler, as in the
      // solve): the kick under total_loads_ gives the solved velocities up to the residual,
      // with every load equal and opposite to its reaction
      accumulate(total_loads_[k],
                 implicit_bodies_.resistance->on_cylinder(k, implicit_bodies_.new_velocity));
    if (const sph::StepProblem check = check_cylinder(k); !check.ok)
      problem = check;
  }
  if (problem.ok && averaging) {
    ++result_.hydrodynamic_mean_steps;
    if (t >= late_from_)
      ++late_steps_;
  }
  return problem;
}

// Stiffness of the explicit body update (BodyLoad::viscous_coupling), plus that of the
// traction correction for the rotation.
void CylinderCoupling::record_coupling_numbers(bool first_step_of_run, std::size_t k,
                                               const sph::BodyLoad& hydro) {
  const sph::RigidCylinder& c = flow_.cylinders.cylinders()[k];
  const double a = scene_.particles.radius;
  const double rotational =
      dt_ * (2.0 * hydro.viscous_coupling * a * a + 2.0 * M_PI * scene_.fluid.viscosity * a * a) /
      c.moment_of_inertia;
  const double translational = dt_ * 2.0 * hydro.viscous_coupling / c.mass;
  if (first_step_of_run)
    result_.rotational_coupling_initial = std::max(result_.rotational_coupling_initial, rotational);
  result_.rotational_coupling_max = std::max(result_.rotational_coupling_max, rotational);
  result_.translational_coupling_max = std::max(result_.translational_coupling_max, translational);
}

// Energy budget at t_n: the power of each load on the body's motion.
void CylinderCoupling::record_work(bool first_step_of_run, std::size_t k,
                                   const sph::RigidMotion& v) {
  const sph::RigidCylinder& c = flow_.cylinders.cylinders()[k];
  const CylinderLoads& l = loads_[k];
  auto power = [&v](const sph::Load& f) {
    return f.force_x * v.velocity_x + f.force_y * v.velocity_y + f.torque * v.angular_velocity;
  };
  RunResult::BodyWork& w = result_.body_work;
  w.hydrodynamic += dt_ * power(l.hydrodynamic);
  w.magnetic += dt_ * power(l.magnetic);
  w.contact += dt_ * power(l.contact);
  w.film += dt_ * power(l.lubrication);
  const double kinetic =
      0.5 * c.mass * (v.velocity_x * v.velocity_x + v.velocity_y * v.velocity_y) +
      0.5 * c.moment_of_inertia * v.angular_velocity * v.angular_velocity;
  if (k == 0)
    w.kinetic_final = 0;
  w.kinetic_final += kinetic;
  if (first_step_of_run)
    w.kinetic_initial += kinetic;
}

sph::StepProblem CylinderCoupling::check_cylinder(std::size_t k) const {
  const sph::RigidCylinder& c = flow_.cylinders.cylinders()[k];
  const bool finite = std::isfinite(total_loads_[k].force_x) &&
                      std::isfinite(total_loads_[k].force_y) &&
                      std::isfinite(total_loads_[k].torque);
  const double y = c.y, a = scene_.particles.radius;
  std::ostringstream message;
  if (!finite ||
      !(y - a > -0.5 * flow_.spacing && y + a < scene_.domain.height + 0.5 * flow_.spacing)) {
    message << "cylinder " << k + 1 << " at (" << c.x << ", " << y
            << ") m: " << (finite ? "crossed a channel wall" : "non-finite load");
    return {false, message.str()};
  }
  if (contact_summary_.min_pair_gap < -0.5 * a) {
    message << "cylinders overlap by " << -contact_summary_.min_pair_gap
            << " m (more than a/2): the contact force cannot hold the gap";
    return {false, message.str()};
  }
  return {};
}

void CylinderCoupling::advance(double dt, std::vector<sph::RigidDisplacement>& displacements) {
  const sph::LinearResistance* implicit_load = monolithic_                ? nullptr // in totals
                                               : implicit_contact_        ? &body_implicit_load_
                                               : lubricated_gaps_.empty() ? nullptr
                                                                          : &film_load_;
  flow_.cylinders.advance(dt, total_loads_, displacements, first_body, implicit_load);
}

void CylinderCoupling::finish_load_averages() {
  for (auto& m : result_.hydrodynamic_mean)
    divide(m, result_.hydrodynamic_mean_steps);
  for (auto& m : result_.hydrodynamic_mean_late)
    divide(m, late_steps_);
  for (double& omega : result_.rotation_rate_mean)
    omega /= result_.hydrodynamic_mean_steps; // as the loads above
}

} // namespace magchain
