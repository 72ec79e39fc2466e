// ./magchain verify chain-loads [--quick]: the hydrodynamic loads that each time integration
// of SPH puts on the Table 1 chain, against Stokes flow on the same configuration. The chain
// (cases/table1_chain8.prm, N = 8, surface gaps a/18.75) is straight, tilted by 33 deg from
// the field (its steady tilt at Mn = 0.16), with no field; the walls shear the fluid past it.
// Two modes: held (no cylinder moves) and turning (the centres held, every cylinder turning
// as its torque makes it: the steady free chain without its translations). The reference is the
// Taylor-Hood solution of verification/reference/ stokes_chain.h for the same centres (Re_p =
// 0.00625: Stokes flow to 1e-2). Per cylinder the table compares the mean hydrodynamic force and
// torque of the last 0.5 strain of the run (every step) with Stokes'; force_error_over_max is
// |F_sph - F_stokes| over the largest Stokes force of the chain. pull_*: the force along the
// chain's axis (up the chain), whose values at the two end cylinders pull the chain apart.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/time_integrations.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace magchain::verification {
namespace {

constexpr double tilt_deg = 33; // the steady tilt of the free chain at Mn = 0.16
constexpr double averaged_strain = 0.5;

enum class Mode { held, turning };

std::string mode_name(Mode m) {
  return m == Mode::held ? "held" : "turning";
}

struct LoadCase {
  Mode mode;
  std::string variant;
  double a_over_dp;
  std::string label() const {
    return mode_name(mode) + "_" + variant + "_a" + ResultsTable::number(a_over_dp);
  }
};

std::vector<LoadCase> load_cases(bool quick) {
  std::vector<LoadCase> cases;
  const std::vector<std::string> variants = {"implicit", "crank-nicolson",
                                             "projection-backward-euler", "projection-two-level"};
  for (Mode m : {Mode::held, Mode::turning})
    for (double r : quick ? std::vector<double>{6} : std::vector<double>{6, 9})
      for (const auto& v : variants)
        cases.push_back({m, v, r});
  return cases;
}

std::string centres_setting(const std::vector<std::array<double, 2>>& centres) {
  std::ostringstream s;
  s.precision(12);
  for (std::size_t k = 0; k < centres.size(); ++k)
    s << (k ? "; " : "") << centres[k][0] << "," << centres[k][1];
  return s.str();
}

int run_chain_loads(const StudyOptions& options) {
  const std::vector<LoadCase> cases = select_cases(load_cases(options.quick), options);
  const double end_strain = options.quick ? 1.5 : 2;
  const std::vector<std::string> common = {"Magnetics/Mason number=inf",
                                           "Particles/chain cylinders=0",
                                           "Time/end strain=" + ResultsTable::number(end_strain)};
  const Scene base = read_scene("cases/table1_chain8.prm", {});
  const double a = base.particles.radius, H = base.domain.height, L = base.domain.length;
  // the scene's generated vertical chain: its surface gap (a/18.75 at every a/dp)
  const auto& vertical = base.particles.centers;
  if (vertical.size() != 8)
    throw std::logic_error("chain-loads: cases/table1_chain8.prm has no chain of 8");
  const double gap = vertical[1][1] - vertical[0][1] - 2 * a;

  reference::ChainChannel channel;
  channel.radius = a;
  channel.height = H;
  channel.length = L;
  channel.viscosity = base.fluid.viscosity;
  const double tilt = tilt_deg * M_PI / 180;
  channel.centers = reference::vertical_chain_centers(8, a, gap, L, H, tilt);
  reference::StokesChainOptions stokes_options;
  stokes_options.stokes.degree = 2;
  stokes_options.stokes.refinements = options.quick ? 1 : 2;
  std::cerr << "chain-loads: Stokes flow on the held chain ...\n";
  const reference::StokesChainResult stokes =
      reference::solve_channel_chain(channel, stokes_options);
  // Stokes flow is linear in the wall speed: the reference ran at gdot = 1.
  const double gdot = base.flow.shear_rate_amplitude;
  const double axis_x = std::sin(tilt), axis_y = std::cos(tilt);
  auto reference_flow = [&](Mode m) -> const reference::ChainFlow& {
    return m == Mode::held ? stokes.fixed : stokes.torque_free;
  };
  auto largest_force = [&](Mode m) {
    double largest = 0;
    for (const auto& l : reference_flow(m).cylinder_loads)
      largest = std::max(largest, gdot * std::hypot(l.force_x.volume, l.force_y.volume));
    return largest;
  };

  ResultsTable table("chain-loads", {"mode",
                                     "variant",
                                     "a_over_dp",
                                     "cylinder",
                                     "Fx_sph",
                                     "Fy_sph",
                                     "T_sph",
                                     "Fx_stokes",
                                     "Fy_stokes",
                                     "T_stokes",
                                     "force_error_over_max",
                                     "pull_sph",
                                     "pull_stokes",
                                     "rate_sph",
                                     "rate_stokes",
                                     "sigma_star_sph",
                                     "sigma_star_stokes",
                                     "steps",
                                     "wall_time_s",
                                     "quick"});
  table.keep_other_cases({"mode", "variant", "a_over_dp", "cylinder"});
  std::vector<std::vector<std::vector<std::string>>> rows(cases.size());
  int failures = 0;
  const std::string command =
      std::string("./magchain verify chain-loads") + (options.quick ? " --quick" : "");
  const std::string notes =
      "cases/table1_chain8.prm with the chain straight, tilted " + ResultsTable::number(tilt_deg) +
      " deg from the vertical (top end towards +x), surface gaps a/18.75, no field; mode held: "
      "no cylinder moves (Particles/fixed), turning: the centres held, the cylinders turning "
      "freely (Particles/hold centres; Stokes: the torque-free flow), "
      "from the linear-shear start to gdot t = " +
      ResultsTable::number(end_strain) + "; SPH loads: the mean over every step of the last " +
      ResultsTable::number(averaged_strain) +
      " strain [N/m, N m/m]. Stokes: Taylor-Hood Q2/Q1 on the fitted mesh with " +
      std::to_string(stokes_options.stokes.refinements) +
      " global refinement(s) (verification/reference/stokes_chain.h, volume-form loads, scaled "
      "to gdot = " +
      ResultsTable::number(gdot) +
      " 1/s). Variants as in verify "
      "time-to-solution (verification/time_integrations.h). force_error_over_max: |F_sph - "
      "F_stokes| / max_k |F_stokes,k|. pull: the force along the chain's axis, up the chain. "
      "rate: the turning rate over -gdot/2 (SPH: its mean over the same steps). "
      "Cylinder 1 is the lowest.";
  auto write = [&] {
    ResultsTable partial = table;
    for (const auto& block : rows)
      for (const auto& row : block)
        partial.add_row(row);
    partial.write(options.results_directory, "Hydrodynamic loads on the held Table 1 chain",
                  command, notes);
  };
  run_cases_in_parallel(
      cases.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const LoadCase& c = cases[k];
        std::vector<std::string> overrides = time_integration(c.variant).overrides;
        overrides.insert(overrides.end(), common.begin(), common.end());
        overrides.push_back(c.mode == Mode::held ? "Particles/fixed=true"
                                                 : "Particles/hold centres=true");
        overrides.push_back("Particles/centers=" + centres_setting(channel.centers));
        overrides.push_back("SPH/particles per radius=" + ResultsTable::number(c.a_over_dp));
        overrides.push_back("SPH/threads=1");
        const Scene scene = read_scene("cases/table1_chain8.prm", overrides);
        RunOptions run_options;
        CaseTimeReport time_report(scene.end_time());
        run_options.observers = {&time_report};
        run_options.write_files = false;
        run_options.print = false;
        run_options.load_average_from = scene.end_time() * (1 - averaged_strain / end_strain);
        const RunResult r = simulate(scene, run_options);
        std::lock_guard<std::mutex> lock(mutex);
        if (!r.completed || r.hydrodynamic_mean.size() != channel.centers.size()) {
          ++failures;
          std::cerr << "chain-loads: " << c.label() << " stopped: " << r.failure << "\n";
          return;
        }
        const reference::ChainFlow& flow = reference_flow(c.mode);
        double worst = 0;
        for (std::size_t i = 0; i < channel.centers.size(); ++i) {
          const auto& m = r.hydrodynamic_mean[i];
          const auto& s = flow.cylinder_loads[i];
          const double fx = gdot * s.force_x.volume, fy = gdot * s.force_y.volume;
          const double t = gdot * s.torque.volume;
          const double error = std::hypot(m.force_x - fx, m.force_y - fy) / largest_force(c.mode);
          // turning rates over -gdot/2 (the rotation of unbounded shear); SPH: the mean of the
          // last 0.5 strain
          const double rate_sph = r.rotation_rate_mean.empty() ? 0.0 : r.rotation_rate_mean[i];
          const double rate_stokes = c.mode == Mode::held ? 0.0 : flow.rotation_rates[i];
          worst = std::max(worst, error);
          rows[k].push_back({mode_name(c.mode),
                             c.variant,
                             ResultsTable::number(c.a_over_dp),
                             std::to_string(i + 1),
                             ResultsTable::number(m.force_x, 5),
                             ResultsTable::number(m.force_y, 5),
                             ResultsTable::number(m.torque, 5),
                             ResultsTable::number(fx, 5),
                             ResultsTable::number(fy, 5),
                             ResultsTable::number(t, 5),
                             ResultsTable::number(error, 3),
                             ResultsTable::number(m.force_x * axis_x + m.force_y * axis_y, 5),
                             ResultsTable::number(fx * axis_x + fy * axis_y, 5),
                             ResultsTable::number(rate_sph / (-0.5 * gdot), 4),
                             ResultsTable::number(rate_stokes / -0.5, 4),
                             ResultsTable::number(r.steady.sigma_star, 5),
                             ResultsTable::number(flow.sigma_star.volume, 5),
                             std::to_string(r.steps),
                             ResultsTable::number(r.wall_time_s, 4),
                             options.quick ? "1" : "0"});
        }
        std::cerr << "chain-loads: " << c.label() << ": largest force error " << worst
                  << " of the largest force, " << r.wall_time_s << " s\n";
        write();
      },
      /*workers=*/0, [&](std::size_t k) { return cases[k].label(); });
  write();
  std::cerr << "wrote " << options.results_directory << "/chain-loads.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration registration(
    "chain-loads",
    "Hydrodynamic loads on the held, tilted Table 1 chain: each SPH time integration against "
    "Stokes flow",
    run_chain_loads, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
