// Rayleigh multipole method for a square array of cylinders (lattice constant L) in a mean
// field H0 e_y, i.e. one centred cylinder in an L x L cell, periodic in x, with phi fixed on
// the walls y = 0, L (the walls are equipotentials of the array by its symmetry).
//
// Outside: w = -i H_ext z + sum_p sum_n c_n (a / (z - z_p))^n, z_p = L (p1 + i p2). The sum over
// p is taken row by row (p1 first, along the walls, then rows p2): that is the slab of the
// Dirichlet cell, and it makes the dipole lattice sum S_2 = pi / L^2 (G_2(i) = pi).
// Symmetry: phi is odd under z -> -z and even under x -> -x, so only odd n appear and
// c_n = i gamma_n with gamma_n real. The regular field about the central cylinder is
//   e_m = -i H_ext a delta_m1 - i sum_n gamma_n binom(n+m-1, m) (a/L)^(n+m) G_(n+m)     (L1)
// (G_l: unit square-lattice sums), and (R1), c_m = -K conj(e_m), becomes the real system
//   gamma_m + K sum_n binom(n+m-1, m) (a/L)^(n+m) G_(n+m) gamma_n = -K H_ext a delta_m1. (L2)
// Mean field: row by row, w(z + i L) - w(z) -> H_ext L - 2 pi i c_1 a / L, so the potential
// drop across one cell is H0 L with H0 = H_ext + 2 pi a Im(c_1) / L^2 = H_ext (1 + 2 f gamma_1),
// gamma_1 in units H_ext a. The flux through any horizontal line is mu0 H_ext L (w' has mean
// -i H_ext along it), and the energy integral equals flux x potential drop, so
//   mu_eff / mu0 = H_ext / H0 = 1 / (1 + 2 f gamma_1).                                    (L3)
// Dipole-only truncation reproduces Maxwell-Garnett, (1 + K f)/(1 - K f).
#include "verification/reference/multipole.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace magchain::reference {

namespace {
constexpr double pi = 3.14159265358979323846;
}

std::vector<double> square_lattice_sums(int max_l) {
  if (max_l < 0)
    throw std::invalid_argument("square_lattice_sums: max_l must be >= 0");
  std::vector<double> sums(std::max(max_l + 1, 5), 0.0);
  sums[2] = pi; // rows-first convention (Dirichlet-wall cell)
  // G_4 = Gamma(1/4)^8 / (960 pi^2) for the square lattice (g2 = 60 G_4, g3 = 0).
  sums[4] = std::pow(std::tgamma(0.25), 8) / (960 * pi * pi);
  // Weierstrass P: P(z) = z^-2 + sum_{k>=1} b_k z^(2k), b_k = (2k+1) G_(2k+2), with
  // b_k = 3 / ((2k+3)(k-2)) sum_{m=1}^{k-2} b_m b_(k-1-m) for k >= 3; b_2 = 5 G_6 = 0 here.
  const int largest_k = (max_l - 2) / 2;
  std::vector<double> weierstrass(std::max(largest_k + 1, 3), 0.0);
  weierstrass[1] = 3 * sums[4];
  weierstrass[2] = 0;
  for (int k = 3; k <= largest_k; ++k) {
    double convolution = 0;
    for (int m = 1; m <= k - 2; ++m)
      convolution += weierstrass[m] * weierstrass[k - 1 - m];
    weierstrass[k] = 3 * convolution / ((2.0 * k + 3) * (k - 2));
    sums[2 * k + 2] = weierstrass[k] / (2 * k + 1);
  }
  sums.resize(max_l + 1);
  return sums;
}

namespace {

// Solve (L2) with odd multipoles n = 1, 3, ..., order; returns gamma_1 (units H_ext a).
double square_array_dipole(double contrast, double radius_over_cell, int order,
                           const std::vector<double>& lattice_sums) {
  const int unknowns = (order + 1) / 2;
  // Scaled unknowns x_n = sqrt(n) gamma_n, rows scaled by sqrt(m): symmetric coupling
  // sqrt(m/n) binom(n+m-1, m) (a/L)^(n+m) G_(n+m).
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(unknowns, unknowns);
  for (int column = 0; column < unknowns; ++column) {
    const int n = 2 * column + 1;
    // binom(n+m-1, m) (a/L)^(n+m) by the recurrence in m (no overflow for large orders).
    double reexpansion = std::pow(radius_over_cell, n);
    int m_done = 0;
    for (int row = 0; row < unknowns; ++row) {
      const int m = 2 * row + 1;
      for (; m_done < m; ++m_done)
        reexpansion *= (n + m_done) / static_cast<double>(m_done + 1) * radius_over_cell;
      system(row, column) +=
          contrast * std::sqrt(static_cast<double>(m) / n) * reexpansion * lattice_sums[n + m];
    }
  }
  Eigen::VectorXd right_hand_side = Eigen::VectorXd::Zero(unknowns);
  right_hand_side[0] = -contrast;
  const Eigen::VectorXd solution = system.partialPivLu().solve(right_hand_side);
  return solution[0]; // sqrt(1) gamma_1
}

} // namespace

SquareArrayResult square_array_solve(double beta, double area_fraction,
                                     const MultipoleOptions& options) {
  if (!(beta > 0))
    throw std::invalid_argument("square array: beta = mu/mu0 must be positive");
  if (!(area_fraction > 0) || !(area_fraction < pi / 4))
    throw std::invalid_argument("square array: area fraction must lie in (0, pi/4)");
  if (options.order < 0 || !(options.tolerance > 0))
    throw std::invalid_argument("square array: order >= 0 and tolerance > 0 required");
  const double contrast = (beta - 1) / (beta + 1);
  const double radius_over_cell = std::sqrt(area_fraction / pi);
  auto permeability = [&](double gamma) { return 1 / (1 + 2 * area_fraction * gamma); }; // (L3)

  SquareArrayResult result;
  if (options.order > 0) {
    const int order = options.order % 2 == 1 ? options.order : options.order + 1;
    result.order = order;
    result.dipole_coefficient =
        square_array_dipole(contrast, radius_over_cell, order, square_lattice_sums(2 * order));
    result.effective_permeability = permeability(result.dipole_coefficient);
    return result;
  }
  constexpr int largest_order = 4001;
  const std::vector<double> lattice_sums = square_lattice_sums(2 * largest_order);
  int order = 7;
  double previous =
      permeability(square_array_dipole(contrast, radius_over_cell, order, lattice_sums));
  double previous_change = std::numeric_limits<double>::infinity();
  while (true) {
    order = std::min(largest_order, 2 * ((3 * order + 1) / 4) + 1); // ~ x 1.5, odd
    const double gamma = square_array_dipole(contrast, radius_over_cell, order, lattice_sums);
    const double current = permeability(gamma);
    const double change = std::abs(current - previous) / std::abs(current);
    const bool round_off_plateau =
        change < 1e3 * options.tolerance && change > 0.5 * previous_change;
    if (change <= options.tolerance || round_off_plateau || order == largest_order) {
      result.order = order;
      result.last_change = change;
      result.dipole_coefficient = gamma;
      result.effective_permeability = current;
      return result;
    }
    previous = current;
    previous_change = change;
  }
}

double square_array_effective_permeability(double beta, double area_fraction,
                                           const MultipoleOptions& options) {
  return square_array_solve(beta, area_fraction, options).effective_permeability;
}

} // namespace magchain::reference
