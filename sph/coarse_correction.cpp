// The coarse-space correction of the particles' linear systems (coarse_correction.h).
#include "coarse_correction.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace magchain::sph {

struct CoarseCorrection::Factor {
  Eigen::SparseMatrix<double> matrix;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  mutable Eigen::MatrixXd partial, rhs, solution; // per-thread P^T r, P^T r, A_c^-1 P^T r
};

CoarseCorrection::CoarseCorrection() : factor_(std::make_unique<Factor>()) {}
CoarseCorrection::~CoarseCorrection() = default;
CoarseCorrection::CoarseCorrection(CoarseCorrection&&) noexcept = default;
CoarseCorrection& CoarseCorrection::operator=(CoarseCorrection&&) noexcept = default;

void CoarseCorrection::set_grid(double length, double y_min, double y_max, double side,
                                double range) {
  if (!(length > 0) || !(y_max > y_min) || !(side > 0) || !(range >= 0))
    throw std::invalid_argument("CoarseCorrection: the grid needs a positive extent and side");
  rows_ = std::max(1, static_cast<int>(std::ceil((y_max - y_min) / side)));
  cell_y_ = (y_max - y_min) / rows_;
  columns_ = std::max(1, static_cast<int>(std::lround(length / side)));
  cell_x_ = length / columns_;
  // the stencil reaches every coupled cell; at least 2 reach + 1 columns, so that its
  // periodic images are distinct cells
  reach_ = std::max(1, static_cast<int>(std::ceil(range / std::min(cell_x_, cell_y_))));
  if (columns_ < 2 * reach_ + 1) {
    columns_ = 2 * reach_ + 1;
    cell_x_ = length / columns_;
  }
  slots_ = (2 * reach_ + 1) * (2 * reach_ + 1);
  y_min_ = y_min;
  factor_->analysed = false;
}

void CoarseCorrection::set_grid(const ParticleArrays& p, double length, double spacings,
                                double range) {
  double y_min = 1e300, y_max = -1e300, spacing = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    y_min = std::min(y_min, p.y[i]);
    y_max = std::max(y_max, p.y[i]);
    if (p.is_fluid(i))
      spacing = std::sqrt(p.current_volume[i]);
  }
  set_grid(length, y_min, y_max, spacings * spacing, range);
}

void CoarseCorrection::assign(std::size_t k, double x, double y) {
  int column = static_cast<int>(std::floor(x / cell_x_)) % columns_;
  if (column < 0)
    column += columns_;
  const int row = std::clamp(static_cast<int>(std::floor((y - y_min_) / cell_y_)), 0, rows_ - 1);
  aggregate_[k] = row * columns_ + column;
}

void CoarseCorrection::factor() {
  // A_c(I, J) = (S(I, J) + S(J, I)) / 2 on the stencil's fixed pattern; an empty aggregate
  // (a cell inside a body) gets the identity row.
  const std::int32_t coarse = static_cast<std::int32_t>(coarse_size());
  double diagonal_sum = 0;
  int filled = 0;
  const int center = reach_ * (2 * reach_ + 1) + reach_;
  for (std::int32_t a = 0; a < coarse; ++a)
    if (stencil_[static_cast<std::size_t>(a) * slots_ + center] > 0) {
      diagonal_sum += stencil_[static_cast<std::size_t>(a) * slots_ + center];
      ++filled;
    }
  const double shift = filled > 0 ? 1e-8 * diagonal_sum / filled : 0.0;
  auto entry = [&](std::int32_t a, std::int32_t b) {
    const double own = stencil_[static_cast<std::size_t>(a) * slots_ + center];
    return b == a ? (own > 0 ? own + shift : 1.0)
                  : 0.5 * (stencil_[static_cast<std::size_t>(a) * slots_ + slot(a, b)] +
                           stencil_[static_cast<std::size_t>(b) * slots_ + slot(b, a)]);
  };
  Factor& f = *factor_;
  if (!f.analysed) {
    // the pattern (lower triangle: the stencil's cells b >= a of each column a), once
    std::vector<Eigen::Triplet<double>> pattern;
    for (std::int32_t a = 0; a < coarse; ++a) {
      const int column = a % columns_, row = a / columns_;
      for (int dy = -reach_; dy <= reach_; ++dy)
        for (int dx = -reach_; dx <= reach_ && row + dy >= 0 && row + dy < rows_; ++dx) {
          const std::int32_t b = (row + dy) * columns_ + (column + dx + columns_) % columns_;
          if (b >= a)
            pattern.emplace_back(b, a, 1.0);
        }
    }
    f.matrix.resize(coarse, coarse);
    f.matrix.setFromTriplets(pattern.begin(), pattern.end());
    f.ldlt.analyzePattern(f.matrix);
    f.analysed = true;
  }
  // the values in place: no allocation per step
  for (std::int32_t a = 0; a < coarse; ++a)
    for (Eigen::SparseMatrix<double>::InnerIterator it(f.matrix, a); it; ++it)
      it.valueRef() = entry(a, static_cast<std::int32_t>(it.row()));
  f.ldlt.factorize(f.matrix);
  if (f.ldlt.info() != Eigen::Success)
    throw std::runtime_error("CoarseCorrection: the coarse matrix did not factor");
}

void CoarseCorrection::add_correction(const double* r, double* z, int components) const {
  const Factor& f = *factor_;
  const Eigen::Index coarse = static_cast<Eigen::Index>(coarse_size());
  const std::size_t unknowns = aggregate_.size();
  const int threads = unknowns >= 4096 ? omp_get_max_threads() : 1;
  if (f.partial.rows() != coarse || f.partial.cols() != components * threads)
    f.partial.resize(coarse, components * threads);
  if (f.rhs.rows() != coarse || f.rhs.cols() != components) {
    f.rhs.resize(coarse, components);
    f.solution.resize(coarse, components);
  }
  // P^T r (per-thread sums, then added), A_c^-1 one component per thread, z += P x
#pragma omp parallel num_threads(threads)
  {
    const int thread = omp_get_thread_num();
    f.partial.middleCols(thread * components, components).setZero();
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < unknowns; ++k)
      if (aggregate_[k] >= 0)
        for (int c = 0; c < components; ++c)
          f.partial(aggregate_[k], thread * components + c) += r[k * components + c];
#pragma omp for schedule(static)
    for (Eigen::Index a = 0; a < coarse; ++a)
      for (int c = 0; c < components; ++c) {
        double sum = 0;
        for (int t = 0; t < threads; ++t)
          sum += f.partial(a, t * components + c);
        f.rhs(a, c) = sum;
      }
#pragma omp for schedule(static)
    for (int c = 0; c < components; ++c)
      f.solution.col(c) = f.ldlt.solve(f.rhs.col(c));
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < unknowns; ++k)
      if (aggregate_[k] >= 0)
        for (int c = 0; c < components; ++c)
          z[k * components + c] += f.solution(aggregate_[k], c);
  }
}

} // namespace magchain::sph
