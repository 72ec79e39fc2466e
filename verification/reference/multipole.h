#pragma once
// Independent semi-analytic magnetostatic reference: Rayleigh's multipole method for
// paramagnetic circular cylinders (radius a, permeability beta mu0, beta = 1 + chi) in a
// uniform applied field H0 e_y. No FE code: plain complex analysis + one dense Eigen solve.
//
// Convention (the project's): H = grad(phi), phi -> H0 y far away, div(mu grad phi) = 0.
// Complex form: phi = Re w(z), z = x + i y, so H_x - i H_y = w'(z) and H0 y = Re(-i H0 z).
//   outside (all cylinders j):  w = -i H0 z + sum_j sum_{n=1..M} c_jn (a / (z - z_j))^n
//   inside cylinder k:          w = sum_{m=0..M} d_km ((z - z_k) / a)^m
// Matching phi and mu dphi/dr on |z - z_k| = a mode by mode gives (K = chi / (chi + 2))
//   c_km = -K conj(e_km),  d_km = e_km + conj(c_km) = (1 - K) e_km,                 (R1)
// where e_km are the Taylor coefficients of the regular field about z_k (applied field +
// all other cylinders, re-expanded with the binomial series
//   (a / (z - z_j))^n = sum_m binom(n+m-1, m) (-1)^m (a/b)^(n+m) ((z - z_k)/a)^m,
//   b = z_k - z_j).                                                                 (R2)
// Force per unit depth from the Maxwell stress T = mu0 (H (x) H - |H|^2/2 I):
//   T n = (mu0/2) h^2 conj(n) with h = H_x + i H_y,  F_x - i F_y = (mu0/2) oint w'^2 n ds. (R3)
#include <array>
#include <complex>
#include <vector>

namespace magchain::reference {

struct MultipoleCylinder {
  double x = 0, y = 0;
  double susceptibility = 1;
}; // centre [m], chi
struct MultipoleLoad {
  double force_x = 0, force_y = 0, torque_z = 0;
}; // per unit depth [N/m], [N m/m]
struct MultipoleOptions {
  int order = 0; /* 0: automatic until converged */
  double tolerance = 1e-12;
};

// Free space: equal cylinders of radius a in a uniform field H0 e_y, fluid permeability mu0.
// Potential phi with H = grad(phi) (the project's convention; phi -> H0 y far away).
// Returns the Maxwell-stress force and torque on each cylinder (T = mu0 (H(x)H - |H|^2/2 I)
// integrated on a circle in the fluid around it; the torque on a linear isotropic cylinder is 0).
std::vector<MultipoleLoad> free_space_loads(const std::vector<MultipoleCylinder>& cylinders,
                                            double radius, double applied_field, double mu0,
                                            const MultipoleOptions& = {});
// Field H = grad(phi) at a point (inside or outside the cylinders), same configuration.
// Each call solves the configuration; for many points use FreeSpaceMultipoleSolution below.
std::array<double, 2> free_space_field(const std::vector<MultipoleCylinder>& cylinders,
                                       double radius, double applied_field, double x, double y,
                                       const MultipoleOptions& = {});
// Square array of cylinders (= one centred cylinder in an L x L cell, periodic in x, phi fixed at
// 0 and H0 L on the walls y = 0, L): mu_eff/mu0 = integral of mu |grad phi|^2 / (mu0 H0^2 L^2),
// area fraction f = pi a^2/L^2.
double square_array_effective_permeability(double beta, double area_fraction,
                                           const MultipoleOptions& = {});

// ---- Additions (beyond the contract above) ------------------------------------------------

// Potential phi (H = grad phi) at a point, free space; continuous across the cylinder surfaces.
double free_space_potential(const std::vector<MultipoleCylinder>& cylinders, double radius,
                            double applied_field, double x, double y, const MultipoleOptions& = {});

// One solved free-space configuration: loads, fields and potentials reuse one dense solve.
class FreeSpaceMultipoleSolution {
public:
  // Solve at a fixed truncation order: multipoles n = 1..order on every cylinder.
  // Throws std::invalid_argument for overlapping cylinders or bad parameters.
  FreeSpaceMultipoleSolution(std::vector<MultipoleCylinder> cylinders, double radius,
                             double applied_field, int order);

  // Automatic truncation control (options.order == 0): the order grows geometrically until the
  // Maxwell-stress forces change by at most tolerance * max(max_k |F_k|, 1e-3 mu0 H0^2 a)
  // between two successive orders; the solution at the larger order is returned.
  // options.order > 0 solves at that order only.
  static FreeSpaceMultipoleSolution converged(const std::vector<MultipoleCylinder>& cylinders,
                                              double radius, double applied_field,
                                              const MultipoleOptions& options = {});

  int order() const { return order_; }
  std::size_t cylinder_count() const { return cylinders_.size(); }
  // Change of the dimensionless forces F/(mu0 H0^2 a) at the last order increase (automatic
  // mode; -1 for a fixed-order solve).
  double last_force_change() const { return last_force_change_; }

  // Maxwell-stress loads, trapezoidal rule on circles of radius contour_radius (>= a, and the
  // circle must stay clear of the other cylinders; 0 means r = a on the fluid side) with
  // quadrature_points nodes (0: automatic, 2 order + 64, enough to integrate the truncated
  // series exactly up to round-off).
  std::vector<MultipoleLoad> loads(double mu0, double contour_radius = 0,
                                   int quadrature_points = 0) const;
  // The same force from the residue theorem applied to (R3):
  //   F_x - i F_y = -(2 pi mu0 / a) sum_n n (n+1) c_kn e_k,n+1   (torque from residues: 0).
  std::vector<MultipoleLoad> loads_from_residues(double mu0) const;

  double potential(double x, double y) const;
  std::array<double, 2> field(double x, double y) const;
  // Same field, evaluated with the exterior (fluid-side) series even for points at or inside
  // the cylinder surfaces; used for one-sided limits at r = a.
  std::array<double, 2> exterior_field(double x, double y) const;
  std::array<double, 2> interior_field(int cylinder, double x, double y) const;

  // Exterior multipole coefficient c_kn [A] (potential units A), n = 1..order.
  std::complex<double> exterior_coefficient(int cylinder, int n) const;

private:
  std::complex<double> exterior_derivative(std::complex<double> z_scaled) const;
  std::complex<double> interior_derivative(int cylinder, std::complex<double> z_scaled) const;

  std::vector<MultipoleCylinder> cylinders_;
  std::vector<std::complex<double>> centers_; // z_k / a
  double radius_;
  double applied_field_;
  int order_;
  double last_force_change_ = -1;
  // Dimensionless (units H0 a) coefficients: exterior c[k*order + n-1], n = 1..order;
  // regular e[k*(order+2) + m], m = 0..order+1 (R2).
  std::vector<std::complex<double>> exterior_;
  std::vector<std::complex<double>> regular_;
};

// Square array, full result: effective permeability, the order used and the last change.
struct SquareArrayResult {
  double effective_permeability = 1;
  int order = 0;                 // largest (odd) multipole order kept
  double last_change = -1;       // relative change at the last order increase (automatic mode)
  double dipole_coefficient = 0; // Im c_1 / (H_ext a), the dimensionless dipole strength
};
// options.order > 0 keeps the odd multipoles n = 1, 3, ..., order (an even order is rounded up);
// 0 grows the order until mu_eff changes by at most options.tolerance (relative).
SquareArrayResult square_array_solve(double beta, double area_fraction,
                                     const MultipoleOptions& = {});

// Square-lattice sums G_l = sum'_{p} (p1 + i p2)^(-l) for the unit lattice, l = 0..max_l
// (index l). G_2 = pi is the conditionally convergent sum taken row by row (over p1 first, i.e.
// along the periodic direction x, then over rows p2): the Dirichlet-wall cell convention.
// G_4 = Gamma(1/4)^8 / (960 pi^2); higher G_{4k} from the Weierstrass-P recurrence (g3 = 0);
// all other G_l vanish by the lattice's four-fold symmetry.
std::vector<double> square_lattice_sums(int max_l);

} // namespace magchain::reference
