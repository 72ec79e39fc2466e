// Kinematics of a rigid boundary body (a channel wall or a cylinder), and the load the
// fluid exerts on it. Boundary particles move with the body: v = V + omega x (r - c).
#pragma once

#include "load.h"

#include <cstdint>
#include <vector>

namespace magchain::sph {

struct RigidMotion {
  double center_x = 0, center_y = 0;             // c [m] (walls: any point)
  double velocity_x = 0, velocity_y = 0;         // V [m/s]
  double angular_velocity = 0;                   // omega [1/s]
  double acceleration_x = 0, acceleration_y = 0; // dV/dt [m/s^2]
  double angular_acceleration = 0;               // d omega/dt [1/s^2]
};

/// Rigid displacement of a body over one step: translation, then rotation by
/// `rotation` about the (new) centre.
struct RigidDisplacement {
  double dx = 0, dy = 0, rotation = 0;
};

/// The load the fluid exerts on a body, with the stiffness of its viscous part (summed in
/// the same pair loop, so it travels with the load).
struct BodyLoad : Load {
  // Sum over the fluid-body pairs of the viscous pair coefficient V_i V_j 2 eta |G_ij| c_ij
  // [N s/m^2]: the load changes by about -2 x this per unit change of the body velocity
  // within one step (the no-slip ghost velocity mirrors the body's), the stiffness that
  // bounds an explicit body update (dt 2 K / m < 2).
  double viscous_coupling = 0;
};

/// loads[b] += sum over threads t of scratch[loads.size() * t + b] (per-thread partial loads).
inline void add_thread_loads(const std::vector<BodyLoad>& scratch, int threads,
                             std::vector<BodyLoad>& loads) {
  const std::size_t bodies = loads.size();
  for (std::size_t b = 0; b < bodies; ++b)
    for (int t = 0; t < threads; ++t) {
      const BodyLoad& s = scratch[bodies * t + b];
      loads[b].force_x += s.force_x;
      loads[b].force_y += s.force_y;
      loads[b].torque += s.torque;
      loads[b].viscous_coupling += s.viscous_coupling;
    }
}

} // namespace magchain::sph
