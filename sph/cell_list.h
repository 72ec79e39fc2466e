// Cell-linked list for the neighbour search, periodic in x on [0, L), bounded in y.
// build() computes a counting-sort order by cell; after the particle arrays have
// been permuted into that order, each cell's particles are one contiguous range and
// for_each_neighbour() visits every particle within the kernel support.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace magchain::sph {

class CellList {
public:
  /// Consecutive cells first_cell..last_cell of one row of the 3 x 3 neighbourhood
  /// (their particles are one contiguous range), seen through the periodic shift.
  struct NeighbourSpan {
    std::uint32_t first_cell, last_cell;
    double shift_x; // subtract from our x to meet the span's particles (periodic image)
  };
  /// Cells are support / subdivisions wide; the neighbourhood is (2 subdivisions + 1)^2
  /// cells (finer cells: fewer candidate pairs beyond the support).
  static constexpr int subdivisions = 2;
  static constexpr int max_spans = 2 * (2 * subdivisions + 1); // rows x (split at the seam)

  /// Cells at least support/subdivisions wide; y cells cover [y_min, y_max] (outside is clamped).
  void setup(double length, double y_min, double y_max, double support);

  /// Fills `order` (new index -> old index) sorting particles by cell; afterwards
  /// cell ranges refer to the permuted arrays. Returns the number of particles whose
  /// y lies outside [y_min, y_max] (they were clamped into the edge cells).
  std::size_t build(const std::vector<double>& x, const std::vector<double>& y,
                    std::vector<std::uint32_t>& order);

  std::uint32_t cell_of(double x, double y) const {
    long cx = static_cast<long>(std::floor(x * inverse_cell_width_x_));
    cx = ((cx % cells_x_) + cells_x_) % cells_x_;
    long cy = static_cast<long>(std::floor((y - y_min_) * inverse_cell_width_y_));
    cy = cy < 0 ? 0 : (cy >= cells_y_ ? cells_y_ - 1 : cy);
    return static_cast<std::uint32_t>(cy * cells_x_ + cx);
  }
  std::uint32_t cell_of_particle(std::size_t i) const { return particle_cell_[i]; }
  std::uint32_t begin(std::uint32_t cell) const { return cell_start_[cell]; }
  std::uint32_t end(std::uint32_t cell) const { return cell_start_[cell + 1]; }
  const NeighbourSpan* neighbour_spans(std::uint32_t cell) const {
    return &spans_[max_spans * cell];
  }
  int neighbour_span_count(std::uint32_t cell) const { return span_count_[cell]; }
  /// The "forward" half of the neighbourhood: the own row from this cell rightwards and
  /// the rows above, so that each pair of cells is visited once (symmetric pair updates).
  /// The first span starts with the cell itself (take j > i there).
  const NeighbourSpan* forward_spans(std::uint32_t cell) const {
    return &forward_spans_[max_spans * cell];
  }
  int forward_span_count(std::uint32_t cell) const { return forward_span_count_[cell]; }
  long cells_x() const { return cells_x_; }
  long cells_y() const { return cells_y_; }
  /// First particle of cell row `row` (rows are contiguous in the sorted order).
  std::uint32_t row_begin(long row) const { return cell_start_[row * cells_x_]; }
  /// Particle range [begin, end) of a span.
  std::uint32_t span_begin(const NeighbourSpan& s) const { return cell_start_[s.first_cell]; }
  std::uint32_t span_end(const NeighbourSpan& s) const { return cell_start_[s.last_cell + 1]; }
  std::size_t cell_count() const { return static_cast<std::size_t>(cells_x_ * cells_y_); }
  double length() const { return length_; }

  /// Calls f(j, dx, dy, r2) for every particle j != skip within `support_squared` of
  /// (xi, yi), with (dx, dy) = (xi - xj, yi - yj) using the nearest periodic image.
  template <typename Function>
  void for_each_neighbour(double xi, double yi, std::uint32_t cell, double support_squared,
                          const double* x, const double* y, std::size_t skip, Function&& f) const {
    const NeighbourSpan* spans = neighbour_spans(cell);
    for (int k = 0; k < span_count_[cell]; ++k) {
      const double xs = xi - spans[k].shift_x;
      const std::uint32_t jend = span_end(spans[k]);
      for (std::uint32_t j = span_begin(spans[k]); j < jend; ++j) {
        const double dx = xs - x[j];
        const double dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 < support_squared && j != skip)
          f(j, dx, dy, r2);
      }
    }
  }

private:
  double length_ = 0, y_min_ = 0;
  double inverse_cell_width_x_ = 0, inverse_cell_width_y_ = 0;
  long cells_x_ = 0, cells_y_ = 0;
  std::vector<std::uint32_t> cell_start_;    // size cells + 1
  std::vector<std::uint32_t> particle_cell_; // per particle (sorted order)
  std::vector<std::uint32_t> unsorted_cell_; // scratch
  std::vector<std::uint32_t> cursor_;        // scratch
  std::vector<NeighbourSpan> spans_;         // max_spans per cell
  std::vector<std::uint8_t> span_count_;     // spans used per cell
  std::vector<NeighbourSpan> forward_spans_; // max_spans per cell
  std::vector<std::uint8_t> forward_span_count_;
};

} // namespace magchain::sph
