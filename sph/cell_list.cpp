#include "cell_list.h"
#include "parallel.h"

#include <algorithm>
#include <stdexcept>

namespace magchain::sph {

void CellList::setup(double length, double y_min, double y_max, double support) {
  length_ = length;
  y_min_ = y_min;
  cells_x_ = static_cast<long>(std::floor(length / support));
  if (cells_x_ < 3)
    throw std::invalid_argument("CellList: the periodic length must hold three kernel supports");
  cells_y_ = std::max(1L, static_cast<long>(std::ceil((y_max - y_min) / support)));
  inverse_cell_width_x_ = cells_x_ / length;
  // Cells in y exactly `support` high: the top row may extend beyond y_max.
  inverse_cell_width_y_ = 1.0 / support;
  cell_start_.assign(cell_count() + 1, 0);
  cursor_.assign(cell_count(), 0);
  neighbours_.resize(9 * cell_count());
  for (long cy = 0; cy < cells_y_; ++cy) {
    for (long cx = 0; cx < cells_x_; ++cx) {
      const std::size_t cell = cy * cells_x_ + cx;
      int k = 0;
      for (long oy = -1; oy <= 1; ++oy) {
        for (long ox = -1; ox <= 1; ++ox, ++k) {
          const long ny = cy + oy;
          long nx = cx + ox;
          double shift = 0.0;
          if (nx < 0) {
            nx += cells_x_;
            shift = -length;
          } else if (nx >= cells_x_) {
            nx -= cells_x_;
            shift = length;
          }
          if (ny < 0 || ny >= cells_y_)
            neighbours_[9 * cell + k] = {invalid_cell, 0.0};
          else
            neighbours_[9 * cell + k] = {static_cast<std::uint32_t>(ny * cells_x_ + nx), shift};
        }
      }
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
