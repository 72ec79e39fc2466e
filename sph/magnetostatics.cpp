#include "magnetostatics.h"
#include "periodic.h"

// Eigen's alignment is pinned to 16 bytes for all of sph/ (sph/CMakeLists.txt).
#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <stdexcept>

namespace magchain::sph {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename Function> auto with_kernel(Kernel kind, double h, Function&& f) {
  if (kind == Kernel::quintic_spline)
    return f(QuinticSpline(h));
  return f(WendlandC2(h));
}

constexpr std::size_t no_particle = std::numeric_limits<std::size_t>::max();

// (M5): adds T(H_out) n ds at the surface point of normal n, H_out from the interior field
// H_in by H_t,out = H_t,in, H_n,out = beta H_n,in.
void add_surface_stress(CylinderMaxwellLoad& load, double nx, double ny, double hx_in, double hy_in,
                        double beta, double mu0, double radius, double ds) {
  const double ht = -hx_in * ny + hy_in * nx;
  const double hn = beta * (hx_in * nx + hy_in * ny);
  const double ox = hn * nx - ht * ny, oy = hn * ny + ht * nx;
  const double h2 = ox * ox + oy * oy;
  const double tx = mu0 * (ox * hn - 0.5 * h2 * nx), ty = mu0 * (oy * hn - 0.5 * h2 * ny);
  load.force_x += tx * ds;
  load.force_y += ty * ds;
  load.torque += radius * (nx * ty - ny * tx) * ds;
}

// Cholesky factorisation A = L L^T in place (row-major n x n, lower triangle); false if A
// is not numerically positive definite. Dense Eigen decompositions are not used here: their
// out-of-line instantiations, built with sph/'s alignment, would interpose on libgmsh's
// (which exports its own Eigen) and mix heap alignments (sph/CMakeLists.txt).
bool cholesky_factor(std::vector<double>& a, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (std::size_t k = 0; k < j; ++k)
      d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0))
      return false;
    a[j * n + j] = std::sqrt(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double v = a[i * n + j];
      for (std::size_t k = 0; k < j; ++k)
        v -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = v / a[j * n + j];
    }
  }
  return true;
}

// Solves L L^T x = b in place with the factor of cholesky_factor.
void cholesky_solve(const std::vector<double>& l, std::size_t n, std::vector<double>& b) {
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < i; ++k)
      b[i] -= l[i * n + k] * b[k];
    b[i] /= l[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    for (std::size_t k = i + 1; k < n; ++k)
      b[i] -= l[k * n + i] * b[k];
    b[i] /= l[i * n + i];
  }
}

// Anderson mixing (type II) of a fixed-point iteration x = G(x): from the last `depth`
// differences of G and of the residual f = G(x) - x, x_next = G - dG gamma, gamma the
// least-squares fit of f by df (normal equations; plain G if they are singular).
class AndersonMixing {
public:
  explicit AndersonMixing(std::size_t depth) : depth_(depth) {}
  std::vector<double> next(const std::vector<double>& g, const std::vector<double>& f) {
    g_.push_back(g);
    f_.push_back(f);
    if (g_.size() > depth_ + 1) {
      g_.erase(g_.begin());
      f_.erase(f_.begin());
    }
    const std::size_t columns = g_.size() - 1, size = g.size();
    if (columns == 0)
      return g;
    auto difference = [size](const std::vector<double>& u, const std::vector<double>& v) {
      std::vector<double> d(size);
      for (std::size_t q = 0; q < size; ++q)
        d[q] = u[q] - v[q];
      return d;
    };
    std::vector<std::vector<double>> df, dg;
    for (std::size_t c = 0; c < columns; ++c) {
      df.push_back(difference(f_[c + 1], f_[c]));
      dg.push_back(difference(g_[c + 1], g_[c]));
    }
    auto dot = [size](const std::vector<double>& u, const std::vector<double>& v) {
      double sum = 0;
      for (std::size_t q = 0; q < size; ++q)
        sum += u[q] * v[q];
      return sum;
    };
    std::vector<double> normal(columns * columns), gamma(columns);
    for (std::size_t r = 0; r < columns; ++r) {
      gamma[r] = dot(df[r], f);
      for (std::size_t c = 0; c < columns; ++c)
        normal[r * columns + c] = dot(df[r], df[c]);
    }
    if (!cholesky_factor(normal, columns)) {
      g_.erase(g_.begin(), g_.end() - 1);
      f_.erase(f_.begin(), f_.end() - 1);
      return g;
    }
    cholesky_solve(normal, columns, gamma);
    std::vector<double> x = g;
    for (std::size_t c = 0; c < columns; ++c)
      for (std::size_t q = 0; q < size; ++q)
        x[q] -= gamma[c] * dg[c][q];
    return x;
  }

private:
  std::size_t depth_;
  std::vector<std::vector<double>> g_, f_;
};
} // namespace

MagnetostaticSolver::MagnetostaticSolver(const MagnetostaticParticles& particles,
                                         const MagnetostaticOptions& options)
    : options_(options) {
  const std::size_t n = particles.size();
  if (particles.y.size() != n || particles.volume.size() != n ||
      particles.permeability.size() != n || particles.dirichlet.size() != n ||
      particles.potential.size() != n || particles.region.size() != n)
    throw std::invalid_argument("MagnetostaticSolver: particle arrays of different sizes");
  if (options.smoothing_length <= 0 || options.spacing <= 0 || options.length <= 0)
    throw std::invalid_argument("MagnetostaticSolver: non-positive length scale");
  const double support = support_factor(options.kernel) * options.smoothing_length;
  cells_.setup(options.length, options.y_min, options.y_max, support);
  cells_.build(particles.x, particles.y, order_);
  // Particles into cell order (contiguous neighbour spans).
  auto permute = [this](const auto& in, auto& out) {
    out.resize(in.size());
    for (std::size_t k = 0; k < order_.size(); ++k)
      out[k] = in[order_[k]];
  };
  permute(particles.x, p_.x);
  permute(particles.y, p_.y);
  permute(particles.volume, p_.volume);
  permute(particles.permeability, p_.permeability);
  permute(particles.dirichlet, p_.dirichlet);
  permute(particles.potential, p_.potential);
  permute(particles.region, p_.region);
  if (options_.formulation == MagnetostaticFormulation::interface) {
    const MagnetostaticCylinders& c = options_.cylinders;
    if (c.radius <= 0 || c.fluid_permeability <= 0 || c.permeability.size() != c.centers.size())
      throw std::invalid_argument("MagnetostaticSolver: the interface formulation needs the "
                                  "cylinders (radius, one permeability each, fluid permeability)");
    near_cylinders();
  }
}

void MagnetostaticSolver::near_cylinders() {
  const MagnetostaticCylinders& c = options_.cylinders;
  const double support = support_factor(options_.kernel) * options_.smoothing_length;
  const double reach2 = (c.radius + support) * (c.radius + support);
  near_.assign(p_.size(), {-1, -1, -1, -1});
  for (std::size_t i = 0; i < p_.size(); ++i) {
    int count = 0;
    for (std::size_t k = 0; k < c.centers.size(); ++k) {
      double dx = p_.x[i] - c.centers[k][0];
      dx -= options_.length * std::round(dx / options_.length);
      const double dy = p_.y[i] - c.centers[k][1];
      if (dx * dx + dy * dy >= reach2)
        continue;
      if (count == 4)
        throw std::invalid_argument("MagnetostaticSolver: a particle within a kernel support "
                                    "of more than four cylinders");
      near_[i][count++] = static_cast<std::int32_t>(k);
    }
  }
}

double MagnetostaticSolver::segment_permeability(std::size_t i, double dx, double dy) const {
  // (M6): the segment r_i + t d, t in [0, 1], d = r_j - r_i = -(dx, dy); chord of each
  // cylinder from |p + t d|^2 = a^2, p = r_i - c_k
  const MagnetostaticCylinders& c = options_.cylinders;
  const double d2 = dx * dx + dy * dy, a2 = c.radius * c.radius;
  double outside = 1.0, resistance = 0.0;
  for (const std::int32_t k : near_[i]) {
    if (k < 0)
      break;
    double px = p_.x[i] - c.centers[k][0];
    px -= options_.length * std::round(px / options_.length);
    const double py = p_.y[i] - c.centers[k][1];
    const double pd = -(px * dx + py * dy);
    const double disc = pd * pd - d2 * (px * px + py * py - a2);
    if (disc <= 0)
      continue;
    const double root = std::sqrt(disc);
    const double t1 = std::max(0.0, (-pd - root) / d2), t2 = std::min(1.0, (-pd + root) / d2);
    if (t2 <= t1)
      continue;
    outside -= t2 - t1;
    resistance += (t2 - t1) / c.permeability[k];
  }
  resistance += std::max(outside, 0.0) / c.fluid_permeability;
  return 1.0 / resistance;
}

template <typename KernelType>
void MagnetostaticSolver::assemble_and_solve(const KernelType& kernel) {
  const auto start = Clock::now();
  const std::size_t n = p_.size();
  std::vector<std::int64_t> unknown(n, -1);
  std::size_t unknowns = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!p_.dirichlet[i])
      unknown[i] = static_cast<std::int64_t>(unknowns++);
  if (unknowns == 0)
    throw std::invalid_argument("MagnetostaticSolver: no unknown particles");

  // (M1) times V_i / (mu_ref dp^4): symmetric weights w_ij of order one.
  const double mu_ref = *std::min_element(p_.permeability.begin(), p_.permeability.end());
  const double dp2 = options_.spacing * options_.spacing;
  const double scale = 1.0 / (mu_ref * dp2 * dp2);
  const double eta2 = 0.01 * kernel.h * kernel.h;
  const bool interface = options_.formulation == MagnetostaticFormulation::interface;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(unknowns * 32);
  interface_pairs_.clear();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns), guess(unknowns);
  for (std::size_t i = 0; i < n; ++i) {
    if (unknown[i] < 0)
      continue;
    const std::int64_t row = unknown[i];
    guess[row] = p_.potential[i];
    const double mu_i = p_.permeability[i], vi = p_.volume[i];
    double diagonal = 0, b = 0;
    cells_.for_each_neighbour(
        p_.x[i], p_.y[i], cells_.cell_of_particle(i), kernel.support_squared, p_.x.data(),
        p_.y.data(), i, [&](std::uint32_t j, double dx, double dy, double r2) {
          const double mu_j = p_.permeability[j];
          const double mu_ij =
              interface ? segment_permeability(i, dx, dy) : 2.0 * mu_i * mu_j / (mu_i + mu_j);
          // -2 V_i V_j mu_ij r.grad W / (r^2 + 0.01 h^2) > 0, r.grad_i W_ij = r^2 F(r)
          const double w = -2.0 * vi * p_.volume[j] * mu_ij * r2 *
                           kernel.gradient_factor(std::sqrt(r2)) / (r2 + eta2) * scale;
          diagonal += w;
          if (interface && (p_.region[i] != p_.region[j] || mu_ij != mu_i))
            interface_pairs_.push_back({static_cast<std::uint32_t>(row),
                                        static_cast<std::uint32_t>(i), j, w / mu_ij, mu_ij, dx,
                                        dy});
          if (unknown[j] >= 0)
            entries.emplace_back(row, unknown[j], -w);
          else
            b += w * p_.potential[j];
        });
    entries.emplace_back(row, row, diagonal);
    rhs[row] = b;
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> matrix(unknowns, unknowns);
  matrix.setFromTriplets(entries.begin(), entries.end());
  result_.unknowns = unknowns;
  result_.nonzeros = static_cast<std::size_t>(matrix.nonZeros());
  {
    const Eigen::SparseMatrix<double, Eigen::RowMajor> transpose = matrix.transpose();
    const double largest = matrix.coeffs().cwiseAbs().maxCoeff();
    result_.symmetry_defect = Eigen::SparseMatrix<double, Eigen::RowMajor>(matrix - transpose)
                                  .coeffs()
                                  .cwiseAbs()
                                  .maxCoeff() /
                              largest;
  }
  result_.assembly_time = seconds_since(start);

  const auto solve_start = Clock::now();
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double, Eigen::RowMajor>,
                           Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>
      cg;
  cg.setTolerance(options_.solver_tolerance);
  cg.setMaxIterations(options_.max_iterations > 0 ? options_.max_iterations
                                                  : static_cast<int>(10 * unknowns));
  cg.compute(matrix);
  auto solve_for = [&](const Eigen::VectorXd& b, const Eigen::VectorXd& start) {
    const Eigen::VectorXd x = cg.solveWithGuess(b, start);
    if (cg.info() != Eigen::Success)
      throw std::runtime_error("MagnetostaticSolver: conjugate gradients did not converge");
    result_.iterations += static_cast<int>(cg.iterations());
    for (std::size_t i = 0; i < n; ++i)
      if (unknown[i] >= 0)
        phi_[i] = x[unknown[i]];
    return x;
  };
  phi_ = p_.potential;
  result_.iterations = 0;
  Eigen::VectorXd solution = solve_for(rhs, guess);
  Eigen::VectorXd corrected = rhs;
  if (interface)
    interface_defect_correction(
        [&](const std::vector<double>& correction) {
          corrected = rhs + Eigen::Map<const Eigen::VectorXd>(correction.data(), unknowns);
          solution = solve_for(corrected, solution);
        },
        unknowns);
  const double rhs_norm = corrected.norm();
  result_.residual = (corrected - matrix * solution).norm() / (rhs_norm > 0 ? rhs_norm : 1.0);
  result_.solve_time = seconds_since(solve_start);
}

void MagnetostaticSolver::interface_defect_correction(
    const std::function<void(const std::vector<double>&)>& solve_with, std::size_t unknowns) {
  // (M8): x = the fit coefficients (M7) used in C_ij; G(x) = the fit of the potential solved
  // with those C_ij. Fixed point by Anderson mixing; on exit harmonic_ fits the final potential.
  fit_interior_harmonics();
  auto pack = [this] {
    std::vector<double> v;
    for (const HarmonicFit& fit : harmonic_) {
      v.insert(v.end(), fit.cosine.begin(), fit.cosine.end());
      v.insert(v.end(), fit.sine.begin(), fit.sine.end());
    }
    return v;
  };
  auto unpack = [this](const std::vector<double>& v) {
    std::size_t at = 0;
    for (HarmonicFit& fit : harmonic_) {
      for (double& c : fit.cosine)
        c = v[at++];
      for (double& c : fit.sine)
        c = v[at++];
    }
  };
  AndersonMixing mixing(5);
  std::vector<double> x = pack();
  std::vector<double> correction(unknowns), pair_terms(interface_pairs_.size());
  int pass = 0;
  double change = 0;
  for (pass = 1; pass <= options_.interface_max_corrections; ++pass) {
    unpack(x);
    const std::int64_t pairs = static_cast<std::int64_t>(interface_pairs_.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t q = 0; q < pairs; ++q)
      pair_terms[q] = interface_pairs_[q].weight * interface_flux_correction(interface_pairs_[q]);
    std::fill(correction.begin(), correction.end(), 0.0);
    for (std::size_t q = 0; q < interface_pairs_.size(); ++q)
      correction[interface_pairs_[q].row] += pair_terms[q];
    solve_with(correction);
    fit_interior_harmonics();
    const std::vector<double> g = pack();
    std::vector<double> f(g.size());
    for (std::size_t q = 0; q < g.size(); ++q)
      f[q] = g[q] - x[q];
    double largest = 0; // over the modes m >= 1
    change = 0;
    std::size_t at = 0;
    for (const HarmonicFit& fit : harmonic_)
      for (int part = 0; part < 2; ++part)
        for (std::size_t m = 0; m < fit.cosine.size(); ++m, ++at)
          if (m > 0) {
            largest = std::max(largest, std::abs(g[at]));
            change = std::max(change, std::abs(f[at]));
          }
    change /= largest > 0 ? largest : 1.0;
    if (change < options_.interface_tolerance)
      break;
    x = mixing.next(g, f);
  }
  if (pass > options_.interface_max_corrections)
    throw std::runtime_error("MagnetostaticSolver: the interface flux correction (M8) did not "
                             "converge");
  result_.interface_corrections = pass;
  result_.interface_change = change;
}

template <typename KernelType> void MagnetostaticSolver::particle_fields(const KernelType& kernel) {
  const auto start = Clock::now();
  const std::size_t n = p_.size();
  hx_.assign(n, 0.0);
  hy_.assign(n, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    // (M2) over neighbours of the same region
    double gx = 0, gy = 0, lxx = 0, lxy = 0, lyy = 0;
    const std::int32_t region = p_.region[i];
    const double phi_i = phi_[i];
    cells_.for_each_neighbour(
        p_.x[i], p_.y[i], cells_.cell_of_particle(i), kernel.support_squared, p_.x.data(),
        p_.y.data(), i, [&](std::uint32_t j, double dx, double dy, double r2) {
          if (p_.region[j] != region)
            return;
          const double vf = p_.volume[j] * kernel.gradient_factor(std::sqrt(r2));
          gx += vf * (phi_[j] - phi_i) * dx;
          gy += vf * (phi_[j] - phi_i) * dy;
          lxx -= vf * dx * dx;
          lxy -= vf * dx * dy;
          lyy -= vf * dy * dy;
        });
    const double det = lxx * lyy - lxy * lxy;
    if (std::abs(det) > 1e-6 * (lxx * lxx + lyy * lyy) && det != 0.0) {
      hx_[i] = (lyy * gx - lxy * gy) / det;
      hy_[i] = (lxx * gy - lxy * gx) / det;
    } else if (lxx != 0.0 && lyy != 0.0) { // degenerate stencil: diagonal correction only
      hx_[i] = gx / lxx;
      hy_[i] = gy / lyy;
    }
  }
  result_.gradient_time = seconds_since(start);
}

const MagnetostaticSolution& MagnetostaticSolver::solve() {
  with_kernel(options_.kernel, options_.smoothing_length, [this](const auto& kernel) {
    assemble_and_solve(kernel);
    particle_fields(kernel);
    return 0;
  });
  if (options_.formulation == MagnetostaticFormulation::interface) {
    interior_harmonic_fields();
    near_surface_fluid_fields();
  }
  const std::size_t n = p_.size();
  result_.phi.resize(n);
  result_.hx.resize(n);
  result_.hy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    result_.phi[order_[k]] = phi_[k];
    result_.hx[order_[k]] = hx_[k];
    result_.hy[order_[k]] = hy_[k];
  }
  return result_;
}

void MagnetostaticSolver::harmonic_gradient(const HarmonicFit& fit, std::complex<double> z,
                                            double radius, double& hx, double& hy) {
  // f'(z) = sum_m m (c_m - i s_m) z^(m-1) / a by Horner's rule
  std::complex<double> derivative = 0.0;
  for (std::size_t m = fit.cosine.size() - 1; m >= 1; --m)
    derivative =
        derivative * z + static_cast<double>(m) * std::complex<double>(fit.cosine[m], -fit.sine[m]);
  derivative /= radius;
  hx = derivative.real();
  hy = -derivative.imag();
}

std::complex<double> MagnetostaticSolver::harmonic_value(const HarmonicFit& fit,
                                                         std::complex<double> z) {
  std::complex<double> value = 0.0;
  for (std::size_t m = fit.cosine.size(); m-- > 0;)
    value = value * z + std::complex<double>(fit.cosine[m], m > 0 ? -fit.sine[m] : 0.0);
  return value;
}

std::complex<double> MagnetostaticSolver::unit_offset(std::size_t k, double x, double y) const {
  const MagnetostaticCylinders& c = options_.cylinders;
  double dx = x - c.centers[k][0];
  dx -= options_.length * std::round(dx / options_.length);
  return {dx / c.radius, (y - c.centers[k][1]) / c.radius};
}

double MagnetostaticSolver::interior_potential(std::size_t k, double x, double y) const {
  return harmonic_value(harmonic_[k], unit_offset(k, x, y)).real();
}

double MagnetostaticSolver::exterior_potential(std::size_t k, double x, double y) const {
  // (M8): mode by mode, H_t and mu H_n continuous on r = a (M5)
  const MagnetostaticCylinders& c = options_.cylinders;
  const double beta = c.permeability[k] / c.fluid_permeability;
  const std::complex<double> z = unit_offset(k, x, y);
  const double c0 = harmonic_[k].cosine[0];
  const double growing = harmonic_value(harmonic_[k], z).real() - c0;
  const double decaying = harmonic_value(harmonic_[k], 1.0 / std::conj(z)).real() - c0;
  return c0 + 0.5 * (1.0 + beta) * growing + 0.5 * (1.0 - beta) * decaying;
}

double MagnetostaticSolver::interface_flux_correction(const InterfacePair& pair) const {
  const std::size_t i = pair.i, j = pair.j;
  const double dx = pair.dx, dy = pair.dy;
  // C_ij of (M8); k: the cylinder whose exterior expansion gives the fluid potential
  const std::int32_t ri = p_.region[i], rj = p_.region[j];
  std::int32_t k = ri > 0 ? ri - 1 : rj - 1;
  if (ri == 0 && rj == 0) { // both in the fluid: the cylinder of the longest chord
    const MagnetostaticCylinders& c = options_.cylinders;
    const double d2 = dx * dx + dy * dy, a2 = c.radius * c.radius;
    double longest = 0;
    for (const std::int32_t m : near_[i]) {
      if (m < 0)
        break;
      const std::complex<double> pz = unit_offset(m, p_.x[i], p_.y[i]) * c.radius;
      const double pd = -(pz.real() * dx + pz.imag() * dy);
      const double disc = pd * pd - d2 * (std::norm(pz) - a2);
      if (disc > 0 && disc > longest) {
        longest = disc;
        k = m;
      }
    }
    if (k < 0)
      return 0.0;
  }
  const double xj = p_.x[i] - dx, yj = p_.y[i] - dy;
  auto potential = [&](std::int32_t region, double x, double y) {
    return region > 0 ? interior_potential(region - 1, x, y) : exterior_potential(k, x, y);
  };
  const double at_i = potential(ri, p_.x[i], p_.y[i]);
  const double continued = potential(ri, xj, yj); // i's side continued to r_j
  return p_.permeability[i] * (continued - at_i) -
         pair.permeability * (potential(rj, xj, yj) - at_i);
}

void MagnetostaticSolver::fit_interior_harmonics() {
  // (M7) by least squares over the particles inside each circle: normal equations, their
  // Cholesky factor formed once (the particles do not move during a solve; the powers z^m
  // on the disc are nearly orthogonal, so the Gram matrix is well conditioned).
  const MagnetostaticCylinders& c = options_.cylinders;
  if (fits_.empty()) {
    fits_.resize(c.centers.size());
    for (std::size_t k = 0; k < c.centers.size(); ++k) {
      FitSystem& system = fits_[k];
      std::vector<std::complex<double>> z;
      for (std::size_t i = 0; i < p_.size(); ++i) {
        const std::complex<double> zi = unit_offset(k, p_.x[i], p_.y[i]);
        if (std::norm(zi) < 1.0 && !p_.dirichlet[i]) {
          system.inside.push_back(i);
          z.push_back(zi);
        }
      }
      const std::size_t count = system.inside.size();
      system.modes = std::min(static_cast<int>(std::lround(c.radius / options_.spacing)),
                              static_cast<int>(count - 1) / 4);
      if (count < 5 || system.modes < 1)
        throw std::invalid_argument("MagnetostaticSolver: too few particles in a cylinder for "
                                    "the interface formulation");
      const std::size_t columns = 2 * system.modes + 1;
      system.design.assign(count * columns, 0.0);
      for (std::size_t q = 0; q < count; ++q) {
        std::complex<double> power = 1.0;
        system.design[q * columns] = 1.0;
        for (int m = 1; m <= system.modes; ++m) {
          power *= z[q];
          system.design[q * columns + 2 * m - 1] = power.real();
          system.design[q * columns + 2 * m] = power.imag();
        }
      }
      system.gram.assign(columns * columns, 0.0);
      for (std::size_t q = 0; q < count; ++q)
        for (std::size_t r = 0; r < columns; ++r)
          for (std::size_t s = 0; s <= r; ++s)
            system.gram[r * columns + s] +=
                system.design[q * columns + r] * system.design[q * columns + s];
      if (!cholesky_factor(system.gram, columns))
        throw std::runtime_error("MagnetostaticSolver: singular harmonic fit (M7)");
    }
  }
  harmonic_.assign(c.centers.size(), {});
  for (std::size_t k = 0; k < c.centers.size(); ++k) {
    const FitSystem& system = fits_[k];
    const std::size_t columns = 2 * system.modes + 1;
    std::vector<double> coefficients(columns, 0.0);
    for (std::size_t q = 0; q < system.inside.size(); ++q) {
      const double value = phi_[system.inside[q]];
      for (std::size_t r = 0; r < columns; ++r)
        coefficients[r] += system.design[q * columns + r] * value;
    }
    cholesky_solve(system.gram, columns, coefficients);
    HarmonicFit& fit = harmonic_[k];
    fit.cosine.assign(system.modes + 1, 0.0);
    fit.sine.assign(system.modes + 1, 0.0);
    fit.cosine[0] = coefficients[0];
    for (int m = 1; m <= system.modes; ++m) {
      fit.cosine[m] = coefficients[2 * m - 1];
      fit.sine[m] = coefficients[2 * m];
    }
  }
}

void MagnetostaticSolver::interior_harmonic_fields() {
  // H = grad phi_in of the fits (M7) at each cylinder's particles
  for (std::size_t k = 0; k < harmonic_.size(); ++k)
    for (const std::size_t i : fits_[k].inside)
      harmonic_gradient(harmonic_[k], unit_offset(k, p_.x[i], p_.y[i]), options_.cylinders.radius,
                        hx_[i], hy_[i]);
}

void MagnetostaticSolver::near_surface_fluid_fields() {
  // Fluid particles within one spacing of two cylinder surfaces (a gap of about dp: their
  // same-region stencil (M2) is a single row): H_out of (M5) from the fit (M7) of the nearest
  // cylinder at the radial projection onto r = a.
  const MagnetostaticCylinders& c = options_.cylinders;
  const double band = options_.spacing;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.region[i] != 0 || p_.dirichlet[i] || near_[i][0] < 0)
      continue;
    double best = std::numeric_limits<double>::infinity(), second = best;
    std::int32_t nearest = -1;
    double nx = 0, ny = 0;
    for (const std::int32_t k : near_[i]) {
      if (k < 0)
        break;
      double dx = p_.x[i] - c.centers[k][0];
      dx -= options_.length * std::round(dx / options_.length);
      const double dy = p_.y[i] - c.centers[k][1];
      const double r = std::hypot(dx, dy);
      if (r - c.radius < best) {
        second = best;
        best = r - c.radius;
        nearest = k;
        nx = dx / r;
        ny = dy / r;
      } else
        second = std::min(second, r - c.radius);
    }
    if (nearest < 0 || best >= band || second >= band)
      continue;
    double hx = 0, hy = 0;
    harmonic_gradient(harmonic_[nearest], {nx, ny}, c.radius, hx, hy);
    const double beta = c.permeability[nearest] / c.fluid_permeability;
    const double ht = -hx * ny + hy * nx, hn = beta * (hx * nx + hy * ny);
    hx_[i] = hn * nx - ht * ny;
    hy_[i] = hn * ny + ht * nx;
  }
}

template <typename KernelType>
bool MagnetostaticSolver::fit_field(const KernelType& kernel, double x, double y,
                                    std::int32_t region, double& hx, double& hy) const {
  // (M4): minimise sum_j w_j (H_j - c - g . d_j)^2, d_j = (r_j - r) / h, w_j = V_j W(|r_j - r|)
  x -= options_.length * std::floor(x / options_.length);
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  Eigen::Vector3d bx = Eigen::Vector3d::Zero(), by = Eigen::Vector3d::Zero();
  const double inv_h = 1.0 / kernel.h;
  cells_.for_each_neighbour(x, y, cells_.cell_of(x, y), kernel.support_squared, p_.x.data(),
                            p_.y.data(), no_particle,
                            [&](std::uint32_t j, double dx, double dy, double r2) {
                              if (p_.region[j] != region || p_.dirichlet[j])
                                return;
                              const double w = p_.volume[j] * kernel.value(std::sqrt(r2));
                              const Eigen::Vector3d basis(1.0, -dx * inv_h, -dy * inv_h);
                              moment += w * basis * basis.transpose();
                              bx += w * hx_[j] * basis;
                              by += w * hy_[j] * basis;
                            });
  const double shepard = moment(0, 0);
  if (shepard <= 0.0)
    return false;
  const double det = moment.determinant();
  if (det > 1e-8 * shepard * shepard * shepard) {
    const Eigen::Matrix3d inverse = moment.inverse();
    hx = inverse.row(0).dot(bx);
    hy = inverse.row(0).dot(by);
  } else {
    hx = bx[0] / shepard;
    hy = by[0] / shepard;
  }
  return true;
}

bool MagnetostaticSolver::fluid_field_at(double x, double y, double& hx, double& hy) const {
  return field_at(x, y, 0, hx, hy);
}

bool MagnetostaticSolver::field_at(double x, double y, std::int32_t region, double& hx,
                                   double& hy) const {
  if (hx_.empty())
    throw std::logic_error("MagnetostaticSolver: field_at before solve");
  return with_kernel(options_.kernel, options_.smoothing_length,
                     [&](const auto& kernel) { return fit_field(kernel, x, y, region, hx, hy); });
}

std::vector<CylinderMaxwellLoad> MagnetostaticSolver::cylinder_loads(
    const std::vector<std::array<double, 2>>& centers, double radius, double mu0,
    const std::vector<double>& relative_permeability, double wall_bottom, double wall_top,
    int ring_points, double ring_offset) const {
  if (ring_points < 8)
    throw std::invalid_argument("MagnetostaticSolver: fewer than 8 ring points");
  std::vector<CylinderMaxwellLoad> loads(centers.size());
  const double length = options_.length;
  if (relative_permeability.size() != centers.size())
    throw std::invalid_argument("MagnetostaticSolver: one permeability per cylinder needed");
  if (options_.formulation == MagnetostaticFormulation::interface) {
    if (harmonic_.size() != centers.size())
      throw std::logic_error("MagnetostaticSolver: interface loads need solve() on the same "
                             "cylinders");
    for (std::size_t k = 0; k < centers.size(); ++k)
      loads[k] = harmonic_surface_load(k, relative_permeability[k], mu0, ring_points);
    return loads;
  }
  const double support = support_factor(options_.kernel) * options_.smoothing_length;
  const double offset = ring_offset > 0 ? ring_offset : 2.0 * support;
  for (std::size_t k = 0; k < centers.size(); ++k) {
    const double cx = centers[k][0], cy = centers[k][1];
    // delta of (M3): twice the kernel support, at most half the gap to the nearest surface
    double gap = std::min(cy - radius - wall_bottom, wall_top - cy - radius);
    for (std::size_t m = 0; m < centers.size(); ++m) {
      if (m == k)
        continue;
      double dx = centers[m][0] - cx;
      dx = nearest_image(dx, length);
      const double dy = centers[m][1] - cy;
      gap = std::min(gap, std::sqrt(dx * dx + dy * dy) - 2.0 * radius);
    }
    if (gap <= 0)
      throw std::invalid_argument("MagnetostaticSolver: overlapping cylinders or walls");
    if (0.5 * gap < support) { // no clean fluid ring fits: (M5)
      loads[k] =
          surface_load_from_interior(k, cx, cy, radius, relative_permeability[k], mu0, ring_points);
      continue;
    }
    const double ring = radius + std::min(offset, 0.5 * gap);
    const double ds = 2.0 * M_PI * ring / ring_points;
    CylinderMaxwellLoad& load = loads[k];
    load.ring_radius = ring;
    for (int q = 0; q < ring_points; ++q) {
      const double theta = 2.0 * M_PI * q / ring_points;
      const double nx = std::cos(theta), ny = std::sin(theta);
      double hx = 0, hy = 0;
      if (!fluid_field_at(cx + ring * nx, cy + ring * ny, hx, hy))
        throw std::runtime_error("MagnetostaticSolver: a Maxwell-stress point has no fluid "
                                 "particle within the kernel support (resolution too coarse)");
      const double hn = hx * nx + hy * ny, h2 = hx * hx + hy * hy;
      const double tx = mu0 * (hx * hn - 0.5 * h2 * nx); // T n
      const double ty = mu0 * (hy * hn - 0.5 * h2 * ny);
      load.force_x += tx * ds;
      load.force_y += ty * ds;
      load.torque += ring * (nx * ty - ny * tx) * ds;
    }
  }
  return loads;
}

CylinderMaxwellLoad MagnetostaticSolver::surface_load_from_interior(std::size_t k, double cx,
                                                                    double cy, double radius,
                                                                    double beta, double mu0,
                                                                    int ring_points) const {
  // (M5): exterior field on |r - c| = a from the interior MLS fit (cylinder k's particles)
  CylinderMaxwellLoad load;
  load.ring_radius = radius;
  load.from_interior = true;
  const double ds = 2.0 * M_PI * radius / ring_points;
  for (int q = 0; q < ring_points; ++q) {
    const double theta = 2.0 * M_PI * q / ring_points;
    const double nx = std::cos(theta), ny = std::sin(theta);
    double hx = 0, hy = 0;
    const bool ok =
        with_kernel(options_.kernel, options_.smoothing_length, [&](const auto& kernel) {
          return fit_field(kernel, cx + radius * nx, cy + radius * ny,
                           static_cast<std::int32_t>(k + 1), hx, hy);
        });
    if (!ok)
      throw std::runtime_error("MagnetostaticSolver: a surface point has no particle of its "
                               "cylinder within the kernel support");
    add_surface_stress(load, nx, ny, hx, hy, beta, mu0, radius, ds);
  }
  return load;
}

CylinderMaxwellLoad MagnetostaticSolver::harmonic_surface_load(std::size_t k, double beta,
                                                               double mu0, int ring_points) const {
  // (M7): H_in on r = a from the harmonic fit, exterior field by (M5)
  const HarmonicFit& fit = harmonic_.at(k);
  const int modes = static_cast<int>(fit.cosine.size()) - 1;
  const int points = std::max(ring_points, 8 * modes);
  const double radius = options_.cylinders.radius;
  CylinderMaxwellLoad load;
  load.ring_radius = radius;
  load.from_interior = true;
  load.harmonic_modes = modes;
  const double ds = 2.0 * M_PI * radius / points;
  for (int q = 0; q < points; ++q) {
    const double theta = 2.0 * M_PI * q / points;
    const double nx = std::cos(theta), ny = std::sin(theta);
    double hx = 0, hy = 0;
    harmonic_gradient(fit, {nx, ny}, radius, hx, hy);
    add_surface_stress(load, nx, ny, hx, hy, beta, mu0, radius, ds);
  }
  return load;
}

} // namespace magchain::sph
