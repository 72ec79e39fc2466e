// Newton-Euler motion of rigid circular cylinders (per unit depth) suspended in the SPH
// fluid, integrated with the same leap-frog as the fluid (wcsph_solver.h):
//   V^n     = V^{n-1/2} + dt/2 A^{n-1},   Omega^n likewise            (predict, for the loads)
//   A^n     = F^n / m,  alpha^n = T^n / I                             (Newton-Euler)
//   V^{n+1/2} = V^{n-1/2} + dt A^n,  X^{n+1} = X^n + dt V^{n+1/2},
//   theta^{n+1} = theta^n + dt Omega^{n+1/2}.
// Mass and moment of inertia are those of the exact circle, m = rho_s pi a^2 and
// I = m a^2 / 2, not of the particles that happen to fill it. Centres are unwrapped in x
// (the periodic image is taken only where particles are placed). A fixed cylinder is held
// in place and turns at its constant omega (0: at rest), whatever its load; a cylinder
// with a held centre does not translate and turns as its torque makes it (the torque-free
// flow of the Stokes references, verification/reference/stokes_chain.h).
//
// A load linear in the velocities, f = drive - R q (q = (v_x, v_y, omega) per cylinder; the
// sub-grid lubrication of lubrication_force.h), may be passed to advance() for an implicit
// update: backward Euler in that load,
//   (M + dt R_ff) q_f^{n+1/2} = M q_f^{n-1/2} + dt (F_f^n + drive_f - R_fc q_c),
// f: the free velocity components, c: the prescribed ones (fixed cylinders, held centres). It is
// L-stable: the film's relaxation time m / c_n is shorter than dt at the narrowest gaps, where only
// its quasi-steady balance can be resolved, and backward Euler gets that balance right instead of
// letting the trapezoidal rule's factor -1 keep it ringing. The film load applied is drive - R
// q^{n+1/2}, and A^n = (q^{n+1/2} - q^{n-1/2}) / dt keeps the prediction of V^n.
#pragma once

#include "rigid_boundary.h"

#include <vector>

namespace magchain::sph {

struct RigidCylinder {
  double radius = 0;            // a [m]
  double mass = 0;              // rho_s pi a^2 [kg/m]
  double moment_of_inertia = 0; // m a^2 / 2 [kg m]
  bool fixed = false;           // held in place (fixed obstacle), turning at its omega
  bool hold_center = false;     // centre held at rest, rotation free (torque-free)
  double x = 0, y = 0;          // centre X^n, x unwrapped [m]
  double angle = 0;             // theta^n [rad]
  double vx = 0, vy = 0;        // V^{n-1/2} [m/s]
  double omega = 0;             // Omega^{n-1/2} [1/s]; fixed: the prescribed constant rate
  double ax = 0, ay = 0;        // A^{n-1} [m/s^2]
  double alpha = 0;             // alpha^{n-1} [1/s^2]
};

/// Torque correction for a circular body of radius a turning at omega in a fluid of
/// viscosity eta whose viscous force is the Laplacian form eta lap(v) (Morris et al.
/// 1997). In the bulk eta lap(v) = div(2 eta D), but the traction it implies on a surface,
/// eta grad(v) n, lacks eta grad(v)^T n. On a no-slip rigid circle the missing part has a
/// zero resultant and the moment  oint r x eta grad(v)^T n ds = -2 pi eta a^2 omega,
/// whatever the flow; the pair-force torque (Laplacian form) plus this is the Newtonian
/// torque (a cylinder co-rotating with the fluid then feels none).
inline double laplacian_traction_torque_correction(double viscosity, double radius,
                                                   double angular_velocity) {
  return -2.0 * 3.14159265358979323846 * viscosity * radius * radius * angular_velocity;
}

/// A neutrally buoyant (or any density) cylinder at rest at (x, y).
RigidCylinder make_cylinder(double x, double y, double radius, double density);

/// A load linear in the cylinders' velocities, f = drive - resistance q, q = (v_x, v_y,
/// omega) per cylinder (3N entries), integrated implicitly by RigidCylinderDynamics::advance.
struct LinearResistance {
  std::vector<double> resistance; // R (3N x 3N, row-major) [N s/m^2, N s/m, N s]; R = R^T >= 0
  std::vector<double> drive;      // (3N) [N/m, N m/m]
  /// Its load on cylinder k at the velocities q (3N): (drive - R q) rows 3k .. 3k + 2.
  Load on_cylinder(std::size_t k, const std::vector<double>& q) const {
    const std::size_t unknowns = drive.size();
    double load[3];
    for (std::size_t row = 0; row < 3; ++row) {
      load[row] = drive[3 * k + row];
      for (std::size_t c = 0; c < unknowns; ++c)
        load[row] -= resistance[(3 * k + row) * unknowns + c] * q[c];
    }
    return {load[0], load[1], load[2]};
  }
};

class RigidCylinderDynamics {
public:
  RigidCylinderDynamics(std::vector<RigidCylinder> cylinders, double periodic_length);

  std::size_t size() const { return cylinders_.size(); }
  const std::vector<RigidCylinder>& cylinders() const { return cylinders_; }
  std::vector<RigidCylinder>& cylinders() { return cylinders_; }

  /// The motion at t_n of every cylinder (centre wrapped into [0, L), velocities
  /// predicted to t_n), appended after the first `first` entries of `motions`.
  void motions_at_step(std::vector<RigidMotion>& motions, std::size_t first) const;
  /// Kick and drift by dt under the loads at t_n; returns each body's displacement
  /// (appended after `first` entries), matching what the fluid solver moves.
  /// `implicit_load` (optional): a linear load treated implicitly (see above), not included
  /// in `loads`.
  void advance(double dt, const std::vector<Load>& loads,
               std::vector<RigidDisplacement>& displacements, std::size_t first,
               const LinearResistance* implicit_load = nullptr);
  /// Whether the first (half-step) kick is still to come.
  bool started() const { return started_; }
  void set_started(bool started) { started_ = started; }
  /// Last completed step length (for the velocity prediction).
  double last_time_step() const { return last_dt_; }
  void set_last_time_step(double dt) { last_dt_ = dt; }

private:
  /// New velocities of the free cylinders under the implicit load (into workspace).
  void solve_implicit_kick(double kick, const std::vector<Load>& loads,
                           const LinearResistance& implicit_load);

  std::vector<RigidCylinder> cylinders_;
  double length_;
  // Workspace of the implicit kick, sized once (no allocation per step; plain vectors, see
  // lubrication_force.h on Eigen across the library's interface).
  std::vector<long> free_index_;       // unknown of each velocity component, -1: prescribed
  std::vector<double> system_;         // M + dt R_ff, column-major
  std::vector<double> new_velocities_; // right-hand side, then q_f^{n+1/2}
  bool started_ = false;
  double last_dt_ = 0;
};

} // namespace magchain::sph
