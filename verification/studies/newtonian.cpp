// ./magchain verify newtonian [--quick]: Newtonian SAOS (paper, section 3 and Appendix A),
// H = 0.025 m, gdot0 = 0.8 1/s, omega = 2 pi, Re changed through rho, at several
// resolutions H/dp: |G*|/(eta0 omega) and Psi against the exact solution.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/newtonian_shear.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace magchain::verification {
namespace {

struct NewtonianCase {
  double reynolds;
  int cells_across;                      // H/dp
  std::string viscous_step = "explicit"; // SPH/viscous step, "+projection": with the projection
  std::string label() const {            // re0.5_n20_explicit etc., for --only
    return "re" + ResultsTable::number(reynolds) + "_n" + std::to_string(cells_across) + "_" +
           viscous_step;
  }
};

int run_newtonian(const StudyOptions& options) {
  std::vector<NewtonianCase> cases;
  if (options.quick) {
    cases = {{5e-4, 10}, {0.05, 20}, {0.5, 20}, {0.5, 40}, {5, 20}, {5, 40}};
    // the implicit viscous steps: dt from the acoustic CFL limit alone
    for (const char* step : {"implicit", "crank-nicolson"})
      for (auto [re, n] : {std::pair{5e-4, 10}, {5e-4, 20}, {0.05, 20}, {0.5, 20}, {5.0, 20}})
        cases.push_back({re, n, step});
    for (const char* step : {"implicit+projection", "crank-nicolson+projection"})
      for (auto [re, n] : {std::pair{0.05, 20}, {0.5, 20}, {5.0, 20}, {0.5, 50}, {5.0, 50}})
        cases.push_back({re, n, step});
  } else {
    // Re = 5e-4 costs (H/dp)^2 / Re steps per period with the explicit viscous step:
    // 4 M steps per period at H/dp = 20, so it stops there.
    cases = {{5e-4, 10}, {5e-4, 20}};
    for (double re : {0.05, 0.5, 5.0})
      for (int n : {25, 50, 100})
        cases.push_back({re, n});
    for (const char* step : {"implicit", "crank-nicolson"}) {
      for (int n : {10, 20, 40})
        cases.push_back({5e-4, n, step});
      for (double re : {0.05, 0.5, 5.0})
        for (int n : {25, 50, 100})
          cases.push_back({re, n, step});
    }
    for (const char* step : {"implicit+projection", "crank-nicolson+projection"})
      for (double re : {0.05, 0.5, 5.0})
        for (int n : {25, 50, 100})
          cases.push_back({re, n, step});
  }
  cases = select_cases(cases, options);
  const std::string source = "cases/newtonian_saos.prm";
  const double H = 0.025, gdot0 = 0.8, omega = 2 * M_PI, eta = 1e-3;

  ResultsTable table("newtonian",
                     {"re", "H_over_dp", "viscous_step", "particles", "steps", "G_abs_norm",
                      "G_abs_norm_exact", "G_rel_error", "psi_deg", "psi_exact_deg",
                      "psi_error_deg", "third_harmonic_ratio", "wall_time_s", "quick"});
  table.keep_other_cases({"re", "H_over_dp", "viscous_step"});
  std::vector<std::vector<std::string>> rows(cases.size());
  std::vector<bool> done(cases.size(), false);
  int failures = 0;
  const std::string command =
      std::string("./magchain verify newtonian") + (options.quick ? " --quick" : "");
  const std::string notes =
      "SPH: Wendland C2, h = 1.3 dp, corrected Morris viscosity, Adami walls, linear EOS with "
      "c from Morris et al. (1997), start from the "
      "linear shear profile; L = 10 dp (the flow is one-dimensional). Harmonic fit of the mean "
      "wall stress over the last period (2 periods simulated for Re = 5, 1.25 otherwise). "
      "Exact: verification/reference/newtonian_shear.h (Appendix A). viscous_step: explicit, "
      "dt <= min(0.25 h/(c + U0), 0.125 h^2/nu); implicit, the backward-Euler viscous step, "
      "crank-nicolson, the trapezoidal one (sph/implicit_viscosity.h), both with "
      "dt <= 0.25 h/(c + U0) alone; +projection: with the incompressible pressure projection "
      "(sph/projection_step.h, SPH/pressure step = projection) and dt <= 0.25 h/U0.";

  const auto run_case = [&](std::size_t k, std::mutex& mutex) {
    const auto& c = cases[k];
    const double dp = H / c.cells_across;
    const double periods = c.reynolds >= 5 ? 2.0 : 1.25;
    std::ostringstream spacing, length;
    spacing.precision(12);
    length.precision(12);
    spacing << dp;
    length << 10 * dp;
    const std::size_t plus = c.viscous_step.find("+projection");
    const bool projection = plus != std::string::npos;
    Scene scene = read_scene(
        source,
        {"Fluid/Reynolds number=" + ResultsTable::number(c.reynolds, 12),
         "SPH/particle spacing=" + spacing.str(), "Domain/length=" + length.str(),
         "Time/periods=" + ResultsTable::number(periods), "Rheology/analysis periods=1",
         "SPH/threads=1", "SPH/viscous step=" + c.viscous_step.substr(0, plus),
         std::string("SPH/pressure step=") + (projection ? "projection" : "equation of state")});
    RunOptions run_options;
    const RunResult result = simulate_case(scene, run_options);
    const double rho = c.reynolds * eta / (gdot0 * H * H);
    const reference::NewtonianOscillatoryShear exact(rho, eta, H, 0.5 * gdot0 * H, omega);
    const double g_norm = result.rheology.modulus / (eta * omega);
    const double g_exact = exact.modulus() / (eta * omega);
    const double psi_exact = exact.phase_angle() * 180 / M_PI;
    std::lock_guard<std::mutex> lock(mutex);
    if (!result.completed) {
      ++failures;
      std::cerr << "newtonian: Re = " << c.reynolds << ", H/dp = " << c.cells_across
                << " failed: " << result.failure << "\n";
    }
    rows[k] = {ResultsTable::number(c.reynolds),
               std::to_string(c.cells_across),
               c.viscous_step,
               std::to_string(result.particles),
               std::to_string(result.steps),
               ResultsTable::number(g_norm, 7),
               ResultsTable::number(g_exact, 7),
               ResultsTable::number(g_norm / g_exact - 1, 3),
               ResultsTable::number(result.rheology.phase_angle_deg, 7),
               ResultsTable::number(psi_exact, 7),
               ResultsTable::number(result.rheology.phase_angle_deg - psi_exact, 3),
               ResultsTable::number(result.rheology.third_harmonic_ratio, 2),
               ResultsTable::number(result.wall_time_s, 3),
               options.quick ? "1" : "0"};
    done[k] = true;
    std::cerr << "newtonian: Re = " << c.reynolds << ", H/dp = " << c.cells_across
              << ": |G*|/(eta w) = " << g_norm << " (exact " << g_exact
              << "), Psi = " << result.rheology.phase_angle_deg << " (exact " << psi_exact << "), "
              << result.wall_time_s << " s\n";
    // Keep what is finished on disk.
    ResultsTable partial = table;
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (done[r])
        partial.add_row(rows[r]);
    partial.write(options.results_directory, "Newtonian fluid under oscillatory shear", command,
                  notes);
  };
  run_cases_in_parallel(cases.size(), run_case, 0, [&](std::size_t k) { return cases[k].label(); });
  for (const auto& row : rows)
    table.add_row(row);
  table.write(options.results_directory, "Newtonian fluid under oscillatory shear", command, notes);
  std::cerr << "wrote " << options.results_directory << "/newtonian.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("newtonian",
                 "Newtonian SAOS at Re = 5e-4 .. 5 and three resolutions against Appendix A",
                 run_newtonian, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
