#include "cell_list.h"
#include "parallel.h"

#include <algorithm>
#include <stdexcept>

namespace magchain::sph {

void CellList::setup(double length, double y_min, double y_max, double support) {
  length_ = length;
  y_min_ = y_min;
  const double width = support / subdivisions;
  cells_x_ = static_cast<long>(std::floor(length / width));
  if (cells_x_ < 2 * subdivisions + 1)
    throw std::invalid_argument("CellList: the periodic length must hold 2.5 kernel supports");
  cells_y_ = std::max(1L, static_cast<long>(std::ceil((y_max - y_min) / width)));
  inverse_cell_width_x_ = cells_x_ / length;
  // Cells in y exactly `width` high: the top row may extend beyond y_max.
  inverse_cell_width_y_ = 1.0 / width;
  cell_start_.assign(cell_count() + 1, 0);
  cursor_.assign(cell_count(), 0);
  spans_.assign(max_spans * cell_count(), NeighbourSpan{0, 0, 0.0});
  span_count_.assign(cell_count(), 0);
  forward_spans_.assign(max_spans * cell_count(), NeighbourSpan{0, 0, 0.0});
  forward_span_count_.assign(cell_count(), 0);
  const long reach = subdivisions;
  // Appends the cells first..last of `row` (first may be < 0, last >= cells_x: the part
  // beyond the seam becomes a second span seen through the periodic shift).
  auto add_row = [this, length](NeighbourSpan* spans, int& count, long row, long first, long last) {
    auto index = [this, row](long cx) { return static_cast<std::uint32_t>(row * cells_x_ + cx); };
    if (first < 0) {
      spans[count++] = {index(0), index(last), 0.0};
      spans[count++] = {index(first + cells_x_), index(cells_x_ - 1), -length};
    } else if (last >= cells_x_) {
      spans[count++] = {index(first), index(cells_x_ - 1), 0.0};
      spans[count++] = {index(0), index(last - cells_x_), length};
    } else {
      spans[count++] = {index(first), index(last), 0.0};
    }
  };
  for (long cy = 0; cy < cells_y_; ++cy) {
    for (long cx = 0; cx < cells_x_; ++cx) {
      const std::size_t cell = cy * cells_x_ + cx;
      // Full neighbourhood: rows cy-reach..cy+reach, cells cx-reach..cx+reach.
      int count = 0;
      for (long row = std::max(0L, cy - reach); row <= std::min(cells_y_ - 1, cy + reach); ++row)
        add_row(&spans_[max_spans * cell], count, row, cx - reach, cx + reach);
      span_count_[cell] = static_cast<std::uint8_t>(count);
      // Forward half: own row cx..cx+reach, then rows cy+1..cy+reach in full.
      int forward_count = 0;
      add_row(&forward_spans_[max_spans * cell], forward_count, cy, cx, cx + reach);
      for (long row = cy + 1; row <= std::min(cells_y_ - 1, cy + reach); ++row)
        add_row(&forward_spans_[max_spans * cell], forward_count, row, cx - reach, cx + reach);
      forward_span_count_[cell] = static_cast<std::uint8_t>(forward_count);
    }
  }
}

std::size_t CellList::build(const std::vector<double>& x, const std::vector<double>& y,
                            std::vector<std::uint32_t>& order) {
  const std::size_t n = x.size();
  unsorted_cell_.resize(n);
  particle_cell_.resize(n);
  order.resize(n);
  std::size_t outside = 0;
  const double y_max = y_min_ + cells_y_ / inverse_cell_width_y_;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(+ : outside)
  for (std::size_t i = 0; i < n; ++i) {
    unsorted_cell_[i] = cell_of(x[i], y[i]);
    if (!(y[i] >= y_min_ && y[i] <= y_max))
      ++outside;
  }
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i)
    ++cell_start_[unsorted_cell_[i] + 1];
  for (std::size_t c = 0; c < cell_count(); ++c)
    cell_start_[c + 1] += cell_start_[c];
  std::copy(cell_start_.begin(), cell_start_.end() - 1, cursor_.begin());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = unsorted_cell_[i];
    const std::uint32_t k = cursor_[c]++;
    order[k] = static_cast<std::uint32_t>(i);
    particle_cell_[k] = c;
  }
  return outside;
}

} // namespace magchain::sph
