// ./magchain verify time-to-solution [--quick]: speed against error of the time integrations
// for the Table 1 chain (cases/table1_chain8.prm, Mn = 0.16, FE magnetics) at a/dp = 6, 9,
// 12.5 and 18.75: wall seconds per unit strain, steps per strain, the magnetic field's share
// of the wall time and, to the steady state, sigma* against Kang et al.'s 2.704. At
// a/dp = 18.75 the implicit and the two-level projection steps also run at Mn = 0.14 and
// 0.016, against the steady chain of Stokes flow (verify stokes-free-chain).
// --quick stops every run at a fixed strain (0.1; the explicit step 0.01 from a/dp = 12.5)
// and compares only the cost per strain. The full study runs each case to its steady state
// (hours at a/dp = 18.75), one after the other on all cores, and a stopped case continues
// from its checkpoint when the study is rerun. --only CASE,... (labels such as
// projection-two-level_a18.75) runs some cases and keeps the table's other rows.
#include "sph/periodic.h"
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_checkpoint.h"
#include "verification/case_runner.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"
#include "verification/time_integrations.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>

namespace magchain::verification {
namespace {

// The scene's Mason number; the other Mason numbers' cases carry it in their labels.
constexpr double table1_mason = 0.16;

struct TimeCase {
  Integration integration;
  double a_over_dp;
  double mason = table1_mason;
  std::string label() const {
    return integration.name + "_a" + ResultsTable::number(a_over_dp) +
           (mason == table1_mason ? "" : "_mn" + ResultsTable::number(mason));
  }
};

// The steady free chain in Stokes flow at the scene's contact range (verify
// stokes-free-chain) at `mason`; NaN where the table has no converged chain there.
double stokes_chain_sigma_star(const std::string& results_directory, double mason,
                               double contact_range_over_a) {
  std::ifstream csv(results_directory + "/stokes-free-chain.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split_csv_line(line);
  auto column = [&](const std::string& name) {
    return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t range = column("contact_range_over_a"), mn = column("mason"),
                    converged = column("converged"), sigma = column("sigma_star");
  if (std::max({range, mn, converged, sigma}) >= header.size()) // no table, or another one
    return NAN;
  while (std::getline(csv, line)) {
    const std::vector<std::string> v = split_csv_line(line);
    if (v.size() == header.size() && v[converged] == "yes" &&
        std::abs(std::stod(v[mn]) - mason) < 1e-9 &&
        std::abs(std::stod(v[range]) - contact_range_over_a) < 1e-4 && !v[sigma].empty())
      return std::stod(v[sigma]);
  }
  return NAN;
}

// --quick: the strain each run stops at (the explicit step's dt ~ dp^2 makes a/dp >= 12.5
// cost minutes per 0.01 of strain).
double quick_strain(const TimeCase& c) {
  return c.integration.name == "explicit" && c.a_over_dp >= 12.5 ? 0.01 : 0.1;
}

// The widest surface gap between neighbours along the chain at the end (cylinders ordered
// by height, x periodic) over a: the contact range is a/18.75, so a value well above 0.053
// says the chain came apart.
double widest_chain_gap(const RunResult& r, double length) {
  if (r.cylinders.size() < 2)
    return 0.0;
  std::vector<sph::RigidCylinder> chain = r.cylinders;
  std::sort(chain.begin(), chain.end(), [](const auto& a, const auto& b) { return a.y < b.y; });
  double widest = 0;
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const double dx = sph::nearest_image(chain[k].x - chain[k - 1].x, length);
    const double gap = std::hypot(dx, chain[k].y - chain[k - 1].y) - 2 * chain[k].radius;
    widest = std::max(widest, gap / chain[k].radius);
  }
  return widest;
}

// A failure message as one table cell (no commas or line breaks).
std::string as_cell(std::string text) {
  for (char& ch : text)
    if (ch == ',' || ch == '\n' || ch == '|')
      ch = ';';
  return text;
}

// reference: the scene's published sigma* (Kang et al.: 2.704 at Mn = 0.16, 3.921 at 0.016);
// stokes: the Stokes chain's (NaN: none).
// OMP_WAIT_POLICY as this run has it: "openmp" where it is unset (OpenMP's own, as
// ./magchain run); sleeping threads cost the projection about 1.5 times its wall time.
std::string wait_policy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  return policy && *policy ? policy : "openmp";
}

std::vector<std::string> result_row(const TimeCase& c, const RunResult& r, double strain,
                                    double length, double reference, double stokes, bool quick) {
  const bool steady = !quick && r.completed;
  const double sigma = r.steady.sigma_star;
  const double wall_per_strain = strain > 0 ? r.wall_time_s / strain : 0.0;
  auto error_percent = [&](double against) {
    return steady && std::isfinite(against) ? ResultsTable::number(100 * (sigma / against - 1), 3)
                                            : "";
  };
  return {c.integration.name,
          ResultsTable::number(c.a_over_dp),
          ResultsTable::number(c.mason),
          std::to_string(r.particles),
          ResultsTable::number(r.time_step, 4),
          ResultsTable::number(strain > 0 ? r.sub_steps / strain : 0.0, 5),
          ResultsTable::number(wall_per_strain, 4),
          steady ? ResultsTable::number(sigma, 5) : "",
          error_percent(reference),
          std::isfinite(stokes) ? ResultsTable::number(stokes, 6) : "",
          error_percent(stokes),
          ResultsTable::number(r.wall_time_s > 0 ? r.magnetic_time_s / r.wall_time_s : 0.0, 3),
          ResultsTable::number(strain, 4),
          std::to_string(r.sub_steps), // the SPH steps, sub-steps included
          ResultsTable::number(r.wall_time_s, 4),
          ResultsTable::number(widest_chain_gap(r, length), 3),
          r.completed ? (quick ? "window" : (r.steady.settled ? "steady" : "not steady"))
                      : "stopped: " + as_cell(r.failure),
          wait_policy(),
          quick ? "1" : "0"};
}

int run_time_to_solution(const StudyOptions& options) {
  std::vector<TimeCase> cases;
  for (double r : {6.0, 9.0, 12.5, 18.75})
    for (const Integration& integration : time_integrations()) {
      // to the steady state, the explicit step stops at a/dp = 9 (a/dp = 18.75: about 5e5
      // steps per strain)
      if (!options.quick && integration.name == "explicit" && r > 9)
        continue;
      // backward Euler with the projection: its cost is Crank-Nicolson's; to the steady
      // state at a/dp = 6 only, where it comes apart (docs/limitations.md)
      if (integration.name == "projection-backward-euler" && (options.quick || r != 6))
        continue;
      if (integration.name == "implicit-summation") // a density variant, for chain-loads
        continue;
      // the wider film differs from projection-film only where the gap is a spacing or more
      if (integration.name == "projection-wide-film" && (options.quick || r != 18.75))
        continue;
      cases.push_back({integration, r});
    }
  // Below the fold of the Stokes chain (Mn = 0.14) and in the strong field (Mn = 0.016):
  // the baseline and the fast step at the paper's resolution, against the Stokes chain
  for (double mason : {0.14, 0.016})
    for (const char* name : {"implicit", "projection-two-level"})
      cases.push_back({time_integration(name), 18.75, mason});
  cases = select_cases(cases, options);
  ResultsTable table("time-to-solution",
                     {"variant", "a_over_dp", "mason_number", "particles", "dt", "steps_per_strain",
                      "wall_s_per_strain", "sigma_star", "error_percent", "stokes_sigma_star",
                      "stokes_error_percent", "magnetic_share", "strain", "steps", "wall_time_s",
                      "widest_gap_over_a", "status", "omp_wait_policy", "quick"});
  table.keep_other_cases({"variant", "a_over_dp", "mason_number"});
  std::vector<std::vector<std::string>> rows(cases.size());
  int failures = 0;
  const std::string command =
      std::string("./magchain verify time-to-solution") + (options.quick ? " --quick" : "");
  const std::string notes =
      "cases/table1_chain8.prm (N = 8, chi = 1, Mn = 0.16, FE magnetics) from the linear-shear "
      "start. Variants: explicit, the explicit viscous step (dt <= 0.0625 h^2/nu); implicit, "
      "backward Euler (sph/implicit_viscosity.h, dt from the acoustic CFL and the contact "
      "limit); crank-nicolson, theta = 1/2 with the cylinders solved with the fluid "
      "(SPH/body coupling = monolithic) and the explicit step's transport shift; projection, "
      "the incompressible step (sph/projection_step.h) with the Crank-Nicolson viscous step, "
      "the monolithic bodies and the implicit contact, dt = 0.25 h/U, Jacobi-preconditioned "
      "solves; projection-backward-euler: the same with backward Euler and the two-level "
      "preconditioners (full study, a/dp = 6 only); projection-two-level, the "
      "same with the coarse correction of sph/coarse_correction.h in both solves; "
      "projection-film, projection-backward-euler without the density-invariance term (SPH/"
      "pressure density relaxation = 0) and with the sub-grid film below one particle spacing "
      "(Lubrication/cutoff = 1); projection-wide-film, the same with the film below two "
      "spacings (Lubrication/cutoff = 2; a/dp = 18.75, full run only). Runs one "
      "after the other on 2 threads, on one machine. wall_s_per_strain: the run's wall time "
      "(set-up included) over the strain simulated. magnetic_share: the FE solves' share of "
      "the wall time. Quick rows (quick = 1) stop at gdot t = 0.1 (explicit from a/dp = 12.5: "
      "0.01) and compare only the cost; full rows run to the steady state (three successive "
      "0.5-strain windows within 2e-3, up to gdot t = 8): sigma* and its error against Kang "
      "et al. (2.704 at Mn = 0.16, 3.921 at 0.016). mason_number: the scene's 0.16, or 0.14 "
      "and 0.016 for implicit and projection-two-level at a/dp = 18.75; stokes_sigma_star: the "
      "steady free chain in Stokes flow with the same magnetics and contact "
      "(stokes-free-chain.csv; none at Mn = 0.16, past its fold), and the error against it. "
      "steps: the SPH steps, a divided grid step's sub-steps included. widest_gap_over_a: the "
      "widest surface gap between neighbours along the "
      "chain at the end over a (the contact range is a/18.75 = 0.053): a larger value says the "
      "chain came apart. omp_wait_policy: the run's OMP_WAIT_POLICY (openmp: unset, OpenMP's "
      "own, as ./magchain verify time-to-solution and ./magchain run leave it; passive: "
      "sleeping threads, about 1.5 times the projection's wall time).";
  auto write = [&] {
    ResultsTable partial = table;
    for (const auto& row : rows)
      if (!row.empty())
        partial.add_row(row);
    partial.write(options.results_directory, "Time to solution: the Table 1 chain", command, notes);
  };
  run_cases_in_parallel(
      cases.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const TimeCase& c = cases[k];
        const std::string directory =
            "build/verification/time-to-solution/" + c.label() + (options.quick ? "_quick" : "");
        std::vector<std::string> overrides = c.integration.overrides;
        overrides.push_back("SPH/particles per radius=" + ResultsTable::number(c.a_over_dp));
        overrides.push_back("Magnetics/Mason number=" + ResultsTable::number(c.mason));
        overrides.push_back("Output/directory=" + directory);
        if (options.quick)
          overrides.push_back("Time/end strain=" + ResultsTable::number(quick_strain(c)));
        const Scene scene = read_table1_scene(overrides);
        RunOptions run_options;
        run_options.print = true;
        const std::optional<Checkpoint> checkpoint =
            checkpoint_to_continue(directory, scene, "time-to-solution", c.label());
        if (checkpoint)
          run_options.resume = &*checkpoint;
        const RunResult result = simulate(scene, run_options);
        const double strain = result.steps * result.time_step * scene.flow.shear_rate_amplitude;
        std::lock_guard<std::mutex> lock(mutex);
        if (!result.completed) {
          ++failures;
          std::cerr << "time-to-solution: " << c.label() << " stopped: " << result.failure << "\n";
        }
        const double stokes = stokes_chain_sigma_star(
            options.results_directory, c.mason, scene.contact_range() / scene.particles.radius);
        rows[k] = result_row(c, result, strain, scene.domain.length, scene.reference_sigma_star(),
                             stokes, options.quick);
        std::cerr << "time-to-solution: " << c.label() << ": " << rows[k][6] << " wall s per strain"
                  << (options.quick ? "" : ", sigma* " + rows[k][7]) << "\n";
        write();
      },
      /*workers=*/1, // one run at a time on all cores (timings; gmsh and Trilinos are not
                     // re-entrant)
      [&](std::size_t k) { return cases[k].label(); });
  std::cerr << "wrote " << options.results_directory << "/time-to-solution.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("time-to-solution",
                 "Table 1 chain: wall time per strain and sigma* error of each time integration",
                 run_time_to_solution, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
