// Generalised wall boundary condition of Adami, Hu & Adams (2012), J. Comput. Phys. 231:
// boundary particles (channel walls and cylinder interiors) get
//   velocity for the viscous term  v_w = 2 v_body - sum_f v_f W_wf / sum_f W_wf   (eq. 22-23),
//   pressure  p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf  (eq. 27),
//   density from the equation of state, mass rho_w V_w,
// where a_w is the acceleration of the boundary (the walls oscillate) and r_wf = r_w - r_f.
#pragma once

#include "cell_list.h"
#include "equation_of_state.h"
#include "particle_system.h"
#include "rigid_boundary.h"

#include <vector>

namespace magchain::sph {

/// Sets velocity_x/y (rigid motion), density, pressure, mass and viscous_vx/vy of every
/// boundary particle. Fluid density/pressure/velocity at t_n must be set already.
template <typename Kernel>
void extrapolate_boundary_state(ParticleArrays& particles, const CellList& cells,
                                const Kernel& kernel, const LinearEquationOfState& eos,
                                const std::vector<RigidMotion>& motions, double body_force_x,
                                double body_force_y);

} // namespace magchain::sph
