// The one 2D load of sph/: what a body feels per unit depth. Every sph/ room (fluid, rigid
// bodies, magnetics) returns and takes this type; fem/ has its own (fem::Load).
#pragma once

namespace magchain::sph {

/// Force [N/m] and torque about the body centre [N m/m] on a body, per unit depth.
struct Load {
  double force_x = 0, force_y = 0, torque = 0;
};

} // namespace magchain::sph
