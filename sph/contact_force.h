// Short-range repulsion between cylinders and between a cylinder and a channel wall.
//
// Model (the "collision" force of Glowinski et al., J. Comput. Phys. 169 (2001) 363, in
// the form used by Wan & Turek 2006 for particulate flows):
//   F(delta) = F_c (1 - delta/zeta)^2  for delta < zeta,  0 otherwise,
// along the line of centres (cylinder pair) or the wall normal, where delta is the
// surface gap (centre distance - 2a, or distance to the wall - a) and zeta the range.
// Physical role: the lubrication pressure that keeps real particles apart is carried by
// a fluid film thinner than the particle spacing dp, which the SPH cannot resolve; the
// force stands in for it (and for surface roughness) only below zeta ~ dp. The force is
// central and frictionless, so it exerts no torque, and pairwise equal and opposite.
// F_c is given by the caller as a multiple of the largest physical force scale of the
// flow (see the scene's Contact section), so that the equilibrium gap of a chain does not
// depend on the field strength.
#pragma once

#include <array>
#include <vector>

namespace magchain::sph {

struct ContactModel {
  double range = 0;       // zeta [m]
  double force_scale = 0; // F_c [N/m]
  bool walls = true;      // also between cylinders and the walls y = 0, y = H

  /// Magnitude of the repulsion at surface gap `gap` [m].
  double force(double gap) const {
    if (gap >= range || range <= 0)
      return 0.0;
    const double s = 1.0 - gap / range;
    return force_scale * s * s;
  }
  /// dF/d(gap) at contact, magnitude (the stiffness that limits the time step).
  double stiffness() const { return stiffness(0.0); }
  /// -dF/d(gap) >= 0 at surface gap `gap` [N/m^2].
  double stiffness(double gap) const {
    if (gap >= range || range <= 0)
      return 0.0;
    return 2.0 * force_scale / range * (1.0 - gap / range);
  }
};

struct ContactSummary {
  double min_pair_gap = 0; // smallest cylinder-cylinder surface gap [m] (inf if < 2 cylinders)
  double min_wall_gap = 0; // smallest cylinder-wall gap [m]
  int active_contacts = 0; // pairs and walls within range
};

/// Contact forces on cylinders of radius a at `centres` (x periodic with `length`, walls at
/// y = 0 and y = height); forces[k] = {Fx, Fy} [N/m]. Returns the gaps it saw.
ContactSummary contact_forces(const std::vector<std::array<double, 2>>& centers, double radius,
                              double length, double height, const ContactModel& model,
                              std::vector<std::array<double, 2>>& forces);

/// The contact force linearised for a backward-Euler body update (Contact/implicit): over a
/// step the gaps change by dt times the new velocities, so
///   F^{n+1} ~ F^n - dt K q^{n+1/2},   K = -dF/dx,
/// a linear load for RigidCylinderDynamics::advance (LinearResistance: drive F^n, resistance
/// dt K). Adds dt k_n n n^T per pair within range (n the line of centres, k_n =
/// -dF/d(gap)), coupling the two cylinders' translations with opposite signs, and dt k_n on
/// y for a wall, to the 3N x 3N row-major `resistance` (components x, y, rotation per
/// cylinder). The tangential part of K, -(F/d)(I - n n^T), is left out: it is negative and
/// zeta/(2a) times smaller, and without it the resistance stays symmetric positive
/// semi-definite. The drive is exact, so a configuration at rest is the explicit one; the
/// contact's own oscillation (period 2 pi sqrt(m / 2k), resolved by the explicit step's
/// 0.2 sqrt(m / 2k)) is damped instead, which is what a stand-in for the unresolved
/// lubrication film should do.
void add_contact_resistance(const std::vector<std::array<double, 2>>& centers, double radius,
                            double length, double height, const ContactModel& model, double dt,
                            std::vector<double>& resistance);

} // namespace magchain::sph
