// Weakly compressible fluid: linear equation of state p = c^2 (rho - rho0) + p_b
// (Morris et al. 1997; p_b a background pressure against tensile instability).
#pragma once

namespace magchain::sph {

struct LinearEquationOfState {
  double rest_density;        // rho0 [kg/m^3]
  double speed_of_sound;      // c [m/s]
  double background_pressure; // p_b [Pa]

  double pressure(double rho) const {
    return speed_of_sound * speed_of_sound * (rho - rest_density) + background_pressure;
  }
  double density(double p) const {
    return rest_density + (p - background_pressure) / (speed_of_sound * speed_of_sound);
  }
};

} // namespace magchain::sph
