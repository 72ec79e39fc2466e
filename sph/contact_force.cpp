#include "contact_force.h"
#include "periodic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace magchain::sph {

ContactSummary contact_forces(const std::vector<std::array<double, 2>>& centers, double radius,
                              double length, double height, const ContactModel& model,
                              std::vector<std::array<double, 2>>& forces) {
  const std::size_t n = centers.size();
  forces.assign(n, {0.0, 0.0});
  ContactSummary summary;
  summary.min_pair_gap = std::numeric_limits<double>::infinity();
  summary.min_wall_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = centers[i][0] - centers[j][0];
      dx = nearest_image(dx, length); // nearest periodic image
      const double dy = centers[i][1] - centers[j][1];
      const double distance = std::hypot(dx, dy);
      const double gap = distance - 2.0 * radius;
      summary.min_pair_gap = std::min(summary.min_pair_gap, gap);
      const double f = model.force(gap);
      if (f == 0.0 || distance == 0.0)
        continue;
      ++summary.active_contacts;
      // Repulsion along the line of centres, equal and opposite.
      forces[i][0] += f * dx / distance;
      forces[i][1] += f * dy / distance;
      forces[j][0] -= f * dx / distance;
      forces[j][1] -= f * dy / distance;
    }
    const double bottom_gap = centers[i][1] - radius;
    const double top_gap = height - centers[i][1] - radius;
    summary.min_wall_gap = std::min({summary.min_wall_gap, bottom_gap, top_gap});
    if (!model.walls)
      continue;
    const double f_bottom = model.force(bottom_gap), f_top = model.force(top_gap);
    summary.active_contacts += (f_bottom > 0) + (f_top > 0);
    forces[i][1] += f_bottom - f_top;
  }
  return summary;
}

void add_contact_resistance(const std::vector<std::array<double, 2>>& centers, double radius,
                            double length, double height, const ContactModel& model, double dt,
                            std::vector<double>& resistance) {
  const std::size_t n = centers.size(), size = 3 * n;
  auto add = [&](std::size_t row, std::size_t column, double value) {
    resistance[row * size + column] += value;
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = centers[i][0] - centers[j][0];
      dx = nearest_image(dx, length);
      const double dy = centers[i][1] - centers[j][1];
      const double distance = std::hypot(dx, dy);
      const double k = model.stiffness(distance - 2.0 * radius);
      if (k == 0.0 || distance == 0.0)
        continue;
      const double normal[2] = {dx / distance, dy / distance};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double block = dt * k * normal[a] * normal[b];
          add(3 * i + a, 3 * i + b, block);
          add(3 * j + a, 3 * j + b, block);
          add(3 * i + a, 3 * j + b, -block);
          add(3 * j + a, 3 * i + b, -block);
        }
    }
    if (!model.walls)
      continue;
    const double k_walls =
        model.stiffness(centers[i][1] - radius) + model.stiffness(height - centers[i][1] - radius);
    add(3 * i + 1, 3 * i + 1, dt * k_walls);
  }
}

} // namespace magchain::sph
