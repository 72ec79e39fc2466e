// Rayleigh multipole solution for cylinders in free space (equations R1-R3 of multipole.h).
#include "verification/reference/multipole.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace magchain::reference {

namespace {

using complex = std::complex<double>;
constexpr double pi = 3.14159265358979323846;
constexpr complex imaginary_unit{0, 1};

// Contrast factor of a cylinder: K = (beta - 1)/(beta + 1) = chi/(chi + 2).
double contrast_factor(double susceptibility) {
  return susceptibility / (susceptibility + 2);
}

// Dimensionless regular-field coefficient e_km (units H0 a) of the applied potential -i H0 z
// about the centre z_k (scaled by a): -i z_k for m = 0, -i for m = 1.
complex applied_regular_coefficient(complex center, int m) {
  if (m == 0)
    return -imaginary_unit * center;
  if (m == 1)
    return -imaginary_unit;
  return 0;
}

// Largest magnitude of the dimensionless force among all cylinders.
double max_force(const std::vector<MultipoleLoad>& loads) {
  double largest = 0;
  for (const auto& load : loads)
    largest = std::max(largest, std::hypot(load.force_x, load.force_y));
  return largest;
}

} // namespace

FreeSpaceMultipoleSolution::FreeSpaceMultipoleSolution(std::vector<MultipoleCylinder> cylinders,
                                                       double radius, double applied_field,
                                                       int order)
    : cylinders_(std::move(cylinders)), radius_(radius), applied_field_(applied_field),
      order_(order) {
  if (!(radius > 0))
    throw std::invalid_argument("multipole: cylinder radius must be positive");
  if (order < 1)
    throw std::invalid_argument("multipole: truncation order must be >= 1");
  const int cylinder_count = static_cast<int>(cylinders_.size());
  for (const auto& cylinder : cylinders_) {
    if (!(cylinder.susceptibility > -1))
      throw std::invalid_argument("multipole: susceptibility must be > -1 (beta > 0)");
    centers_.emplace_back(cylinder.x / radius, cylinder.y / radius);
  }
  for (int k = 0; k < cylinder_count; ++k)
    for (int j = 0; j < k; ++j)
      if (std::abs(centers_[k] - centers_[j]) <= 2)
        throw std::invalid_argument("multipole: cylinders " + std::to_string(j) + " and " +
                                    std::to_string(k) + " overlap or touch");

  const int M = order_;
  const int unknowns = 2 * cylinder_count * M;
  // Unknowns: x_kn = sqrt(n) c_kn (dimensionless), stored as (Re, Im) pairs. Row m of cylinder
  // k is equation (R1) scaled by sqrt(m):
  //   x_km + K_k sum_{j != k, n} conj(S_kj(m, n)) conj(x_jn) = -K_k sqrt(m) conj(e0_km),
  // with S = sqrt(m/n) binom(n+m-1, m) (-1)^m rho^(n+m), rho = a/(z_k - z_j) (R2). The sqrt
  // scaling makes the coupling block symmetric in (m, n) and keeps the system well conditioned.
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(unknowns, unknowns);
  Eigen::VectorXd right_hand_side = Eigen::VectorXd::Zero(unknowns);
  std::vector<double> sqrt_index(M + 2);
  for (int n = 0; n <= M + 1; ++n)
    sqrt_index[n] = std::sqrt(static_cast<double>(n));

  for (int k = 0; k < cylinder_count; ++k) {
    const double contrast = contrast_factor(cylinders_[k].susceptibility);
    // e0_k1 = -i: Re part 0, Im part -1 -> imaginary row gets K sqrt(1) Im(e0) = -K.
    right_hand_side[2 * (k * M) + 1] = -contrast;
    for (int j = 0; j < cylinder_count; ++j) {
      if (j == k)
        continue;
      const complex rho = 1.0 / (centers_[k] - centers_[j]);
      for (int n = 1; n <= M; ++n) {
        complex reexpansion = std::pow(rho, n); // binom(n-1, 0) rho^n, m = 0
        const int column = 2 * (j * M + n - 1);
        for (int m = 1; m <= M; ++m) {
          reexpansion *= -static_cast<double>(n + m - 1) / m * rho; // (R2) recurrence in m
          const complex scaled = reexpansion * (sqrt_index[m] / sqrt_index[n]);
          const int row = 2 * (k * M + m - 1);
          // conj(S) conj(x) = (Sr p - Si q) - i (Si p + Sr q)
          system(row, column) += contrast * scaled.real();
          system(row, column + 1) -= contrast * scaled.imag();
          system(row + 1, column) -= contrast * scaled.imag();
          system(row + 1, column + 1) -= contrast * scaled.real();
        }
      }
    }
  }
  const Eigen::VectorXd solution = system.partialPivLu().solve(right_hand_side);

  exterior_.assign(static_cast<std::size_t>(cylinder_count) * M, 0.0);
  for (int k = 0; k < cylinder_count; ++k)
    for (int n = 1; n <= M; ++n) {
      const int index = 2 * (k * M + n - 1);
      exterior_[k * M + n - 1] = complex(solution[index], solution[index + 1]) / sqrt_index[n];
    }

  // Regular coefficients e_km, m = 0..M+1 (R2): applied field + all other cylinders.
  const int regular_stride = M + 2;
  regular_.assign(static_cast<std::size_t>(cylinder_count) * regular_stride, 0.0);
  for (int k = 0; k < cylinder_count; ++k) {
    complex* regular = &regular_[k * regular_stride];
    for (int m = 0; m <= M + 1; ++m)
      regular[m] = applied_regular_coefficient(centers_[k], m);
    for (int j = 0; j < cylinder_count; ++j) {
      if (j == k)
        continue;
      const complex rho = 1.0 / (centers_[k] - centers_[j]);
      for (int n = 1; n <= M; ++n) {
        const complex coefficient = exterior_[j * M + n - 1];
        complex reexpansion = std::pow(rho, n);
        regular[0] += coefficient * reexpansion;
        for (int m = 1; m <= M + 1; ++m) {
          reexpansion *= -static_cast<double>(n + m - 1) / m * rho;
          regular[m] += coefficient * reexpansion;
        }
      }
    }
  }
}

FreeSpaceMultipoleSolution
FreeSpaceMultipoleSolution::converged(const std::vector<MultipoleCylinder>& cylinders,
                                      double radius, double applied_field,
                                      const MultipoleOptions& options) {
  if (options.order < 0)
    throw std::invalid_argument("multipole: order must be >= 0 (0: automatic)");
  if (options.order > 0)
    return FreeSpaceMultipoleSolution(cylinders, radius, applied_field, options.order);
  if (!(options.tolerance > 0))
    throw std::invalid_argument("multipole: tolerance must be positive");
  if (applied_field == 0) { // no field: phi = 0, nothing to converge
    FreeSpaceMultipoleSolution trivial(cylinders, radius, applied_field, 1);
    trivial.last_force_change_ = 0;
    return trivial;
  }

  // Order sequence 8, 12, 18, 27, ... (factor 1.5); forces compared in units mu0 H0^2 a.
  constexpr int first_order = 8;
  constexpr int largest_order = 1600;
  constexpr double force_floor = 1e-3; // absolute scale for (nearly) force-free configurations
  const double force_unit = applied_field * applied_field * radius; // mu0 = 1 below
  auto dimensionless_loads = [&](const FreeSpaceMultipoleSolution& solution) {
    std::vector<MultipoleLoad> loads = solution.loads(1.0);
    for (auto& load : loads) {
      load.force_x /= force_unit;
      load.force_y /= force_unit;
    }
    return loads;
  };
  int order = first_order;
  std::vector<MultipoleLoad> previous_loads =
      dimensionless_loads(FreeSpaceMultipoleSolution(cylinders, radius, applied_field, order));
  double previous_change = std::numeric_limits<double>::infinity();
  while (true) {
    order = std::min(largest_order, std::max(order + 4, (3 * order + 1) / 2));
    FreeSpaceMultipoleSolution current(cylinders, radius, applied_field, order);
    const std::vector<MultipoleLoad> current_loads = dimensionless_loads(current);
    double change = 0;
    for (std::size_t k = 0; k < current_loads.size(); ++k)
      change = std::max(change, std::hypot(current_loads[k].force_x - previous_loads[k].force_x,
                                           current_loads[k].force_y - previous_loads[k].force_y));
    change /= std::max(max_force(current_loads), force_floor);
    if (!std::isfinite(change))
      throw std::runtime_error("multipole: non-finite forces (check the inputs)");
    // Converged, or at the round-off plateau (change no longer decreasing, already tiny).
    const bool round_off_plateau =
        change < 1e3 * options.tolerance && change > 0.5 * previous_change;
    if (change <= options.tolerance || round_off_plateau || order == largest_order) {
      current.last_force_change_ = change;
      return current;
    }
    previous_change = change;
    previous_loads = current_loads;
  }
}

complex FreeSpaceMultipoleSolution::exterior_derivative(complex z_scaled) const {
  // w'(z) = -i - sum_j t_j^2 sum_n n c_jn t_j^(n-1), t_j = 1/(z - z_j)  (units H0)
  const int M = order_;
  complex derivative = -imaginary_unit;
  for (std::size_t j = 0; j < centers_.size(); ++j) {
    const complex t = 1.0 / (z_scaled - centers_[j]);
    complex horner = 0;
    for (int n = M; n >= 1; --n)
      horner = horner * t + static_cast<double>(n) * exterior_[j * M + n - 1];
    derivative -= horner * t * t;
  }
  return derivative;
}

complex FreeSpaceMultipoleSolution::interior_derivative(int cylinder, complex z_scaled) const {
  // w'(z) = sum_m m d_km u^(m-1), d_km = e_km + conj(c_km) (R1), u = z - z_k   (units H0)
  const int M = order_;
  const complex u = z_scaled - centers_[cylinder];
  const complex* regular = &regular_[cylinder * (M + 2)];
  complex horner = 0;
  for (int m = M; m >= 1; --m) {
    const complex interior = regular[m] + std::conj(exterior_[cylinder * M + m - 1]);
    horner = horner * u + static_cast<double>(m) * interior;
  }
  return horner;
}

std::array<double, 2> FreeSpaceMultipoleSolution::exterior_field(double x, double y) const {
  const complex derivative = exterior_derivative(complex(x, y) / radius_) * applied_field_;
  return {derivative.real(), -derivative.imag()}; // H_x - i H_y = w'
}

std::array<double, 2> FreeSpaceMultipoleSolution::interior_field(int cylinder, double x,
                                                                 double y) const {
  const complex derivative =
      interior_derivative(cylinder, complex(x, y) / radius_) * applied_field_;
  return {derivative.real(), -derivative.imag()};
}

std::array<double, 2> FreeSpaceMultipoleSolution::field(double x, double y) const {
  const complex z_scaled = complex(x, y) / radius_;
  for (std::size_t k = 0; k < centers_.size(); ++k)
    if (std::abs(z_scaled - centers_[k]) < 1)
      return interior_field(static_cast<int>(k), x, y);
  return exterior_field(x, y);
}

double FreeSpaceMultipoleSolution::potential(double x, double y) const {
  const int M = order_;
  const complex z_scaled = complex(x, y) / radius_;
  for (std::size_t k = 0; k < centers_.size(); ++k) {
    const complex u = z_scaled - centers_[k];
    if (std::abs(u) < 1) {
      // Interior series; d_k0 = e_k0 makes phi continuous (c has no n = 0 term).
      const complex* regular = &regular_[k * (M + 2)];
      complex horner = 0;
      for (int m = M; m >= 1; --m)
        horner = horner * u + regular[m] + std::conj(exterior_[k * M + m - 1]);
      return (horner * u + regular[0]).real() * applied_field_ * radius_;
    }
  }
  complex potential = -imaginary_unit * z_scaled;
  for (std::size_t j = 0; j < centers_.size(); ++j) {
    const complex t = 1.0 / (z_scaled - centers_[j]);
    complex horner = 0;
    for (int n = M; n >= 1; --n)
      horner = horner * t + exterior_[j * M + n - 1];
    potential += horner * t;
  }
  return potential.real() * applied_field_ * radius_;
}

std::vector<MultipoleLoad> FreeSpaceMultipoleSolution::loads(double mu0, double contour_radius,
                                                             int quadrature_points) const {
  const double contour = contour_radius > 0 ? contour_radius / radius_ : 1.0;
  if (contour < 1 - 1e-14)
    throw std::invalid_argument("multipole: force contour must lie in the fluid (r >= a)");
  const int points = quadrature_points > 0 ? quadrature_points : 2 * order_ + 64;
  const double scale = mu0 * applied_field_ * applied_field_ * radius_; // mu0 H0^2 a
  std::vector<MultipoleLoad> result(centers_.size());
  for (std::size_t k = 0; k < centers_.size(); ++k) {
    for (std::size_t j = 0; j < centers_.size(); ++j)
      if (j != k && std::abs(centers_[j] - centers_[k]) <= contour + 1)
        throw std::invalid_argument("multipole: force contour cuts a neighbouring cylinder");
    // (R3): F_x - i F_y = (1/2) r sum_q w'^2 n_q dtheta;  torque = -(1/2) Im sum_q u^2 w'^2 dtheta
    complex conjugate_force = 0;
    double torque = 0;
    const double step = 2 * pi / points;
    for (int q = 0; q < points; ++q) {
      const complex normal = std::polar(1.0, q * step);
      const complex u = contour * normal;
      const complex derivative = exterior_derivative(centers_[k] + u);
      const complex squared = derivative * derivative;
      conjugate_force += squared * u;
      torque -= (u * u * squared).imag();
    }
    result[k].force_x = 0.5 * step * conjugate_force.real() * scale;
    result[k].force_y = -0.5 * step * conjugate_force.imag() * scale;
    result[k].torque_z = 0.5 * step * torque * scale * radius_;
  }
  return result;
}

std::vector<MultipoleLoad> FreeSpaceMultipoleSolution::loads_from_residues(double mu0) const {
  const int M = order_;
  const double scale = mu0 * applied_field_ * applied_field_ * radius_;
  std::vector<MultipoleLoad> result(centers_.size());
  for (std::size_t k = 0; k < centers_.size(); ++k) {
    complex sum = 0;
    for (int n = 1; n <= M; ++n)
      sum += static_cast<double>(n) * (n + 1) * exterior_[k * M + n - 1] *
             regular_[k * (M + 2) + n + 1];
    const complex conjugate_force = -2 * pi * sum;
    result[k].force_x = conjugate_force.real() * scale;
    result[k].force_y = -conjugate_force.imag() * scale;
  }
  return result;
}

std::complex<double> FreeSpaceMultipoleSolution::exterior_coefficient(int cylinder, int n) const {
  if (cylinder < 0 || cylinder >= static_cast<int>(centers_.size()) || n < 1 || n > order_)
    throw std::out_of_range("multipole: coefficient index out of range");
  return exterior_[cylinder * order_ + n - 1] * applied_field_ * radius_;
}

std::vector<MultipoleLoad> free_space_loads(const std::vector<MultipoleCylinder>& cylinders,
                                            double radius, double applied_field, double mu0,
                                            const MultipoleOptions& options) {
  return FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field, options)
      .loads(mu0);
}

std::array<double, 2> free_space_field(const std::vector<MultipoleCylinder>& cylinders,
                                       double radius, double applied_field, double x, double y,
                                       const MultipoleOptions& options) {
  return FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field, options)
      .field(x, y);
}

double free_space_potential(const std::vector<MultipoleCylinder>& cylinders, double radius,
                            double applied_field, double x, double y,
                            const MultipoleOptions& options) {
  return FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field, options)
      .potential(x, y);
}

} // namespace magchain::reference
