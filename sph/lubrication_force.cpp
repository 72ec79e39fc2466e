#include "lubrication_force.h"
#include "periodic.h"

#include <algorithm>
#include <cmath>

namespace magchain::sph {

GapResistance reynolds_gap_resistance(double viscosity, double reduced_radius, double gap) {
  const double ratio = reduced_radius / gap;
  const double sqrt_ratio = std::sqrt(ratio);
  GapResistance r;
  r.normal = 3.0 * M_SQRT2 * M_PI * viscosity * ratio * sqrt_ratio; // (1)
  r.tangential = M_PI * viscosity * M_SQRT2 * sqrt_ratio;           // (2): pi eta sqrt(2R/h0)
  return r;
}

GapResistance subgrid_gap_resistance(const LubricationModel& model, double reduced_radius,
                                     double gap) {
  if (!model.active() || gap >= model.cutoff_gap)
    return {};
  // Coefficients frozen below h_min (roughness); a tiny floor keeps an overlap finite.
  const double floor = std::max(model.minimum_gap, 1e-9 * reduced_radius);
  const GapResistance film =
      reynolds_gap_resistance(model.viscosity, reduced_radius, std::max(gap, floor));
  const GapResistance resolved =
      reynolds_gap_resistance(model.viscosity, reduced_radius, model.cutoff_gap);
  return {std::max(0.0, film.normal - resolved.normal),
          std::max(0.0, film.tangential - resolved.tangential)};
}

void find_lubricated_gaps(const std::vector<std::array<double, 2>>& centers, double radius,
                          double length, double height, const LubricationModel& model,
                          std::vector<LubricatedGap>& gaps) {
  gaps.clear();
  if (!model.active())
    return;
  const std::size_t n = centers.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = centers[i][0] - centers[j][0];
      dx = nearest_image(dx, length); // nearest periodic image
      const double dy = centers[i][1] - centers[j][1];
      const double distance = std::hypot(dx, dy);
      const double gap = distance - 2.0 * radius;
      if (gap >= model.cutoff_gap || distance == 0.0)
        continue;
      LubricatedGap g;
      g.first = i;
      g.second = j;
      g.partner = LubricatedGap::Partner::cylinder;
      g.normal_x = dx / distance;
      g.normal_y = dy / distance;
      g.gap = gap;
      g.arm = 0.5 * distance;                                          // a + h0/2
      g.resistance = subgrid_gap_resistance(model, 0.5 * radius, gap); // R = a/2
      gaps.push_back(g);
    }
    if (!model.walls)
      continue;
    const double wall_gaps[2] = {centers[i][1] - radius, height - centers[i][1] - radius};
    for (int w = 0; w < 2; ++w) {
      if (wall_gaps[w] >= model.cutoff_gap)
        continue;
      LubricatedGap g;
      g.first = g.second = i;
      g.partner = w == 0 ? LubricatedGap::Partner::bottom_wall : LubricatedGap::Partner::top_wall;
      g.normal_x = 0.0;
      g.normal_y = w == 0 ? 1.0 : -1.0;
      g.gap = wall_gaps[w];
      g.arm = radius + 0.5 * std::max(0.0, wall_gaps[w]);
      g.resistance = subgrid_gap_resistance(model, radius, wall_gaps[w]); // R = a
      gaps.push_back(g);
    }
  }
}

namespace {

// Rank-one update R += c g g^T, drive untouched; g is given on up to two cylinders' slots.
struct FilmMode {
  std::size_t body[2] = {0, 0};
  double g[2][3] = {{0, 0, 0}, {0, 0, 0}};
  int bodies = 1;
};

void add_mode(const FilmMode& mode, double coefficient, std::size_t unknowns,
              std::vector<double>& resistance) {
  for (int a = 0; a < mode.bodies; ++a)
    for (int b = 0; b < mode.bodies; ++b)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          resistance[(3 * mode.body[a] + r) * unknowns + 3 * mode.body[b] + c] +=
              coefficient * mode.g[a][r] * mode.g[b][c];
}

// The three film modes of a gap (normal opening V_n, surface slips U_1, U_2 relative to the
// gap's mid-point), and for a wall gap the wall's part of U_2.
struct GapModes {
  FilmMode normal, first_slip, second_slip;
  double second_slip_offset = 0; // U_2 = g_2 . q + offset
};

GapModes gap_modes(const LubricatedGap& gap, double bottom_wall_velocity,
                   double top_wall_velocity) {
  const double nx = gap.normal_x, ny = gap.normal_y;
  const double tx = ny, ty = -nx; // t = n x e_z
  const double l = gap.arm;
  GapModes m;
  if (gap.partner == LubricatedGap::Partner::cylinder) {
    for (FilmMode* mode : {&m.normal, &m.first_slip, &m.second_slip}) {
      mode->bodies = 2;
      mode->body[0] = gap.first;
      mode->body[1] = gap.second;
    }
    // V_n = n . (v_i - v_j)
    m.normal.g[0][0] = nx, m.normal.g[0][1] = ny;
    m.normal.g[1][0] = -nx, m.normal.g[1][1] = -ny;
    // U_1 = t . (v_i - v_j)/2 + l omega_i
    m.first_slip.g[0][0] = 0.5 * tx, m.first_slip.g[0][1] = 0.5 * ty, m.first_slip.g[0][2] = l;
    m.first_slip.g[1][0] = -0.5 * tx, m.first_slip.g[1][1] = -0.5 * ty;
    // U_2 = t . (v_j - v_i)/2 - l omega_j
    m.second_slip.g[0][0] = -0.5 * tx, m.second_slip.g[0][1] = -0.5 * ty;
    m.second_slip.g[1][0] = 0.5 * tx, m.second_slip.g[1][1] = 0.5 * ty, m.second_slip.g[1][2] = -l;
  } else {
    for (FilmMode* mode : {&m.normal, &m.first_slip, &m.second_slip})
      mode->body[0] = gap.first;
    const double wall_velocity = gap.partner == LubricatedGap::Partner::bottom_wall
                                     ? bottom_wall_velocity
                                     : top_wall_velocity;
    m.normal.g[0][0] = nx, m.normal.g[0][1] = ny; // V_n = n . v
    m.first_slip.g[0][2] = l;                     // U_1 = l omega (relative to the centre)
    m.second_slip.g[0][0] = -tx, m.second_slip.g[0][1] = -ty; // U_2 = t . (U_w e_x - v)
    m.second_slip_offset = tx * wall_velocity;
  }
  return m;
}

double mode_value(const FilmMode& mode, const std::vector<double>& q) {
  double value = 0;
  for (int a = 0; a < mode.bodies; ++a)
    for (int r = 0; r < 3; ++r)
      value += mode.g[a][r] * q[3 * mode.body[a] + r];
  return value;
}

} // namespace

void assemble_lubrication(const std::vector<LubricatedGap>& gaps, std::size_t cylinder_count,
                          double bottom_wall_velocity, double top_wall_velocity,
                          std::vector<double>& resistance, std::vector<double>& drive) {
  const std::size_t n = 3 * cylinder_count;
  resistance.assign(n * n, 0.0); // no reallocation once sized
  drive.assign(n, 0.0);
  for (const LubricatedGap& gap : gaps) {
    const GapModes m = gap_modes(gap, bottom_wall_velocity, top_wall_velocity);
    const double c_n = gap.resistance.normal, c_t = gap.resistance.tangential;
    add_mode(m.normal, c_n, n, resistance);
    add_mode(m.first_slip, 2.0 * c_t, n, resistance);
    add_mode(m.second_slip, 2.0 * c_t, n, resistance);
    // f = -dP/2/dq: the wall's part of U_2 drives the cylinder, -2 c_t offset g_2.
    for (int r = 0; r < 3; ++r)
      drive[3 * gap.first + r] -= 2.0 * c_t * m.second_slip_offset * m.second_slip.g[0][r];
  }
}

std::array<double, 2> wall_lubrication_forces(const std::vector<LubricatedGap>& gaps,
                                              const std::vector<double>& velocities,
                                              double bottom_wall_velocity,
                                              double top_wall_velocity) {
  std::array<double, 2> wall_force{0.0, 0.0};
  for (const LubricatedGap& gap : gaps) {
    if (gap.partner == LubricatedGap::Partner::cylinder)
      continue;
    const GapModes m = gap_modes(gap, bottom_wall_velocity, top_wall_velocity);
    // Newton's third law: minus the film's x force on the cylinder. Only U_2 (the wall's
    // slip) has an x part on a plane wall: f_x(cylinder) = -2 c_t U_2 g_2x.
    const double slip = mode_value(m.second_slip, velocities) + m.second_slip_offset;
    const double on_cylinder = -2.0 * gap.resistance.tangential * slip * m.second_slip.g[0][0];
    wall_force[gap.partner == LubricatedGap::Partner::bottom_wall ? 0 : 1] -= on_cylinder;
  }
  return wall_force;
}

} // namespace magchain::sph
