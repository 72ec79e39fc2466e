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
  const Eigen::VectorXd solution = cg.solveWithGuess(rhs, guess);
  if (cg.info() != Eigen::Success)
    throw std::runtime_error("MagnetostaticSolver: conjugate gradients did not converge");
  result_.iterations = static_cast<int>(cg.iterations());
  const double rhs_norm = rhs.norm();
  result_.residual = (rhs - matrix * solution).norm() / (rhs_norm > 0 ? rhs_norm : 1.0);
  phi_ = p_.potential;
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0)
      phi_[i] = solution[unknown[i]];
  result_.solve_time = seconds_since(solve_start);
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
    interior_harmonic_fits();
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

void MagnetostaticSolver::interior_harmonic_fits() {
  // (M7) by least squares over the particles inside each circle; H = grad phi_in there.
  // phi_in = Re f(z), f = sum_m (c_m - i s_m) z^m, z = (r - c) / a: H = (Re f', -Im f').
  const MagnetostaticCylinders& c = options_.cylinders;
  harmonic_.assign(c.centers.size(), {});
  for (std::size_t k = 0; k < c.centers.size(); ++k) {
    std::vector<std::size_t> inside;
    std::vector<std::complex<double>> z;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      double dx = p_.x[i] - c.centers[k][0];
      dx -= options_.length * std::round(dx / options_.length);
      const std::complex<double> zi(dx / c.radius, (p_.y[i] - c.centers[k][1]) / c.radius);
      if (std::norm(zi) < 1.0 && !p_.dirichlet[i]) {
        inside.push_back(i);
        z.push_back(zi);
      }
    }
    const int modes = std::min(static_cast<int>(std::lround(c.radius / options_.spacing)),
                               static_cast<int>(inside.size() - 1) / 4);
    if (modes < 1)
      throw std::invalid_argument("MagnetostaticSolver: too few particles in a cylinder for "
                                  "the interface formulation");
    Eigen::MatrixXd design(inside.size(), 2 * modes + 1);
    Eigen::VectorXd values(inside.size());
    for (std::size_t q = 0; q < inside.size(); ++q) {
      std::complex<double> power = 1.0;
      design(q, 0) = 1.0;
      for (int m = 1; m <= modes; ++m) {
        power *= z[q];
        design(q, 2 * m - 1) = power.real();
        design(q, 2 * m) = power.imag();
      }
      values[q] = phi_[inside[q]];
    }
    const Eigen::VectorXd coefficients = design.colPivHouseholderQr().solve(values);
    HarmonicFit& fit = harmonic_[k];
    fit.cosine.assign(modes + 1, 0.0);
    fit.sine.assign(modes + 1, 0.0);
    fit.cosine[0] = coefficients[0];
    for (int m = 1; m <= modes; ++m) {
      fit.cosine[m] = coefficients[2 * m - 1];
      fit.sine[m] = coefficients[2 * m];
    }
    for (std::size_t q = 0; q < inside.size(); ++q)
      harmonic_gradient(fit, z[q], c.radius, hx_[inside[q]], hy_[inside[q]]);
  }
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
