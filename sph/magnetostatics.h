// SPH magnetostatics of the paper (section 2.2, eq. 7): div(mu grad phi) = 0, H = grad phi,
// on particles of a channel periodic in x; wall particles carry the Dirichlet potential.
//
// Discrete operator (Morris 1997 / Cleary & Monaghan 1999 form, harmonic-mean permeability
// mu_ij = 2 mu_i mu_j / (mu_i + mu_j), which keeps the normal flux mu dphi/dn continuous):
//   sum_j V_j mu_ij 2 r_ij . grad_i W_ij / (r_ij^2 + 0.01 h^2) (phi_i - phi_j) = 0     (M1)
// for every non-Dirichlet particle i. Multiplied by V_i the matrix is symmetric positive
// definite (weights V_i V_j mu_ij are symmetric, r.grad W = r^2 F(r) < 0): conjugate
// gradients with a diagonal preconditioner, relative tolerance `solver_tolerance`.
//
// Field at the particles, renormalised (first-order consistent) gradient over neighbours of
// the same material (the field jumps across a cylinder surface; walls count as fluid):
//   H_i = L_i^{-1} sum_j V_j (phi_j - phi_i) grad_i W_ij,
//   L_i = sum_j V_j (r_j - r_i) (x) grad_i W_ij.                                      (M2)
//
// Force and torque on a cylinder (centre c, radius a) from the Maxwell stress in the fluid
//   T = mu0 (H (x) H - |H|^2/2 I),  F = oint T n ds,  T_z = oint (r - c) x (T n) ds,    (M3)
// on the circle |r - c| = a + delta, delta = min(2 x kernel support, half the smallest gap to
// another cylinder's surface or to a wall): with delta = 2 support the MLS stencils of the
// ring points hold only fluid particles whose own gradient stencils (M2) reach no cylinder
// particle (closer rings see the one-sided stencils of the jagged lattice surface, and the
// pair's forces stop balancing). Trapezoidal rule on `ring_points` points (spectrally
// accurate for a smooth periodic integrand). H on the circle is the linear moving-least-
// squares fit (kernel weights) of the particle fields H_j of fluid particles only     (M4)
// (region 0, not Dirichlet); it falls back to the Shepard average where the fit is singular.
// Where no such ring fits (half the gap to a neighbour or wall below one kernel support, e.g.
// the paper's chains at gap dp), the exterior field is taken on the surface |r - c| = a from
// the linear MLS fit of the cylinder's own particle fields H_in and the interface conditions
//   H_t,out = H_t,in,  H_n,out = beta H_n,in  (beta = 1 + chi),                       (M5)
// and T(H_out) n is integrated on |r - c| = a. (M5) is worse than (M3) where (M3) fits (the
// staircase surface is not |r - c| = a) but better in narrow gaps, where a ring at half the
// gap sees the one-sided stencils (docs/verification/sph-vs-fe.md).
//
// Interface formulation (MagnetostaticFormulation::interface), for gaps down to one spacing:
// the flux of a pair uses the exact circles r = a instead of the lattice staircase. mu_ij is
// the series (harmonic) mean of mu along the segment r_i r_j,
//   1 / mu_ij = (1 - sum_k f_k) / mu_f + sum_k f_k / mu_k,                             (M6)
// f_k the fraction of the segment inside cylinder k (exact chord), in place of the midpoint
// harmonic mean of (M1); pairs of two cylinders across a gap see the fluid in the gap, and
// (M8) below makes the flux of the pairs across a circle consistent. Loads: phi inside cylinder k
// is harmonic, so it is fit (least squares over the cylinder's particles) by
//   phi_in = c_0 + sum_{m=1}^{M} (r/a)^m (c_m cos m theta + s_m sin m theta),           (M7)
// M = a/dp (at most a quarter of the particles); H_in = grad phi_in on r = a, the exterior
// field from the interface conditions (M5) with the exact normal, and T(H_out) n integrated
// on r = a. The fit also gives H at the cylinder's particles (in place of M2 there), and
// (M5) on r = a gives H at fluid particles within one spacing of two surfaces (a gap of
// about dp, where the same-region stencil of M2 is a single row).
//
// Consistent interface flux (interface formulation). The pair term mu_ij (phi_j - phi_i) of
// (M1, M6) is exact only for a potential linear along the pair's normal to a flat interface;
// the tangential part and the curvature of the exterior field leave a lattice-dependent error
// along r = a (a lone cylinder feels a self-force). The consistent term of row i is
// mu_i (phi_i^c(r_j) - phi_i), phi_i^c the potential of i's side continued to r_j, written as
//   mu_ij (phi_j - phi_i) + C_ij,
//   C_ij = mu_i (P_i^c(r_j) - P(r_i)) - mu_ij (P(r_j) - P(r_i)),                        (M8)
// for every pair whose segment crosses a circle, P the local expansion from the fits (M7):
// inside cylinder k, phi_in; in the fluid next to it, the exterior potential of (M5) mode by
// mode, phi_out = c_0 + Re[(1 + beta)/2 (f(z) - c_0) + (1 - beta)/2 (f(1/conj z) - c_0)],
// f(z) = sum_m (c_m - i s_m) z^m. C_ij goes to the right-hand side and (M1, M6), (M7), (M8)
// are iterated (defect correction, the matrix stays symmetric) until the fit coefficients
// change by less than `interface_tolerance` of the largest. The converged potential
// satisfies row i exactly for any potential of the form (M7) inside and (M8) outside.
#pragma once

#include "cell_list.h"
#include "load.h"
#include "wcsph_solver.h" // sph::Kernel

#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

namespace magchain::sph {

/// Plain particle data of one magnetostatic problem (any order; results in the same order).
struct MagnetostaticParticles {
  std::vector<double> x, y;            // positions [m], x periodic on [0, length)
  std::vector<double> volume;          // V_i [m^2]
  std::vector<double> permeability;    // mu_i [H/m]: mu0 in fluid, (1 + chi) mu0 in cylinders
  std::vector<std::uint8_t> dirichlet; // 1: potential prescribed (wall particles)
  std::vector<double> potential;       // phi where dirichlet = 1, initial guess elsewhere [A]
  std::vector<std::int32_t> region;    // 0: fluid and walls, k + 1: cylinder k (gradient stencils)
  std::size_t size() const { return x.size(); }
};

enum class MagnetostaticFormulation {
  paper,    // (M1), loads (M3-M5): the paper's harmonic mean at the midpoint
  interface // (M6, M8), loads (M7): exact circles in a consistent flux, interior harmonic fit
};

/// The exact cylinders of the interface formulation (unused by the paper's).
struct MagnetostaticCylinders {
  std::vector<std::array<double, 2>> centers; // [m]
  double radius = 0;                          // a [m]
  std::vector<double> permeability;           // mu_k [H/m], one per cylinder
  double fluid_permeability = 0;              // mu_f [H/m]
};

struct MagnetostaticOptions {
  double length = 0;           // periodic length L [m]
  double y_min = 0, y_max = 0; // extent of all particles in y [m]
  double spacing = 0;          // dp [m]
  double smoothing_length = 0; // h [m]
  Kernel kernel = Kernel::wendland_c2;
  double solver_tolerance = 1e-10;
  int max_iterations = 0; // 0: 10 x unknowns
  MagnetostaticFormulation formulation = MagnetostaticFormulation::paper;
  double interface_tolerance = 1e-8; // defect correction (M8): relative change of the fits
  int interface_max_corrections = 100;
  MagnetostaticCylinders cylinders; // needed by the interface formulation
};

struct MagnetostaticSolution {
  std::vector<double> phi, hx, hy; // per particle, input order
  int iterations = 0;
  double residual = 0;        // |b - A phi| / |b| reached by CG
  double symmetry_defect = 0; // max |A - A^T| / max |A| of the scaled matrix (round-off)
  std::size_t unknowns = 0, nonzeros = 0;
  int interface_corrections = 0; // defect-correction passes of (M8), 0 for the paper's
  double interface_change = 0;   // last relative change of the fits (M7)
  double assembly_time = 0, solve_time = 0, gradient_time = 0; // [s]
};

/// The Maxwell-stress load on a cylinder and how it was integrated.
struct CylinderMaxwellLoad : Load {
  double ring_radius = 0;     // a + delta of (M3), a for (M5, M7) [m]
  bool from_interior = false; // (M5) or (M7) used (field from inside)
  int harmonic_modes = 0;     // M of (M7), 0 for (M3, M5)
};

/// Solves (M1) and evaluates (M2) on a fixed particle set; then loads (M3, M4).
class MagnetostaticSolver {
public:
  MagnetostaticSolver(const MagnetostaticParticles& particles, const MagnetostaticOptions& options);

  const MagnetostaticSolution& solve();
  const MagnetostaticSolution& solution() const { return result_; }

  /// H at (x, y) by the linear MLS fit (M4) of fluid-particle fields; false if no fit.
  bool fluid_field_at(double x, double y, double& hx, double& hy) const;
  /// H at (x, y) by the linear MLS fit (M4) of the particle fields of `region` only (0: fluid,
  /// k + 1: cylinder k; Dirichlet wall particles never take part); false if no particle of
  /// that region lies within the kernel support.
  bool field_at(double x, double y, std::int32_t region, double& hx, double& hy) const;

  /// Maxwell-stress loads (M3) on cylinders of `radius` at `centers` in a fluid of `mu0`;
  /// walls at y = wall_bottom, wall_top bound the ring radius as well; delta = ring_offset
  /// [m] (0: twice the kernel support) unless half the gap is smaller.
  std::vector<CylinderMaxwellLoad>
  cylinder_loads(const std::vector<std::array<double, 2>>& centers, double radius, double mu0,
                 const std::vector<double>& relative_permeability, double wall_bottom,
                 double wall_top, int ring_points = 360, double ring_offset = 0) const;

private:
  template <typename KernelType> void assemble_and_solve(const KernelType& kernel);
  template <typename KernelType> void particle_fields(const KernelType& kernel);
  CylinderMaxwellLoad surface_load_from_interior(std::size_t k, double cx, double cy, double radius,
                                                 double beta, double mu0, int ring_points) const;
  double segment_permeability(std::size_t i, double dx, double dy) const;
  void near_cylinders();
  void fit_interior_harmonics();
  void
  interface_defect_correction(const std::function<void(const std::vector<double>&)>& solve_with,
                              std::size_t unknowns);
  void interior_harmonic_fields();
  double interior_potential(std::size_t k, double x, double y) const;
  double exterior_potential(std::size_t k, double x, double y) const;
  std::complex<double> unit_offset(std::size_t k, double x, double y) const;
  void near_surface_fluid_fields();
  CylinderMaxwellLoad harmonic_surface_load(std::size_t k, double beta, double mu0,
                                            int ring_points) const;
  template <typename KernelType>
  bool fit_field(const KernelType& kernel, double x, double y, std::int32_t region, double& hx,
                 double& hy) const;

  MagnetostaticOptions options_;
  MagnetostaticParticles p_;         // in cell-list order
  std::vector<std::uint32_t> order_; // sorted index -> input index
  CellList cells_;
  std::vector<double> hx_, hy_, phi_; // sorted order
  // interface formulation: up to 4 cylinders within a + support of each particle (-1: none)
  std::vector<std::array<std::int32_t, 4>> near_;
  struct HarmonicFit {
    std::vector<double> cosine, sine; // c_m, s_m of (M7), m = 0..M (sine[0] unused)
  };
  std::vector<HarmonicFit> harmonic_; // per cylinder, after solve()
  struct FitSystem {                  // least squares of (M7) for one cylinder
    std::vector<std::size_t> inside;  // its particles (sorted indices)
    int modes = 0;                    // M
    std::vector<double> design;       // count x (2M + 1), row-major
    std::vector<double> gram;         // Cholesky factor of design^T design
  };
  std::vector<FitSystem> fits_;
  struct InterfacePair {         // a pair of (M1) whose segment crosses a circle (M8)
    std::uint32_t row, i, j;     // unknown of i; sorted particle indices
    double weight, permeability; // w_ij / mu_ij of (M1) scaled; mu_ij of (M6)
    double dx, dy;               // r_i - r_j (periodic)
  };
  double interface_flux_correction(const InterfacePair& pair) const;
  std::vector<InterfacePair> interface_pairs_;
  /// f(z) = sum_m (c_m - i s_m) z^m of (M7): phi_in = Re f
  static std::complex<double> harmonic_value(const HarmonicFit& fit, std::complex<double> z);
  /// H = grad phi_in of (M7) at z = (r - c) / a
  static void harmonic_gradient(const HarmonicFit& fit, std::complex<double> z, double radius,
                                double& hx, double& hy);
  MagnetostaticSolution result_;
};

} // namespace magchain::sph
