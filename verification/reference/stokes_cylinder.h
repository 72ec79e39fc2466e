#pragma once
// Independent Stokes-flow reference for a rigid circular cylinder (radius a, centre c) in a
// plane Couette channel [0, L] x [0, H], periodic in x, walls at y = 0 and y = H moving at
// -U and +U (shear rate gdot = 2U/H), cylinder at the centre (L/2, H/2). No SPH code: a
// deal.II Taylor-Hood (Q_k/Q_{k-1}) solve of
//   -div sigma = 0,  div u = 0,  sigma = -p I + eta (grad u + grad u^T)
// on the fluid region (channel minus the disc), mesh from GridGenerator::plate_with_a_hole
// (graded towards the circle for weak confinement, see make_channel_mesh; needs 4a < H, L),
// the circle carried by a SphericalManifold, MappingQ(k), velocity Dirichlet on walls and
// circle (rigid rotation Omega e_z x (x - c)), one pressure DoF pinned (the x-periodic
// channel has no imposed pressure drop), SparseDirectUMFPACK.
//
// By symmetry the centred cylinder does not translate; by linearity its free rotation is
//   Omega* = -T0 / T1,   T0: torque with the cylinder held still and the walls moving,
//                        T1: torque with the walls still and the cylinder at Omega = 1,
// and the reported ratio is Omega* / (-gdot / 2) (1 in unbounded shear).
//
// Torque on the cylinder (per unit depth, z component, counter-clockwise positive):
//   boundary form  T = oint (x - c) x (sigma n) ds,  n the cylinder's outward normal;
//   volume form    T = -int_fluid sigma(u_h, p_h) : grad v_h dx, v_h the FE function equal
//                  to the rigid rotation e_z x (x - c) at the circle's DoFs and 0 at all
//                  others (the weak residual, or reaction, form; it converges faster).
// Sign convention: a cylinder turning at Omega in fluid at rest feels T = -4 pi eta a^2
// Omega (unbounded, the 2D rotlet), T = -4 pi eta Omega a^2 R^2 / (R^2 - a^2) inside a fixed
// concentric circle of radius R.
#include <vector>

namespace magchain::reference {

struct StokesOptions {
  unsigned int degree = 2;         // velocity degree k (pressure k - 1), k >= 2
  unsigned int refinements = 3;    // global refinements of the coarse mesh
  unsigned int mapping_degree = 0; // 0: same as degree (at least 2)
};

/// One component of the load on the cylinder in both forms.
struct StokesIntegral {
  double boundary = 0; // oint (x - c) x (sigma n) ds (torque) or oint sigma n ds (force)
  double volume = 0;   // -int sigma : grad v_h dx + int f . v_h dx (reaction form)
};
using StokesTorque = StokesIntegral;

/// Force per unit length [N/m] and torque per unit length [N m/m] on the cylinder.
struct StokesLoad {
  StokesIntegral force_x, force_y, torque;
};

struct StokesCylinderResult {
  StokesTorque walls_moving;     // T0: cylinder held still, walls at -U / +U
  StokesTorque cylinder_turning; // T1: walls still, cylinder at Omega = 1
  double ratio = 0;              // Omega* / (-gdot/2) from the volume torques
  double ratio_boundary = 0;     // the same from the boundary torques
  unsigned int cells = 0;
  unsigned int dofs = 0;
  double wall_time_s = 0;
};

/// Channel of height H and period L (SI), cylinder radius a at its centre, viscosity eta,
/// walls at -/+ U with U = gdot H / 2 (gdot = 1 1/s): both solves on one factorisation.
StokesCylinderResult solve_channel_cylinder(double radius, double height, double length,
                                            double viscosity, const StokesOptions& options);

/// A cylinder HELD FIXED (no translation, no rotation) at (L/2, y_c) in the periodic channel
/// of solve_channel_cylinder, three flows on one factorisation:
///   shear:      walls at -/+U, U = gdot H / 2, gdot = 1 1/s, periodic pressure;
///   poiseuille: walls at rest, a body force f = rho g = 1 N/m^3 along x on the fluid and a
///               periodic pressure (the SPH scene's Flow/body force); without the cylinder
///               u = f y (H - y) / (2 eta), centreline speed U0 = f H^2 / (8 eta);
///   towed:      walls at rest, periodic pressure, the cylinder translating at (1, 0) m/s
///               (the quasi-steady Stokes field at that instant; for the Faxen check below).
/// The force is oint sigma n ds over the circle (n out of the cylinder). The body force acts
/// on the fluid only, as in SPH (no f pi a^2 on the disc). References: in unbounded shear
/// the torque on a fixed cylinder is 4 pi eta a^2 (-gdot/2) (the fluid's rotation rate is
/// -gdot/2; column T0 of the free-rotation table), and the towed drag in the zero-flux
/// combination tends to Faxen's series (faxen_towed_cylinder_drag) as L grows.
struct FixedCylinderResult {
  StokesLoad shear, poiseuille, towed;
  StokesIntegral shear_sigma_star; // shear: sigma_xy / (eta gdot) = -F_top,x / (L eta gdot)
  double poiseuille_flux = 0;      // (1/L) int_fluid u_x dx = flux through a section [m^2/s]
  double towed_flux = 0;           // the same for the towed solve (fluid part only)
  unsigned int cells = 0;
  unsigned int dofs = 0;
  double wall_time_s = 0;
};
/// Needs H, L > 4a and min(y_c, H - y_c) > 1.1 min(L, H) / 4 (mesh, see make_channel_mesh).
FixedCylinderResult solve_fixed_cylinder(double radius, double height, double length,
                                         double center_y, double viscosity,
                                         const StokesOptions& options);

/// Faxen (1946) for a cylinder translating at speed U midway between two plane walls a
/// distance H apart, fluid at rest far away (H. Faxen, Proc. R. Swed. Inst. Eng. Res. 187,
/// 1946, as quoted in Happel & Brenner, Low Reynolds Number Hydrodynamics, 1965; k = 2a/H):
///   F = -4 pi eta U / (ln(1/k) - 0.9157 + 1.7244 k^2 - 1.7302 k^4 + 2.4056 k^6 - 4.5913 k^8).
/// The coefficients are the quoted ones (not re-derived here, and not found by this
/// project's literature search); the FE reproduces the series to 9e-5 at k = 0.25 with
/// L = 4H (tests/reference/test_stokes_cylinder.cpp), which checks both.
double faxen_towed_cylinder_drag(double radius, double height, double viscosity, double speed);

/// The drag on the towed cylinder of solve_fixed_cylinder (speed 1): periodic = with the
/// periodic pressure as solved; zero_flux = combined with the body-force solve so that the
/// net flux vanishes (Faxen's fluid at rest far away), the disc's f pi a^2 restored (see
/// the .cpp). zero_flux tends to faxen_towed_cylinder_drag as L/H grows.
struct TowedCylinderDrag {
  double periodic = 0, zero_flux = 0;
};
TowedCylinderDrag towed_cylinder_drag(const FixedCylinderResult& result, double radius,
                                      double length);

/// Omega* / (-gdot/2) for a centred torque-free cylinder, confinement 2a/H and L/H given
/// (independent of a and eta), volume torques. Defaults: Q3/Q2, 2 refinements: relative
/// error 1e-6 at 2a/H = 0.25 (7k DoFs, under a second) and 3e-8 at 0.125 (34k DoFs, a few
/// seconds); needs H, L > 4a. Values (./magchain verify stokes-cylinder):
/// 0.9711283 at 2a/H = 0.25, 0.9928269 at 0.125 (L = H); 1 - ratio -> 0.458 (2a/H)^2.
double free_rotation_ratio(double confinement_2a_over_H, double length_over_H,
                           unsigned int refinements = 2, unsigned int degree = 3);

/// Concentric annulus a < r < R (GridGenerator::hyper_shell): the inner cylinder turns at
/// Omega, the outer circle at Omega_outer. Torque on the inner cylinder.
struct AnnulusResult {
  StokesTorque torque;
  unsigned int cells = 0;
  unsigned int dofs = 0;
};
AnnulusResult solve_annulus(double inner_radius, double outer_radius, double viscosity,
                            double omega_inner, double omega_outer, const StokesOptions& options);

/// Exact torque on the inner cylinder of the annulus (u_theta = A r + B / r):
///   T = -4 pi eta a^2 R^2 (Omega_inner - Omega_outer) / (R^2 - a^2).
double annulus_exact_torque(double inner_radius, double outer_radius, double viscosity,
                            double omega_inner, double omega_outer);

/// The unbounded 2D rotlet: T = -4 pi eta a^2 Omega.
double unbounded_rotlet_torque(double radius, double viscosity, double omega);

} // namespace magchain::reference
