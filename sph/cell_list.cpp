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
  auto cell_index = [this](long cx, long cy) {
    return static_cast<std::uint32_t>(cy * cells_x_ + cx);
  };
  for (long cy = 0; cy < cells_y_; ++cy) {
    for (long cx = 0; cx < cells_x_; ++cx) {
      const std::size_t cell = cy * cells_x_ + cx;
      NeighbourSpan* spans = &spans_[max_spans * cell];
      int count = 0;
      for (long row = cy - reach; row <= cy + reach; ++row) {
        if (row < 0 || row >= cells_y_)
          continue;
        const long first = cx - reach, last = cx + reach;
        if (first < 0) { // part of the range is one period to the left
          spans[count++] = {cell_index(0, row), cell_index(last, row), 0.0};
          spans[count++] = {cell_index(first + cells_x_, row), cell_index(cells_x_ - 1, row),
                            -length};
        } else if (last >= cells_x_) {
          spans[count++] = {cell_index(first, row), cell_index(cells_x_ - 1, row), 0.0};
          spans[count++] = {cell_index(0, row), cell_index(last - cells_x_, row), length};
        } else {
          spans[count++] = {cell_index(first, row), cell_index(last, row), 0.0};
        }
      }
      span_count_[cell] = static_cast<std::uint8_t>(count);

      // Forward half: own row cx..cx+reach, then rows cy+1..cy+reach in full.
      NeighbourSpan* forward = &forward_spans_[max_spans * cell];
      int forward_count = 0;
      if (cx + reach >= cells_x_) {
        forward[forward_count++] = {cell_index(cx, cy), cell_index(cells_x_ - 1, cy), 0.0};
        forward[forward_count++] = {cell_index(0, cy), cell_index(cx + reach - cells_x_, cy),
                                    length};
      } else {
        forward[forward_count++] = {cell_index(cx, cy), cell_index(cx + reach, cy), 0.0};
      }
      for (long row = cy + 1; row <= cy + reach && row < cells_y_; ++row) {
        const long first = cx - reach, last = cx + reach;
        if (first < 0) {
          forward[forward_count++] = {cell_index(0, row), cell_index(last, row), 0.0};
          forward[forward_count++] = {cell_index(first + cells_x_, row),
                                      cell_index(cells_x_ - 1, row), -length};
        } else if (last >= cells_x_) {
          forward[forward_count++] = {cell_index(first, row), cell_index(cells_x_ - 1, row), 0.0};
          forward[forward_count++] = {cell_index(0, row), cell_index(last - cells_x_, row), length};
        } else {
          forward[forward_count++] = {cell_index(first, row), cell_index(last, row), 0.0};
        }
      }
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
