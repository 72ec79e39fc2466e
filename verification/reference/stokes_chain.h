#pragma once
// Independent Stokes-flow reference for N rigid cylinders whose centres are held fixed in a
// plane Couette channel [0, L] x [0, H], periodic in x, walls at y = 0 and y = H moving at
// -U and +U (gdot = 2U/H = 1 1/s): the wall shear stress sigma* = sigma_xy / (eta gdot) of
// the paper's Table 1 chain without magnetism. No SPH code: the Taylor-Hood solver of
// stokes_solver.h on the fitted all-quad mesh of fem::generate_fitted_mesh (gmsh) with the
// cylinder cells removed, the circles carried by SphericalManifolds, MappingQ(k), then
// global refinement. Two flows:
//   fixed:       no cylinder translates or turns;
//   torque-free: the centres held, every cylinder turning freely. By linearity
//                u = u_0 + sum_j Omega_j u_j (u_0: the fixed flow; u_j: walls at rest,
//                cylinder j at Omega = 1, the others at rest), N + 1 solves on one
//                factorisation; the rates solve the N x N system of zero torques
//                T_i(u_0) + sum_j Omega_j T_i(u_j) = 0 (volume-form torques);
//   prescribed:  (optional) the centres held, the rates given: u_0 + sum_j Omega_j u_j.
// Wall shear stress, three ways (force of the fluid on the top wall F_top,x, per unit depth):
//   sigma_xy = -F_top,x / L in the volume (reaction) form (test function e_x on the top
//   wall's velocity DoFs) and in the boundary form (oint sigma n ds over the wall), and by
//   the power balance of Stokes flow: the walls' power 2 U sigma_xy L is dissipated,
//   sigma_xy = (1 / (gdot L H)) int 2 eta D:D dx, when the cylinders do no work (fixed, or
//   torque-free). The minimum-dissipation theorem (Helmholtz-Korteweg) gives
//   sigma*(torque-free) <= sigma*(fixed): freeing a constraint cannot raise the dissipation.
#include "verification/reference/stokes_cylinder.h"

#include <array>
#include <vector>

namespace magchain::reference {

struct ChainChannel {
  double radius = 0.00125;                    // a [m]
  double height = 0.025;                      // H [m]
  double length = 0.0125;                     // L [m]
  double viscosity = 1;                       // eta [Pa s]
  std::vector<std::array<double, 2>> centers; // [m], held fixed
  // Optional third flow: the centres held, cylinder i turning at Omega_i [1/s] (gdot = 1);
  // empty: none. For rates measured elsewhere (e.g. a free chain of SPH, scaled by 1/gdot).
  std::vector<double> prescribed_rotation_rates;
};

/// n cylinders in a straight line through (L/2, H/2), surface gaps `gap` between
/// neighbours, turned by `tilt` [rad] from the vertical with the top end towards +x (the
/// paper's Table 1 chain: n = 8, gap = a / 18.75, tilt 0).
std::vector<std::array<double, 2>> vertical_chain_centers(unsigned int n, double radius, double gap,
                                                          double length, double height,
                                                          double tilt = 0);

/// Tilt [deg] of the least-squares line x = x0 + m y through `centers` from the vertical
/// (positive towards +x): atan(m).
double chain_tilt_deg(const std::vector<std::array<double, 2>>& centers);

struct StokesChainOptions {
  StokesOptions stokes;            // degree k, global refinements of the coarse mesh, mapping
  double cylinder_mesh_size = 0.4; // coarse mesh: cell size on the circles [a]
  double gap_cells = 1;            // coarse mesh: cells across the narrowest gap
  double max_mesh_size = 2;        // coarse mesh: largest cell size [a]
};

struct ChainFlow {
  std::vector<double> rotation_rates;         // Omega_i [1/s] at gdot = 1 (0: fixed)
  std::vector<StokesLoad> cylinder_loads;     // force [N/m] and torque [N m/m] on cylinder i
  StokesIntegral top_force_x, bottom_force_x; // x force of the fluid on each wall [N/m]
  double dissipation = 0;                     // int 2 eta D:D dx [W/m]
  StokesIntegral sigma_star;                  // -F_top,x / (L eta gdot), both forms
  double sigma_star_dissipation = 0;          // dissipation / (eta gdot^2 L H)
};

struct StokesChainResult {
  ChainFlow fixed, torque_free;
  ChainFlow prescribed; // with ChainChannel::prescribed_rotation_rates (if given)
  unsigned int coarse_cells = 0, cells = 0, dofs = 0;
  double solver_residual = 0; // largest |b - A x| / |b| of the N + 1 solves
  double mesh_time_s = 0, wall_time_s = 0;
};

/// Both flows for the chain in the channel (see above). Throws std::invalid_argument for
/// overlapping cylinders or cylinders crossing a wall.
StokesChainResult solve_channel_chain(const ChainChannel& channel,
                                      const StokesChainOptions& options);

/// The generalized Stokes resistance of the cylinders of `channel` (centres held where given;
/// prescribed_rotation_rates unused) in the periodic channel, no imposed pressure drop, on
/// the mesh of solve_channel_chain: 3N + 2 unit motions on one factorisation, motion
/// k = 3 j + c moving cylinder j at v_x = 1 m/s (c = 0), v_y = 1 m/s (c = 1) or Omega = 1 1/s
/// (c = 2), k = 3N the bottom wall at u_x = 1 m/s, k = 3N + 1 the top wall, everything else
/// at rest. With generalized velocities q (that order) and loads f = (F_x, F_y, T of each
/// cylinder [N/m, N m/m], then the x force of the fluid on the bottom and the top wall), the
/// Stokes loads are f = -R q, R[l][k] = -(load l of motion k). R is symmetric (reciprocal
/// theorem): in the volume (reaction) form to round-off (it is the discrete energy form of
/// the unit motions), in the boundary form to its discretisation error.
struct ChannelResistance {
  std::vector<std::vector<double>> volume, boundary; // R, (3N + 2) x (3N + 2), both forms
  unsigned int coarse_cells = 0, cells = 0, dofs = 0;
  double solver_residual = 0;
  double mesh_time_s = 0, wall_time_s = 0;
};
ChannelResistance solve_channel_resistance(const ChainChannel& channel,
                                           const StokesChainOptions& options);

} // namespace magchain::reference
