#include "rigid_cylinders.h"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace magchain::sph {

RigidCylinder make_cylinder(double x, double y, double radius, double density) {
  RigidCylinder c;
  c.radius = radius;
  c.mass = density * M_PI * radius * radius;
  c.moment_of_inertia = 0.5 * c.mass * radius * radius;
  c.x = x;
  c.y = y;
  return c;
}

RigidCylinderDynamics::RigidCylinderDynamics(std::vector<RigidCylinder> cylinders,
                                             double periodic_length)
    : cylinders_(std::move(cylinders)), length_(periodic_length) {
  if (!(periodic_length > 0))
    throw std::invalid_argument("RigidCylinderDynamics: periodic length must be > 0");
  long unknowns = 0;
  for (const auto& c : cylinders_) {
    if (!c.fixed && !(c.mass > 0 && c.moment_of_inertia > 0))
      throw std::invalid_argument("RigidCylinderDynamics: a free cylinder needs mass > 0");
    for (int r = 0; r < 3; ++r) {
      const bool prescribed = c.fixed || (c.hold_center && r < 2);
      free_index_.push_back(prescribed ? -1 : unknowns);
      unknowns += prescribed ? 0 : 1;
    }
  }
  system_.resize(static_cast<std::size_t>(unknowns * unknowns));
  new_velocities_.resize(static_cast<std::size_t>(unknowns));
}

void RigidCylinderDynamics::solve_implicit_kick(double kick, const std::vector<Load>& loads,
                                                const LinearResistance& implicit_load) {
  const std::size_t all = 3 * cylinders_.size();
  if (implicit_load.resistance.size() != all * all || implicit_load.drive.size() != all)
    throw std::invalid_argument("RigidCylinderDynamics::advance: the implicit load needs 3N x 3N "
                                "entries (v_x, v_y, omega per cylinder)");
  const auto unknowns = static_cast<Eigen::Index>(new_velocities_.size());
  Eigen::Map<Eigen::MatrixXd> system(system_.data(), unknowns, unknowns);
  Eigen::Map<Eigen::VectorXd> velocities(new_velocities_.data(), unknowns);
  // (M + kick R_ff) q_f^new = M q_f^old + kick (F_f + drive_f - R_fc q_c)
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    const RigidCylinder& ci = cylinders_[i];
    const double inertia[3] = {ci.mass, ci.mass, ci.moment_of_inertia};
    const double velocity[3] = {ci.vx, ci.vy, ci.omega};
    const double load[3] = {loads[i].force_x, loads[i].force_y, loads[i].torque};
    for (int r = 0; r < 3; ++r) {
      const std::size_t global_row = 3 * i + r;
      const long row = free_index_[global_row];
      if (row < 0)
        continue;
      const double* resistance_row = &implicit_load.resistance[global_row * all];
      double rhs = inertia[r] * velocity[r] + kick * (load[r] + implicit_load.drive[global_row]);
      for (std::size_t global_column = 0; global_column < all; ++global_column) {
        const long column = free_index_[global_column];
        const double coupling = kick * resistance_row[global_column];
        if (column >= 0)
          system(row, column) = coupling + (global_column == global_row ? inertia[r] : 0.0);
        else if (global_column % 3 == 2) // prescribed: at rest, or turning at its fixed rate
          rhs -= coupling * cylinders_[global_column / 3].omega;
      }
      velocities(row) = rhs;
    }
  }
  // M + kick R_ff is symmetric positive definite: Cholesky in place, no allocation.
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> cholesky(system);
  if (cholesky.info() != Eigen::Success)
    throw std::runtime_error("RigidCylinderDynamics: the implicit body update's matrix "
                             "M + dt R is not positive definite");
  cholesky.solveInPlace(velocities);
}

void RigidCylinderDynamics::motions_at_step(std::vector<RigidMotion>& motions,
                                            std::size_t first) const {
  motions.resize(first + cylinders_.size());
  const double half_dt = started_ ? 0.5 * last_dt_ : 0.0;
  for (std::size_t k = 0; k < cylinders_.size(); ++k) {
    const RigidCylinder& c = cylinders_[k];
    RigidMotion& m = motions[first + k];
    m = RigidMotion{};
    m.center_x = c.x - length_ * std::floor(c.x / length_);
    m.center_y = c.y;
    if (c.fixed) {
      m.angular_velocity = c.omega; // prescribed, constant
      continue;
    }
    // V^n = V^{n-1/2} + dt/2 A^{n-1}: the velocity the boundary particles carry at t_n.
    m.velocity_x = c.vx + half_dt * c.ax;
    m.velocity_y = c.vy + half_dt * c.ay;
    m.angular_velocity = c.omega + half_dt * c.alpha;
    m.acceleration_x = c.ax;
    m.acceleration_y = c.ay;
    m.angular_acceleration = c.alpha;
  }
}

void RigidCylinderDynamics::advance(double dt, const std::vector<Load>& loads,
                                    std::vector<RigidDisplacement>& displacements,
                                    std::size_t first, const LinearResistance* implicit_load) {
  if (loads.size() != cylinders_.size())
    throw std::invalid_argument("RigidCylinderDynamics::advance: one load per cylinder expected");
  displacements.resize(first + cylinders_.size());
  // V^{1/2} = V^0 + dt/2 A^0, then V^{n+1/2} = V^{n-1/2} + (dt_{n-1} + dt_n)/2 A^n
  const double kick = started_ ? 0.5 * (last_dt_ + dt) : 0.5 * dt;
  if (implicit_load && !new_velocities_.empty())
    solve_implicit_kick(kick, loads, *implicit_load);
  for (std::size_t k = 0; k < cylinders_.size(); ++k) {
    RigidCylinder& c = cylinders_[k];
    RigidDisplacement& d = displacements[first + k];
    d = RigidDisplacement{};
    if (c.fixed) {
      d.rotation = dt * c.omega; // held in place, turning at the prescribed rate
      c.angle += d.rotation;
      continue;
    }
    if (implicit_load) {
      // The implicit kick's velocities; A^n is the mean acceleration over the kick.
      auto acceleration = [&](int r, double old_velocity) {
        const long row = free_index_[3 * k + r];
        return row < 0 ? 0.0 : (new_velocities_[row] - old_velocity) / kick;
      };
      c.ax = acceleration(0, c.vx);
      c.ay = acceleration(1, c.vy);
      c.alpha = acceleration(2, c.omega);
    } else {
      // Newton-Euler: m dV/dt = F, I dOmega/dt = T.
      c.ax = loads[k].force_x / c.mass;
      c.ay = loads[k].force_y / c.mass;
      c.alpha = loads[k].torque / c.moment_of_inertia;
    }
    if (c.hold_center) // the centre held at rest; the rotation as its torque makes it
      c.ax = c.ay = c.vx = c.vy = 0;
    c.vx += kick * c.ax;
    c.vy += kick * c.ay;
    c.omega += kick * c.alpha;
    d.dx = dt * c.vx;
    d.dy = dt * c.vy;
    d.rotation = dt * c.omega;
    c.x += d.dx;
    c.y += d.dy;
    c.angle += d.rotation;
  }
  started_ = true;
  last_dt_ = dt;
}

} // namespace magchain::sph
