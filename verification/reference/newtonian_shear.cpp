#include "newtonian_shear.h"

#include <cmath>

namespace magchain::reference {

using complex = std::complex<double>;

NewtonianOscillatoryShear::NewtonianOscillatoryShear(double density, double viscosity,
                                                     double height, double wall_speed,
                                                     double angular_frequency)
    : density_(density), viscosity_(viscosity), height_(height), wall_speed_(wall_speed),
      omega_(angular_frequency) {
  alpha_ = std::sqrt(complex(0.0, -density * angular_frequency / viscosity));
}

// C1 sin(alpha y) + C2 cos(alpha y) = U0 sin(alpha (y - H/2)) / sin(alpha H / 2): the same
// function (cot(alpha H/2) = (cos(alpha H) + 1) / sin(alpha H)), evaluated without the
// cancellation of two exponentially large terms at high Re.
complex NewtonianOscillatoryShear::f(double y) const {
  return wall_speed_ * std::sin(alpha_ * (y - 0.5 * height_)) / std::sin(0.5 * alpha_ * height_);
}

complex NewtonianOscillatoryShear::df_dy(double y) const {
  return wall_speed_ * alpha_ * std::cos(alpha_ * (y - 0.5 * height_)) /
         std::sin(0.5 * alpha_ * height_);
}

double NewtonianOscillatoryShear::velocity(double y, double t) const {
  return std::real(f(y) * std::exp(complex(0.0, omega_ * t)));
}

double NewtonianOscillatoryShear::wall_stress(double t) const {
  return std::real(viscosity_ * df_dy(0.0) * std::exp(complex(0.0, omega_ * t)));
}

// Re[A e^{i w t}] = |A| cos(w t + arg A) = |A| sin(w t + arg A + pi/2).
double NewtonianOscillatoryShear::modulus() const {
  return std::abs(viscosity_ * df_dy(0.0)) / strain_amplitude();
}

double NewtonianOscillatoryShear::phase_angle() const {
  double psi = std::arg(viscosity_ * df_dy(0.0)) + 0.5 * M_PI;
  if (psi < 0)
    psi += 2.0 * M_PI;
  return psi;
}

double couette_startup_velocity(double y, double t, double height, double wall_speed,
                                double kinematic_viscosity) {
  double u = wall_speed * (2.0 * y / height - 1.0);
  const double decay = M_PI * M_PI * kinematic_viscosity * t / (height * height);
  for (int n = 2; n < 20000; n += 2) {
    const double term =
        4.0 * wall_speed / (n * M_PI) * std::sin(n * M_PI * y / height) * std::exp(-n * n * decay);
    u += term;
    if (decay > 0 && std::exp(-n * n * decay) < 1e-17)
      break;
  }
  return u;
}

} // namespace magchain::reference
