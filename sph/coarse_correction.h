// Two-level preconditioning of the particles' linear systems (the projection's pressure
// Poisson equation and the implicit viscous step): a coarse-space correction on geometric
// aggregates added to the Jacobi preconditioner,
//   z = D^-1 r + P A_c^-1 P^T r,   A_c = sym(P^T A P),
// P piecewise constant on the aggregates (Nicolaides 1987, SIAM J. Numer. Anal. 24; the
// additive two-level Schwarz method of Toselli & Widlund 2005, ch. 3). The aggregates are the
// cells of a fixed grid over the periodic channel, about 4 particle spacings wide (the
// callers' aggregate_spacings_): an unknown belongs to the cell that holds its particle. Jacobi
// removes the residual's rough part; the long-wavelength part, which Jacobi reduces by (h/lambda)^2
// per iteration and which fixes the iteration count of a diffusion system with dt nu / h^2 >> 1
// (viscous) or of a Poisson equation (pressure), is solved on the coarse grid. Since the grid
// is fixed, A_c has the same pattern at every step: its sparse Cholesky factor (Eigen's
// SimplicialLDLT) is analysed once and refactored per step. A_c is the symmetric part of the
// Galerkin matrix (the viscous operator is not symmetric beside boundaries), plus 1e-8 of its
// mean diagonal, so that a singular operator (the incompressible pressure: constants) still
// factors; the callers keep their iterates mean-free where that matters.
#pragma once

#include "particle_system.h"

#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace magchain::sph {

class CoarseCorrection {
public:
  CoarseCorrection();
  ~CoarseCorrection();
  CoarseCorrection(CoarseCorrection&&) noexcept;
  CoarseCorrection& operator=(CoarseCorrection&&) noexcept;

  /// The grid: x in [0, length) periodic, y in [y_min, y_max], cells of side about `side`;
  /// `range`: the largest distance between the particles of two unknowns that A couples.
  void set_grid(double length, double y_min, double y_max, double side, double range);
  /// The same over the channel that the particles fill (every particle: the walls bound it
  /// and do not move in y, so a resumed run gets the same grid), cells of `spacings` particle
  /// spacings (the fluid's).
  void set_grid(const ParticleArrays& p, double length, double spacings, double range);
  bool has_grid() const { return columns_ > 0; }
  /// Unknown k's aggregate is the cell of (x, y); an unassigned unknown is left out of P.
  void resize(std::size_t unknowns) { aggregate_.assign(unknowns, -1); }
  void assign(std::size_t k, double x, double y);
  /// A_c = P^T A P from the rows of A: rows(k, emit) calls emit(column, value) for each
  /// entry of row k (columns are unknowns), in parallel over k.
  template <typename Rows> void build(const Rows& rows);
  /// z += P A_c^-1 P^T r for each of `components` interleaved components (r[k * components + c]).
  void add_correction(const double* r, double* z, int components) const;
  std::size_t coarse_size() const { return static_cast<std::size_t>(columns_) * rows_; }

private:
  int reach_ = 1, slots_ = 9; // the stencil: cells within +-reach_, (2 reach_ + 1)^2 of them
  int slot(std::int32_t from, std::int32_t to) const; // -1: beyond the stencil
  void factor();                                      // A_c from stencil_, refactored

  int columns_ = 0, rows_ = 0; // the grid's cells in x and y
  double cell_x_ = 0, cell_y_ = 0, y_min_ = 0;
  std::vector<std::int32_t> aggregate_; // per unknown, -1: none
  std::vector<double> stencil_;         // per thread: coarse row x slots_
  struct Factor;                        // A_c and its factor (Eigen, kept out of this header)
  std::unique_ptr<Factor> factor_;
};

inline int CoarseCorrection::slot(std::int32_t from, std::int32_t to) const {
  int dx = to % columns_ - from % columns_;
  if (dx > columns_ / 2)
    dx -= columns_;
  else if (dx < -columns_ / 2)
    dx += columns_;
  const int dy = to / columns_ - from / columns_;
  if (dx < -reach_ || dx > reach_ || dy < -reach_ || dy > reach_)
    return -1;
  return (dy + reach_) * (2 * reach_ + 1) + dx + reach_;
}

template <typename Rows> void CoarseCorrection::build(const Rows& rows) {
  const std::size_t coarse = coarse_size(), unknowns = aggregate_.size();
  const int threads = unknowns >= 4096 ? omp_get_max_threads() : 1;
  stencil_.assign(coarse * slots_ * threads, 0.0);
#pragma omp parallel num_threads(threads)
  {
    double* mine = &stencil_[coarse * slots_ * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < unknowns; ++k) {
      const std::int32_t from = aggregate_[k];
      if (from < 0)
        continue;
      double* row = mine + static_cast<std::size_t>(from) * slots_;
      rows(k, [&](std::size_t column, double value) {
        const std::int32_t to = aggregate_[column];
        const int s = to < 0 ? -1 : slot(from, to);
        if (s >= 0)
          row[s] += value;
      });
    }
  }
  for (int t = 1; t < threads; ++t)
    for (std::size_t e = 0; e < coarse * slots_; ++e)
      stencil_[e] += stencil_[coarse * slots_ * t + e];
  factor();
}

} // namespace magchain::sph
