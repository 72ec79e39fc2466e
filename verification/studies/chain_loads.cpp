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
// chain's axis (up the chain), whose values at the two end cylinders pull the chain apart;
// pull_magnetic: the FE magnetic force along it at Mn = 0.16, which holds them together.
#include "src/input/scene.h"
#include "src/magnetics/fe_magnetic_solver.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"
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
  const std::vector<std::string> variants = {"implicit",
                                             "implicit-summation",
                                             "crank-nicolson",
                                             "projection-backward-euler",
                                             "projection-two-level",
                                             "projection-film"};
  for (Mode m : {Mode::held, Mode::turning})
    for (double r : quick ? std::vector<double>{6} : std::vector<double>{6, 9})
      for (const auto& v : variants)
        cases.push_back({m, v, r});
  if (!quick) // the projection-film's pull error against resolution (no FE: affordable)
    for (Mode m : {Mode::held, Mode::turning}) {
      for (double r : {12.5, 18.75})
        cases.push_back({m, "projection-film", r});
      cases.push_back({m, "projection-wide-film", 18.75}); // its film acts at a/dp = 18.75
    }
  return cases;
}

// The chain's configuration and its Stokes flows, fixed and torque-free.
struct Reference {
  reference::ChainChannel channel;
  reference::StokesChainResult stokes;
  unsigned int refinements = 0;
  double gdot = 0;               // the scene's shear rate (the reference ran at 1 1/s) [1/s]
  double axis_x = 0, axis_y = 0; // the chain's axis, up the chain
  // per cylinder the FE magnetic force along the axis at the scene's Mason number (0.16):
  // what holds the end cylinders against the pull [N/m]
  std::vector<double> magnetic_pull;

  const reference::ChainFlow& flow(Mode m) const {
    return m == Mode::held ? stokes.fixed : stokes.torque_free;
  }
  double largest_force(Mode m) const {
    double largest = 0;
    for (const auto& l : flow(m).cylinder_loads)
      largest = std::max(largest, gdot * std::hypot(l.force_x.volume, l.force_y.volume));
    return largest;
  }
};

Reference solve_reference(bool quick) {
  const Scene base = read_table1_scene({});
  const double a = base.particles.radius, H = base.domain.height, L = base.domain.length;
  // the scene's generated vertical chain: its surface gap (a/18.75 at every a/dp)
  const auto& vertical = base.particles.centers;
  if (vertical.size() != 8)
    throw std::logic_error("chain-loads: cases/table1_chain8.prm has no chain of 8");
  const double gap = vertical[1][1] - vertical[0][1] - 2 * a;
  Reference ref;
  ref.channel.radius = a;
  ref.channel.height = H;
  ref.channel.length = L;
  ref.channel.viscosity = base.fluid.viscosity;
  const double tilt = tilt_deg * M_PI / 180;
  ref.channel.centers = reference::vertical_chain_centers(8, a, gap, L, H, tilt);
  ref.axis_x = std::sin(tilt);
  ref.axis_y = std::cos(tilt);
  ref.gdot = base.flow.shear_rate_amplitude;
  reference::StokesChainOptions options;
  options.stokes.degree = 2;
  options.stokes.refinements = ref.refinements = quick ? 1 : 2;
  std::cerr << "chain-loads: Stokes flow on the chain ...\n";
  ref.stokes = reference::solve_channel_chain(ref.channel, options);
  const Scene magnetic = read_table1_scene(
      {"Particles/chain cylinders=0", "Particles/centers=" + centers_setting(ref.channel.centers)});
  FEMagneticSolver fe(magnetic);
  fe.set_report(false);
  for (const auto& load : fe.compute(magnetic.particles.centers).loads)
    ref.magnetic_pull.push_back(load.force_x * ref.axis_x + load.force_y * ref.axis_y);
  return ref;
}

// One SPH run of the chain, loads averaged over the last averaged_strain.
RunResult run_case(const LoadCase& c, const Reference& ref, double end_strain) {
  std::vector<std::string> overrides = time_integration(c.variant).overrides;
  overrides.insert(overrides.end(),
                   {"Magnetics/Mason number=inf", "Particles/chain cylinders=0",
                    "Time/end strain=" + ResultsTable::number(end_strain),
                    "Rheology/steady tolerance=1e-12", // the window is the last 0.5 strain
                    c.mode == Mode::held ? "Particles/fixed=true" : "Particles/hold centers=true",
                    "Particles/centers=" + centers_setting(ref.channel.centers),
                    "SPH/particles per radius=" + ResultsTable::number(c.a_over_dp),
                    "SPH/threads=1"});
  const Scene scene = read_table1_scene(overrides);
  RunOptions run_options;
  run_options.load_average_from = scene.end_time() * (1 - averaged_strain / end_strain);
  return simulate_case(scene, run_options);
}

const std::vector<std::string> columns = {"mode",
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
                                          "pull_sph_late",
                                          "pull_stokes",
                                          "pull_magnetic",
                                          "rate_sph",
                                          "rate_stokes",
                                          "sigma_star_sph",
                                          "sigma_star_stokes",
                                          "steps",
                                          "wall_time_s",
                                          "quick"};

// The case's row per cylinder; `worst` gets its largest force error.
std::vector<std::vector<std::string>> case_rows(const LoadCase& c, const RunResult& r,
                                                const Reference& ref, bool quick, double& worst) {
  using N = ResultsTable;
  const reference::ChainFlow& flow = ref.flow(c.mode);
  const double gdot = ref.gdot;
  auto pull = [&](double fx, double fy) { return N::number(fx * ref.axis_x + fy * ref.axis_y, 5); };
  std::vector<std::vector<std::string>> rows;
  worst = 0;
  for (std::size_t i = 0; i < ref.channel.centers.size(); ++i) {
    const auto& m = r.hydrodynamic_mean[i];
    const auto& late = r.hydrodynamic_mean_late[i]; // the last half of the window
    const auto& s = flow.cylinder_loads[i];
    const double fx = gdot * s.force_x.volume, fy = gdot * s.force_y.volume;
    const double error = std::hypot(m.force_x - fx, m.force_y - fy) / ref.largest_force(c.mode);
    worst = std::max(worst, error);
    // turning rates over -gdot/2, the rotation of unbounded shear (Stokes: at gdot = 1)
    const double rate_sph = r.rotation_rate_mean[i];
    const double rate_stokes = c.mode == Mode::held ? 0.0 : flow.rotation_rates[i];
    rows.push_back({mode_name(c.mode),
                    c.variant,
                    N::number(c.a_over_dp),
                    std::to_string(i + 1),
                    N::number(m.force_x, 5),
                    N::number(m.force_y, 5),
                    N::number(m.torque, 5),
                    N::number(fx, 5),
                    N::number(fy, 5),
                    N::number(gdot * s.torque.volume, 5),
                    N::number(error, 3),
                    pull(m.force_x, m.force_y),
                    pull(late.force_x, late.force_y),
                    pull(fx, fy),
                    N::number(ref.magnetic_pull[i], 5),
                    N::number(rate_sph / (-0.5 * gdot), 4),
                    N::number(rate_stokes / -0.5, 4),
                    N::number(r.steady.sigma_star, 5),
                    N::number(flow.sigma_star.volume, 5),
                    std::to_string(r.steps),
                    N::number(r.wall_time_s, 4),
                    quick ? "1" : "0"});
  }
  return rows;
}

std::string study_notes(const Reference& ref, double end_strain) {
  using N = ResultsTable;
  return "cases/table1_chain8.prm with the chain straight, tilted " + N::number(tilt_deg) +
         " deg from the vertical (top end towards +x), surface gaps a/18.75, no field; mode "
         "held: no cylinder moves (Particles/fixed), turning: the centres held, the cylinders "
         "turning freely (Particles/hold centers; Stokes: the torque-free flow), from the "
         "linear-shear start to gdot t = " +
         N::number(end_strain) +
         " (no steady-state stop); SPH loads: the mean over every step of the last " +
         N::number(averaged_strain) +
         " strain [N/m, N m/m]. Stokes: Taylor-Hood Q2/Q1 on the fitted mesh with " +
         std::to_string(ref.refinements) +
         " global refinement(s) (verification/reference/stokes_chain.h, volume-form loads, "
         "scaled to gdot = " +
         N::number(ref.gdot) +
         " 1/s). Variants as in verify time-to-solution (verification/time_integrations.h). "
         "force_error_over_max: |F_sph - F_stokes| / max_k |F_stokes,k|. pull: the force along "
         "the chain's axis, up the chain (pull_sph_late: its mean over the last half of the "
         "window; a difference says the load still drifts). pull_magnetic: the FE magnetic force "
         "along the axis at the same centres and the scene's Mason number (0.16), which holds "
         "the end cylinders in the free chain while pull_sph + pull_magnetic > 0 at cylinder 1. "
         "rate: the turning rate over "
         "-gdot/2 (SPH: its mean over the same steps). Cylinder 1 is the lowest.";
}

int run_chain_loads(const StudyOptions& options) {
  const std::vector<LoadCase> cases = select_cases(load_cases(options.quick), options);
  const double end_strain = options.quick ? 1.5 : 2;
  const Reference ref = solve_reference(options.quick);
  ResultsTable table("chain-loads", columns);
  table.keep_other_cases({"mode", "variant", "a_over_dp", "cylinder"});
  std::vector<std::vector<std::vector<std::string>>> rows(cases.size());
  int failures = 0;
  const std::string command =
      std::string("./magchain verify chain-loads") + (options.quick ? " --quick" : "");
  const std::string notes = study_notes(ref, end_strain);
  auto write = [&] {
    ResultsTable partial = table;
    for (const auto& block : rows)
      for (const auto& row : block)
        partial.add_row(row);
    partial.write(options.results_directory,
                  "Hydrodynamic loads on the Table 1 chain, held and turning", command, notes);
  };
  run_cases_in_parallel(
      cases.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const LoadCase& c = cases[k];
        const RunResult r = run_case(c, ref, end_strain);
        std::lock_guard<std::mutex> lock(mutex);
        if (!r.completed || r.hydrodynamic_mean.size() != ref.channel.centers.size()) {
          ++failures;
          std::cerr << "chain-loads: " << c.label() << " stopped: " << r.failure << "\n";
          return;
        }
        double worst = 0;
        rows[k] = case_rows(c, r, ref, options.quick, worst);
        std::cerr << "chain-loads: " << c.label() << ": largest force error " << worst
                  << " of the largest force, " << r.wall_time_s << " s\n";
        write();
      },
      /*workers=*/0, [&](std::size_t k) { return cases[k].label(); });
  write();
  std::cerr << "wrote " << options.results_directory << "/chain-loads.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("chain-loads",
                 "Hydrodynamic loads on the tilted Table 1 chain, held and turning: each SPH time "
                 "integration against Stokes flow",
                 run_chain_loads, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
