#include "wcsph_solver.h"
#include "parallel.h"
#include "periodic.h"

#include "wall_boundary.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace magchain::sph {

namespace {

// S = V sum_k W(|k|) over the square lattice of spacing sqrt(V): the kernel sum that
// summation gives a particle of the initial lattice, so that rho = m sum_j W_ij / S = rho0 there.
template <typename KernelType> double lattice_kernel_sum(const KernelType& kernel, double volume) {
  const double spacing = std::sqrt(volume);
  const int reach = static_cast<int>(std::ceil(kernel.support / spacing));
  double sum = 0;
  for (int k = -reach; k <= reach; ++k)
    for (int l = -reach; l <= reach; ++l)
      sum += kernel.value(spacing * std::sqrt(double(k * k + l * l)));
  return volume * sum;
}

} // namespace

WCSPHSolver::WCSPHSolver(ParticleArrays particles, const FluidModel& fluid,
                         const SolverGeometry& geometry, std::size_t boundary_bodies)
    : particles_(std::move(particles)), fluid_(fluid),
      geometry_(geometry), eos_{fluid.rest_density, fluid.speed_of_sound,
                                fluid.background_pressure},
      loads_(boundary_bodies) {
  if (geometry.smoothing_length <= 0 || geometry.length <= 0 || geometry.y_max <= geometry.y_min)
    throw std::invalid_argument("WCSPHSolver: invalid geometry");
  cells_.setup(geometry.length, geometry.y_min, geometry.y_max, kernel_support());
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.is_fluid(i))
      ++fluid_count_;
    else if (particles_.body[i] < 0 ||
             static_cast<std::size_t>(particles_.body[i]) >= boundary_bodies)
      throw std::invalid_argument("WCSPHSolver: boundary particle without a valid body");
  }
  scratch_.resize(particles_.size());
  if (fluid.summation_density && fluid_count_ > 0) {
    std::size_t first_fluid = 0;
    while (!particles_.is_fluid(first_fluid))
      ++first_fluid;
    const double volume = particles_.volume[first_fluid];
    const double h = geometry.smoothing_length;
    lattice_kernel_sum_ = geometry.kernel == Kernel::wendland_c2
                              ? lattice_kernel_sum(WendlandC2(h), volume)
                              : lattice_kernel_sum(QuinticSpline(h), volume);
  }
}

double WCSPHSolver::kernel_support() const {
  const double factor = support_factor(geometry_.kernel);
  return factor * geometry_.smoothing_length;
}

double WCSPHSolver::stable_time_step(double cfl, double viscous_factor) const {
  const double h = geometry_.smoothing_length;
  const double nu = fluid_.viscosity / fluid_.rest_density;
  double dt = cfl * h / (fluid_.speed_of_sound + rates_.max_speed);
  dt = std::min(dt, viscous_factor * h * h / nu);
  if (rates_.max_acceleration > 0)
    dt = std::min(dt, 0.25 * std::sqrt(h / rates_.max_acceleration));
  return dt;
}

double WCSPHSolver::force_time_step() const {
  if (!(rates_.max_acceleration > 0))
    return std::numeric_limits<double>::infinity();
  return 0.25 * std::sqrt(geometry_.smoothing_length / rates_.max_acceleration);
}

double WCSPHSolver::advection_time_step(double cfl) const {
  if (!(rates_.max_speed > 0))
    return std::numeric_limits<double>::infinity();
  return cfl * geometry_.smoothing_length / rates_.max_speed;
}

void WCSPHSolver::sort_particles() {
  cells_.build(particles_.x, particles_.y, order_);
  particles_.permute(order_, scratch_);
}

StepProblem WCSPHSolver::evaluate(const std::vector<RigidMotion>& motions) {
  if (motions.size() != loads_.size())
    throw std::invalid_argument("WCSPHSolver::evaluate: one motion per boundary body expected");
  if (geometry_.kernel == Kernel::wendland_c2)
    return evaluate_with(WendlandC2(geometry_.smoothing_length), motions);
  return evaluate_with(QuinticSpline(geometry_.smoothing_length), motions);
}

template <typename KernelType>
StepProblem WCSPHSolver::evaluate_with(const KernelType& kernel,
                                       const std::vector<RigidMotion>& motions) {
  sort_particles();
  ParticleArrays& p = particles_;
  const std::size_t n = p.size();
  const bool projection = fluid_.projection;
  if (projection)
    projection_.reorder(order_);
  // Predict the fluid state at t_n from the half-step state and last rates.
  const double half_dt = first_step_ ? 0.0 : 0.5 * last_dt_;
  const double rest_density = fluid_.rest_density;
  const bool summation = fluid_.summation_density;
  const double support_squared = kernel.support_squared;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i))
      continue;
    p.velocity_x[i] = p.vx[i] + half_dt * p.ax[i];
    p.velocity_y[i] = p.vy[i] + half_dt * p.ay[i];
    p.viscous_vx[i] = p.velocity_x[i];
    p.viscous_vy[i] = p.velocity_y[i];
    if (summation) { // rho^n from the positions x^n (FluidModel::summation_density)
      double kernel_sum = kernel.value(0.0);
      cells_.for_each_neighbour(p.x[i], p.y[i], cells_.cell_of_particle(i), support_squared,
                                p.x.data(), p.y.data(), i,
                                [&](std::size_t, double, double, double r2) {
                                  kernel_sum += kernel.value(std::sqrt(r2));
                                });
      p.rho[i] = p.mass[i] * kernel_sum / lattice_kernel_sum_;
    }
    // projection: rho0, and no pressure in the rates below (projection_step.h adds it)
    p.density[i] =
        projection ? rest_density : (summation ? p.rho[i] : p.rho[i] + half_dt * p.drho_dt[i]);
    p.pressure[i] = projection ? 0.0 : eos_.pressure(p.density[i]);
    p.current_volume[i] = p.mass[i] / p.density[i];
  }
  extrapolate_boundary_state(p, cells_, kernel, eos_, motions, fluid_.body_force_x,
                             fluid_.body_force_y);
  if (projection) {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::size_t w = 0; w < n; ++w)
      if (!p.is_fluid(w)) {
        p.pressure[w] = 0.0;
        p.density[w] = rest_density;
        p.mass[w] = rest_density * p.volume[w];
      }
  }
  const ViscousModel viscous{fluid_.viscosity, geometry_.smoothing_length,
                             fluid_.corrected_viscosity};
  // the implicit step evaluates the rest of the rates without the viscous term
  const bool implicit = fluid_.implicit_viscosity;
  if (implicit && !(planned_dt_ > 0))
    throw std::logic_error("WCSPHSolver: the implicit viscous step needs set_time_step()");
  const ViscousModel explicit_viscous{implicit ? 0.0 : fluid_.viscosity, geometry_.smoothing_length,
                                      fluid_.corrected_viscosity};
  const TransportVelocity transport{fluid_.transport_pressure};
  if (first_step_ && viscous.corrected) {
    // K_i of the initial positions before the first real evaluation.
    compute_fluid_rates_symmetric(p, cells_, kernel, explicit_viscous, fluid_.body_force_x,
                                  fluid_.body_force_y, motions, loads_, load_scratch_, transport);
    std::swap(p.inverse_viscous_moment, p.inverse_viscous_moment_next);
  }
  rates_ =
      compute_fluid_rates_symmetric(p, cells_, kernel, explicit_viscous, fluid_.body_force_x,
                                    fluid_.body_force_y, motions, loads_, load_scratch_, transport);
  if (projection && !implicit)
    throw std::logic_error("WCSPHSolver: the projection step needs the implicit viscous step");
  if (projection && rates_.finite) {
    // incremental projection: the last step's pressure in the predictor (and in the bodies'
    // loads of the monolithic solve)
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      p.drho_dt[i] = 0.0;
    projection_.set_preconditioner(fluid_.projection_preconditioner);
    const double relaxation_share = fluid_.projection_relaxation_step > 0
                                        ? planned_dt_ / fluid_.projection_relaxation_step
                                        : 1.0;
    projection_.set_density_relaxation(fluid_.projection_density_relaxation * relaxation_share);
    projection_.set_compressibility_speed(fluid_.speed_of_sound);
    projection_.assemble(p, cells_, kernel, viscous.corrected);
    projection_.set_incremental(fluid_.projection_incremental);
    if (fluid_.projection_incremental)
      projection_.add_old_pressure_gradient(p, motions, loads_);
  }
  if (implicit && rates_.finite) {
    // v^{n+1/2} = v^{n-1/2} + (dt_{n-1} + dt_n)/2 a^n: the leapfrog's kick when dt varies
    const double kick = first_step_ ? 0.5 * planned_dt_ : 0.5 * (last_dt_ + planned_dt_);
    implicit_viscosity_.set_two_level(fluid_.implicit_viscous_two_level);
    implicit_summary_ = implicit_viscosity_.apply(
        p, cells_, kernel, viscous, kick, fluid_.implicit_viscous_theta, motions, loads_,
        fluid_.implicit_viscous_tolerance, 1000, implicit_bodies_);
    rates_.max_viscous_rate = implicit_summary_.max_viscous_rate;
    const double explicit_acceleration = rates_.max_acceleration;
    rates_.max_acceleration = implicit_summary_.max_acceleration;
    rates_.finite = std::isfinite(implicit_summary_.max_acceleration);
    if (projection && rates_.finite) {
      projection_summary_ = projection_.project(p, kick, rest_density, motions, implicit_bodies_,
                                                loads_, fluid_.projection_tolerance, 2000);
      rates_.finite = std::isfinite(projection_summary_.max_acceleration);
      // viscosity and pressure are both implicit: the force condition concerns the explicit
      // rest (body force, transport terms); the start-up from a profile that is not the
      // Stokes flow around the bodies is a legitimate acceleration of about U / dt
      rates_.max_acceleration = explicit_acceleration;
    }
    if (!rates_.finite)
      for (std::size_t i = 0; i < n; ++i)
        if (p.is_fluid(i) && !(std::isfinite(p.ax[i]) && std::isfinite(p.ay[i]))) {
          rates_.first_bad = i;
          break;
        }
  }
  if (viscous.corrected) // 1/K at x^n, for the next step
    std::swap(p.inverse_viscous_moment, p.inverse_viscous_moment_next);
  StepProblem problem;
  if (!rates_.finite) {
    std::ostringstream message;
    const std::size_t i = rates_.first_bad;
    message << "non-finite acceleration or density rate at fluid particle " << p.id[i]
            << " (x = " << p.x[i] << " m, y = " << p.y[i] << " m)";
    problem = {false, message.str()};
  } else if (projection && !projection_summary_.converged) {
    std::ostringstream message;
    message << "the pressure projection did not converge (relative residual "
            << projection_summary_.relative_residual << " after " << projection_summary_.iterations
            << " iterations)";
    problem = {false, message.str()};
  }
  return problem;
}

StepProblem WCSPHSolver::advance(double dt, const std::vector<RigidDisplacement>& displacements,
                                 const std::vector<RigidMotion>& motions_before) {
  ParticleArrays& p = particles_;
  const std::size_t n = p.size();
  const double length = geometry_.length;
  const double y_low = geometry_.y_min, y_high = geometry_.y_max;
  if (fluid_.implicit_viscosity && dt != planned_dt_)
    throw std::logic_error("WCSPHSolver::advance: the implicit viscous step was solved for "
                           "another time step");
  std::size_t escaped = n;
  const double kick = first_step_ ? 0.5 * dt : 0.5 * (last_dt_ + dt); // as in evaluate_with
  const bool transport = fluid_.transport_pressure > 0;
  const double shift_time = fluid_.transport_shift_time > 0 ? fluid_.transport_shift_time : dt;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(min : escaped)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.is_fluid(i)) {
      // The first kick is a half step: v^{1/2} = v^0 + dt/2 a^0.
      p.vx[i] += kick * p.ax[i];
      p.vy[i] += kick * p.ay[i];
      p.rho[i] += kick * p.drho_dt[i];
      if (transport) { // dv~^{n+1/2} = tau/2 b^n (tau = dt unless set)
        p.shift_vx[i] = 0.5 * shift_time * p.transport_ax[i];
        p.shift_vy[i] = 0.5 * shift_time * p.transport_ay[i];
      }
      p.x[i] += dt * (p.vx[i] + p.shift_vx[i]);
      p.y[i] += dt * (p.vy[i] + p.shift_vy[i]);
      if (!(p.y[i] > y_low && p.y[i] < y_high) || !std::isfinite(p.x[i]))
        escaped = std::min(escaped, i);
    } else {
      // Rigid motion of the body: rotate about the old centre, then translate.
      const RigidMotion& m = motions_before[p.body[i]];
      const RigidDisplacement& d = displacements[p.body[i]];
      double rx = p.x[i] - m.center_x;
      rx = nearest_image(rx, length);
      const double ry = p.y[i] - m.center_y;
      const double c = std::cos(d.rotation), s = std::sin(d.rotation);
      p.x[i] = m.center_x + d.dx + c * rx - s * ry;
      p.y[i] = m.center_y + d.dy + s * rx + c * ry;
      p.vx[i] = p.velocity_x[i];
      p.vy[i] = p.velocity_y[i];
    }
    // Periodic wrap into [0, L).
    if (p.x[i] >= length)
      p.x[i] -= length * std::floor(p.x[i] / length);
    else if (p.x[i] < 0)
      p.x[i] += length * std::ceil(-p.x[i] / length);
    if (p.x[i] >= length)
      p.x[i] = 0;
  }
  last_dt_ = dt;
  first_step_ = false;
  StepProblem problem;
  if (escaped < n) {
    std::ostringstream message;
    message << "fluid particle " << p.id[escaped] << " left the domain (x = " << p.x[escaped]
            << " m, y = " << p.y[escaped] << " m, v = (" << p.vx[escaped] << ", " << p.vy[escaped]
            << ") m/s)";
    problem = {false, message.str()};
  }
  return problem;
}

} // namespace magchain::sph
