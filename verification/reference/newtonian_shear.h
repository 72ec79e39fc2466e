// Exact solutions for a Newtonian fluid between walls y = 0 and y = H moving in x
// with -U(t) and +U(t) (plane Couette geometry, gdot0 = 2 U0 / H).
#pragma once

#include <complex>

namespace magchain::reference {

/// Oscillatory shear with inertia (paper, Appendix A): walls at -/+ U0 cos(omega t).
/// u = Re[f(y) e^{i omega t}], f = C1 sin(alpha y) + C2 cos(alpha y),
/// alpha = sqrt(-i rho omega / eta0), C1 = U0 (cos(alpha H) + 1) / sin(alpha H), C2 = -U0.
class NewtonianOscillatoryShear {
public:
  NewtonianOscillatoryShear(double density, double viscosity, double height, double wall_speed,
                            double angular_frequency);
  double velocity(double y, double t) const;
  /// Wall shear stress tau = eta0 du/dy at y = 0 (eq. A.5).
  double wall_stress(double t) const;
  /// sigma = |G*| gamma0 sin(omega t + Psi) with gamma0 = gdot0/omega (eq. 10).
  double modulus() const;     // |G*| [Pa]
  double phase_angle() const; // Psi [rad]
  double strain_amplitude() const { return 2.0 * wall_speed_ / height_ / omega_; }

private:
  std::complex<double> f(double y) const;
  std::complex<double> df_dy(double y) const;
  double density_, viscosity_, height_, wall_speed_, omega_;
  std::complex<double> alpha_;
};

/// Start-up of plane Couette flow from rest, walls at -/+ U for t > 0:
/// u = U (2y/H - 1) + sum_{n even} 4U/(n pi) sin(n pi y/H) exp(-n^2 pi^2 nu t / H^2).
double couette_startup_velocity(double y, double t, double height, double wall_speed,
                                double kinematic_viscosity);

} // namespace magchain::reference
