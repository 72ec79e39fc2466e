// ./magchain verify lubrication [--quick]: the sub-grid lubrication film resistance of
// sph/lubrication_force.h against full Stokes flow. With its cut-off h_c taken to infinity
// (so the subtracted resolved part vanishes) the film's load f = drive - R q is the leading-
// order Reynolds resistance of a gap h0: squeeze c_n = 3 sqrt(2) pi eta (R/h0)^(3/2),
// tangential c_t = pi eta sqrt(2R/h0) (R = a/2 between two cylinders, a at a wall). The
// Stokes loads of the same unit rigid motions come from the Taylor-Hood solver on the fitted
// mesh of the Table 1 channel (verification/reference/stokes_chain.h,
// solve_channel_resistance: the full generalized resistance matrix on one factorisation).
// Configurations (channel L = 12.5 mm, H = 25 mm, periodic in x, walls at rest, eta = 1,
// a = 1.25 mm):
//   pair: two cylinders centred on (L/2, H/2), line of centres vertical (and at 45 deg),
//         surface gap h0; modes squeeze (relative approach speed 1 m/s along the line of
//         centres), sliding (the upper cylinder relative to the lower at 1 m/s along the
//         tangent, no rotation), co-rotation (both Omega = 1 1/s), counter-rotation (the
//         lower at +1, the upper at -1 1/s);
//   wall: one cylinder at (L/2, a + h0) above the bottom wall; modes approach (v_y = -1 m/s),
//         parallel (v_x = 1 m/s), rotation (Omega = 1 1/s), wall_moving (the bottom wall at
//         u_x = 1 m/s, the cylinder at rest: the film's `drive`, and the film's force on
//         the wall from wall_lubrication_forces).
// Ratio stokes / lubrication -> 1 as h0 -> 0 where the film dominates; the remainder
// stokes - lubrication is what a resolved flow (SPH above its cut-off) has to supply.
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include "sph/lubrication_force.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

constexpr double a = 0.00125, H = 0.025, L = 0.0125, eta = 1;
constexpr double pi = 3.14159265358979323846;

struct Configuration {
  std::string name; // pair, wall
  double tilt_deg;  // pair: line of centres from the vertical (top end towards +x)
};

struct Mesh {
  unsigned int degree, refinements;
};

// One unit motion: the cylinders' velocities q (3N: v_x, v_y, Omega each) and the bottom
// wall's speed; its characteristic surface speed U* (1 m/s, or Omega a) scales the loads.
struct Mode {
  std::string name;
  std::vector<double> q;
  double bottom_wall_velocity = 0;
  double speed_scale = 1;
};

// A reported load: component `name` = w . f, f the generalized load (F_x, F_y, T of each
// cylinder, then the x forces on the bottom and the top wall); torque: scaled by a more.
struct Component {
  std::string name;
  std::vector<double> w;
  bool torque = false;
};

std::vector<std::array<double, 2>> centers_of(const Configuration& c, double gap) {
  if (c.name == "pair")
    return reference::vertical_chain_centers(2, a, gap, L, H, c.tilt_deg * pi / 180);
  return {{{0.5 * L, a + gap}}};
}

std::vector<Mode> modes_of(const Configuration& c) {
  if (c.name == "wall")
    return {{"approach", {0, -1, 0}, 0, 1},
            {"parallel", {1, 0, 0}, 0, 1},
            {"rotation", {0, 0, 1}, 0, a},
            {"wall_moving", {0, 0, 0}, 1, 1}};
  // e_n from the lower cylinder (0) to the upper (1), e_t = e_n x e_z (e_x when vertical).
  const double s = std::sin(c.tilt_deg * pi / 180), co = std::cos(c.tilt_deg * pi / 180);
  const double nx = s, ny = co, tx = co, ty = -s;
  return {{"squeeze", {0.5 * nx, 0.5 * ny, 0, -0.5 * nx, -0.5 * ny, 0}, 0, 1},
          {"sliding", {-0.5 * tx, -0.5 * ty, 0, 0.5 * tx, 0.5 * ty, 0}, 0, 1},
          {"co_rotation", {0, 0, 1, 0, 0, 1}, 0, a},
          {"counter_rotation", {0, 0, 1, 0, 0, -1}, 0, a}};
}

std::vector<Component> components_of(const Configuration& c) {
  if (c.name == "wall")
    return {{"F_x", {1, 0, 0, 0, 0}},
            {"F_y", {0, 1, 0, 0, 0}},
            {"T", {0, 0, 1, 0, 0}, true},
            {"bottom_wall_F_x", {0, 0, 0, 1, 0}}};
  const double s = std::sin(c.tilt_deg * pi / 180), co = std::cos(c.tilt_deg * pi / 180);
  const double nx = s, ny = co, tx = co, ty = -s;
  return {{"lower_F_n", {nx, ny, 0, 0, 0, 0, 0, 0}},   {"lower_F_t", {tx, ty, 0, 0, 0, 0, 0, 0}},
          {"lower_T", {0, 0, 1, 0, 0, 0, 0, 0}, true}, {"upper_F_n", {0, 0, 0, nx, ny, 0, 0, 0}},
          {"upper_F_t", {0, 0, 0, tx, ty, 0, 0, 0}},   {"upper_T", {0, 0, 0, 0, 0, 1, 0, 0}, true}};
}

// Parity under the mirror x -> -x about the vertical through the centres (a symmetry of the
// vertical pair and of the wall configuration: v_x, Omega and the wall forces change sign,
// v_y does not) of a generalized vector v (3N cylinder slots, then walls): +1 or -1 if it has
// one, 0 otherwise. A load component of one parity vanishes in a mode of the other.
int mirror_parity(const std::vector<double>& v, std::size_t cylinders) {
  bool even = true, odd = true;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const bool flips = k >= 3 * cylinders || k % 3 != 1;
    const double mirrored = flips ? -v[k] : v[k];
    even = even && mirrored == v[k];
    odd = odd && mirrored == -v[k];
  }
  return even ? 1 : odd ? -1 : 0;
}

double dot(const std::vector<double>& w, const std::vector<double>& f) {
  double s = 0;
  for (std::size_t k = 0; k < w.size(); ++k)
    s += w[k] * f[k];
  return s;
}

// The Stokes generalized load f = -R (q, bottom wall speed, top wall speed 0).
std::vector<double> stokes_load(const std::vector<std::vector<double>>& R, const Mode& mode) {
  const std::size_t m = R.size(), n3 = m - 2;
  std::vector<double> u(m, 0.0), f(m, 0.0);
  std::copy(mode.q.begin(), mode.q.end(), u.begin());
  u[n3] = mode.bottom_wall_velocity;
  for (std::size_t l = 0; l < m; ++l)
    for (std::size_t k = 0; k < m; ++k)
      f[l] -= R[l][k] * u[k];
  return f;
}

// The film's generalized load: f = drive - R q on the cylinders (find_lubricated_gaps +
// assemble_lubrication), wall_lubrication_forces on the walls. Only the narrow gap of the
// study (h < a) is kept: with h_c = infinity the formula would also be applied to the wide
// gaps to the far walls (7.9 a, 17.6 a), where it is no lubrication (for the pair at
// h0 = 0.3 a their films would add 1 % to the squeeze force).
std::vector<double> lubrication_load(const std::vector<std::array<double, 2>>& centers,
                                     const Mode& mode) {
  sph::LubricationModel model;
  model.viscosity = eta;
  model.cutoff_gap = 1e30;
  model.minimum_gap = 1e-12;
  model.walls = true;
  std::vector<sph::LubricatedGap> gaps;
  sph::find_lubricated_gaps(centers, a, L, H, model, gaps);
  gaps.erase(std::remove_if(gaps.begin(), gaps.end(),
                            [](const sph::LubricatedGap& g) { return g.gap >= a; }),
             gaps.end());
  const std::size_t n = centers.size();
  // R row-major (3N x 3N); load starts as the drive
  std::vector<double> R, load;
  sph::assemble_lubrication(gaps, n, mode.bottom_wall_velocity, 0, R, load);
  for (std::size_t r = 0; r < 3 * n; ++r)
    for (std::size_t c = 0; c < 3 * n; ++c)
      load[r] -= R[r * 3 * n + c] * mode.q[c];
  const auto walls = sph::wall_lubrication_forces(gaps, mode.q, mode.bottom_wall_velocity, 0);
  load.push_back(walls[0]);
  load.push_back(walls[1]);
  return load;
}

// max over l != k of |R_lk - R_kl| / sqrt(|R_ll R_kk|) (unit-free).
double asymmetry(const std::vector<std::vector<double>>& R) {
  double worst = 0;
  for (std::size_t l = 0; l < R.size(); ++l)
    for (std::size_t k = l + 1; k < R.size(); ++k)
      worst = std::max(worst, std::abs(R[l][k] - R[k][l]) / std::sqrt(std::abs(R[l][l] * R[k][k])));
  return worst;
}

struct Solve {
  Configuration configuration;
  double gap_over_a;
  Mesh mesh;
  reference::ChannelResistance resistance;
};

reference::ChannelResistance solve(const Configuration& c, double gap_over_a, const Mesh& mesh) {
  reference::ChainChannel channel;
  channel.radius = a;
  channel.height = H;
  channel.length = L;
  channel.viscosity = eta;
  channel.centers = centers_of(c, gap_over_a * a);
  reference::StokesChainOptions o;
  o.stokes.degree = mesh.degree;
  o.stokes.refinements = mesh.refinements;
  return reference::solve_channel_resistance(channel, o);
}

int run_lubrication(const StudyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> gaps = options.quick ? std::vector<double>{0.1, 0.01}
                                                 : std::vector<double>{0.3, 0.1, 0.03, 0.01, 0.003};
  const std::vector<Configuration> configurations =
      options.quick ? std::vector<Configuration>{{"pair", 0}, {"wall", 0}}
                    : std::vector<Configuration>{{"pair", 0}, {"pair", 45}, {"wall", 0}};
  // The reported mesh; one refinement less at every gap, one more at the smallest gap (the
  // checks of its error).
  const Mesh main_mesh{2, options.quick ? 1u : 2u};
  const Mesh coarser_mesh{2, main_mesh.refinements - 1}, finer_mesh{2, main_mesh.refinements + 1};
  const std::string command =
      std::string("./magchain verify lubrication") + (options.quick ? " --quick" : "");

  ResultsTable table("lubrication", {"configuration",
                                     "tilt_deg",
                                     "gap_over_a",
                                     "mode",
                                     "component",
                                     "stokes",
                                     "lubrication",
                                     "ratio",
                                     "stokes_minus_lubrication",
                                     "remainder_scaled",
                                     "stokes_boundary_form",
                                     "coarser_mesh_change",
                                     "finer_mesh_change",
                                     "reciprocity_volume",
                                     "reciprocity_boundary",
                                     "degree",
                                     "refinements",
                                     "dofs",
                                     "dofs_coarser",
                                     "dofs_finer",
                                     "wall_time_s",
                                     "quick"});
  const std::string notes =
      "Sub-grid lubrication film of sph/lubrication_force.h (find_lubricated_gaps + "
      "assemble_lubrication: f = drive - R q; wall_lubrication_forces for the wall) with "
      "cutoff_gap = 1e30 m (nothing subtracted) and minimum_gap = 1e-12 m, eta = 1 Pa s, "
      "against the Stokes loads of the same unit rigid motions (Taylor-Hood Q2/Q1 on the fitted "
      "gmsh mesh with the discs removed, one coarse cell across the gap, cylinder cells 0.4 a, "
      "cells up to 2 a, MappingQ2, UMFPACK; verification/reference/stokes_chain.h "
      "solve_channel_resistance: the generalized resistance of every cylinder motion and both "
      "walls on one factorisation; volume (reaction) form loads). Table 1 channel: L = 12.5 mm "
      "periodic in x, H = 25 mm, walls at rest, a = 1.25 mm. pair: two cylinders centred on "
      "(L/2, H/2), line of centres at tilt_deg from the vertical; e_n from the lower cylinder "
      "to the upper, e_t = e_n x e_z (e_x when vertical); squeeze = approach at relative speed "
      "1 m/s (lower +e_n/2, upper -e_n/2), sliding = the upper relative to the lower at 1 m/s "
      "along e_t without rotation (lower -e_t/2, upper +e_t/2), co_rotation = both Omega = 1 "
      "1/s, counter_rotation = lower +1, upper -1 1/s. Leading order (R = a/2): lower_F_n = "
      "-c_n (squeeze); lower_F_t = +c_t, lower_T = upper_T = -c_t l (sliding); lower_F_t = "
      "+2 c_t l, T = -2 c_t l^2 (co_rotation); T = -/+2 c_t l^2, no force (counter_rotation); "
      "l = a + h0/2. wall: one cylinder at (L/2, a + h0); approach v_y = -1 m/s (F_y = +c_n, R "
      "= a), parallel v_x = 1 m/s (F_x = -2 c_t, wall +2 c_t), rotation Omega = 1 1/s (T = -2 "
      "c_t l^2), wall_moving = bottom wall at u_x = 1 m/s with the cylinder at rest (F_x = "
      "drive = +2 c_t, wall -2 c_t; the Stokes wall force includes the Couette drag eta U L / H "
      "= 0.5 N/m of the whole wall). Loads in N/m (forces) and N m/m (torques; "
      "counter-clockwise positive) on the cylinders, bottom_wall_F_x the x force of the fluid on "
      "the bottom wall. Only the studied gap is lubricated in the formula: the far wall gaps "
      "(7.9 a and more) that h_c = 1e30 would also catch are dropped. Rows: every component "
      "except those that vanish by the mirror symmetry x -> -x of the vertical pair and of the "
      "wall configuration (the oblique pair has all six). ratio = stokes / lubrication; "
      "remainder_scaled = "
      "(stokes - lubrication) / (eta U*) for forces, / (eta U* a) for torques, U* = 1 m/s for "
      "translations and the wall, Omega a for rotations. Reported mesh: Q2/Q1 with `refinements` "
      "global refinements (2^refinements cells across the gap); coarser_mesh_change = "
      "stokes(one refinement less) / stokes - 1 at every gap (the coarser mesh's error: Q2 "
      "volume-form loads converge like h^4, the reported mesh's is smaller); finer_mesh_change "
      "= stokes / stokes(one refinement more) - 1 at the smallest gap, the error estimate of "
      "the stokes column there. reciprocity_*: max over "
      "l != k of |R_lk - R_kl| / sqrt(R_ll R_kk) of the Stokes resistance over all cylinder "
      "motions and both walls (volume form: round-off, it is the discrete energy form; boundary "
      "form: its discretisation error), on the reported mesh.";

  std::vector<std::vector<std::string>> rows;
  auto write = [&] {
    ResultsTable t = table;
    for (const auto& row : rows)
      t.add_row(row);
    t.write(options.results_directory,
            "Sub-grid lubrication film resistance against Stokes flow (two cylinders; cylinder "
            "and wall)",
            command, notes);
  };

  for (const auto& c : configurations) {
    for (double g : gaps) {
      const bool smallest = g == gaps.back();
      const auto main = solve(c, g, main_mesh);
      const auto coarser = solve(c, g, coarser_mesh);
      reference::ChannelResistance finer;
      if (smallest)
        finer = solve(c, g, finer_mesh);
      const double seconds = main.wall_time_s + coarser.wall_time_s + finer.wall_time_s;
      std::cerr << "lubrication: " << c.name << " tilt " << c.tilt_deg << " deg, h0 = " << g
                << " a: " << main.dofs << " dofs (check meshes " << coarser.dofs << ", "
                << finer.dofs << "), " << seconds << " s\n";
      const auto centers = centers_of(c, g * a);
      const double rec_volume = asymmetry(main.volume), rec_boundary = asymmetry(main.boundary);
      for (const auto& mode : modes_of(c)) {
        const auto stokes = stokes_load(main.volume, mode);
        const auto boundary = stokes_load(main.boundary, mode);
        const auto coarse = stokes_load(coarser.volume, mode);
        const auto fine = smallest ? stokes_load(finer.volume, mode) : std::vector<double>();
        const auto film = lubrication_load(centers, mode);
        const auto components = components_of(c);
        auto scale = [&](const Component& k) {
          return eta * mode.speed_scale * (k.torque ? a : 1);
        };
        // the mode as a generalized vector (cylinders, then the walls' speeds)
        std::vector<double> motion = mode.q;
        motion.push_back(mode.bottom_wall_velocity);
        motion.push_back(0);
        const int mode_parity = c.tilt_deg == 0 ? mirror_parity(motion, centers.size()) : 0;
        // the formula's round-off zeros (oblique e_n, e_t) count as zeros
        double film_largest = 0;
        for (const auto& k : components)
          film_largest = std::max(film_largest, std::abs(dot(k.w, film)) / scale(k));
        for (const auto& k : components) {
          const double s = dot(k.w, stokes);
          const double f =
              std::abs(dot(k.w, film)) / scale(k) < 1e-12 * film_largest ? 0 : dot(k.w, film);
          const int parity = c.tilt_deg == 0 ? mirror_parity(k.w, centers.size()) : 0;
          if (f == 0 && mode_parity * parity == -1)
            continue; // zero by symmetry (the mesh is not symmetric: its error is left out)
          rows.push_back({c.name,
                          ResultsTable::number(c.tilt_deg),
                          ResultsTable::number(g),
                          mode.name,
                          k.name,
                          ResultsTable::number(s, 8),
                          ResultsTable::number(f, 8),
                          f == 0 ? "nan" : ResultsTable::number(s / f, 6),
                          ResultsTable::number(s - f, 6),
                          ResultsTable::number((s - f) / scale(k), 6),
                          ResultsTable::number(dot(k.w, boundary), 8),
                          ResultsTable::number(dot(k.w, coarse) / s - 1, 2),
                          smallest ? ResultsTable::number(s / dot(k.w, fine) - 1, 2) : "nan",
                          ResultsTable::number(rec_volume, 2),
                          ResultsTable::number(rec_boundary, 2),
                          std::to_string(main_mesh.degree),
                          std::to_string(main_mesh.refinements),
                          std::to_string(main.dofs),
                          std::to_string(coarser.dofs),
                          smallest ? std::to_string(finer.dofs) : "nan",
                          ResultsTable::number(seconds, 3),
                          options.quick ? "1" : "0"});
        }
      }
      write();
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "wrote " << options.results_directory << "/lubrication.{csv,md} (" << total
            << " s)\n";
  return 0;
}

const StudyRegistration registration(
    "lubrication",
    "Sub-grid lubrication film (sph/lubrication_force.h) against Stokes flow: two cylinders "
    "and a cylinder at a wall in the Table 1 channel, gaps 0.3 a to 0.003 a",
    run_lubrication);

} // namespace
} // namespace magchain::verification
