// ./magchain verify couette [--quick]: start-up of plane Couette flow from rest (walls at
// -/+ U from t = 0) against its series solution, velocity-profile error over time, and
// the steady wall stress sigma* = sigma / (eta0 gdot0) against 1.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/newtonian_shear.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <iostream>

namespace magchain::verification {
namespace {

int run_couette(const StudyOptions& options) {
  const std::vector<int> resolutions =
      options.quick ? std::vector<int>{20, 40} : std::vector<int>{25, 50, 100};
  const double H = 0.025, gdot0 = 0.8, U = 0.5 * gdot0 * H;
  const double reynolds = 0.5; // rho = 1 kg/m^3, nu = 1e-3 m^2/s
  const double nu = gdot0 * H * H / reynolds;
  const double viscous_time = H * H / nu; // 0.625 s
  const std::vector<double> fractions = {0.01, 0.03, 0.1, 0.3, 1.0};
  std::vector<double> profile_times;
  for (double f : fractions)
    profile_times.push_back(f * viscous_time);

  ResultsTable table("couette", {"H_over_dp", "t_over_viscous_time", "quantity", "computed",
                                 "reference", "error", "wall_time_s", "quick"});
  std::vector<std::vector<std::vector<std::string>>> rows(resolutions.size());
  int failures = 0;
  run_cases_in_parallel(resolutions.size(), [&](std::size_t k, std::mutex& mutex) {
    const int n = resolutions[k];
    const double dp = H / n;
    Scene scene = read_scene("cases/newtonian_saos.prm",
                             {"Flow/mode=steady", "Flow/initial velocity=rest",
                              "Fluid/Reynolds number=" + ResultsTable::number(reynolds, 12),
                              "SPH/particle spacing=" + ResultsTable::number(dp, 12),
                              "Domain/length=" + ResultsTable::number(10 * dp, 12),
                              "Time/end time=" + ResultsTable::number(1.6 * viscous_time, 12),
                              "Rheology/steady window strain=0.2", "Rheology/steady tolerance=1e-9",
                              "SPH/threads=1"});
    RunOptions run_options;
    run_options.profile_times = profile_times;
    std::vector<std::vector<double>> profiles;
    run_options.profiles = &profiles;
    const RunResult result = simulate_case(scene, run_options);
    std::lock_guard<std::mutex> lock(mutex);
    if (!result.completed) {
      ++failures;
      std::cerr << "couette: H/dp = " << n << " failed: " << result.failure << "\n";
      return;
    }
    for (std::size_t p = 0; p < profiles.size(); ++p) {
      const double t = result.profile_times[p];
      double max_error = 0, sum2 = 0;
      for (std::size_t r = 0; r < result.profile_y.size(); ++r) {
        const double exact = reference::couette_startup_velocity(result.profile_y[r], t, H, U, nu);
        const double e = std::abs(profiles[p][r] - exact) / U;
        max_error = std::max(max_error, e);
        sum2 += e * e;
      }
      const std::string tf = ResultsTable::number(t / viscous_time, 4);
      rows[k].push_back({std::to_string(n), tf, "max_error_over_U",
                         ResultsTable::number(max_error, 4), "0",
                         ResultsTable::number(max_error, 4),
                         ResultsTable::number(result.wall_time_s, 3), options.quick ? "1" : "0"});
      rows[k].push_back({std::to_string(n), tf, "rms_error_over_U",
                         ResultsTable::number(std::sqrt(sum2 / result.profile_y.size()), 4), "0",
                         ResultsTable::number(std::sqrt(sum2 / result.profile_y.size()), 4),
                         ResultsTable::number(result.wall_time_s, 3), options.quick ? "1" : "0"});
    }
    // Steady wall stress: mean over the last 0.2 strain (t from 1.44 to 1.6 viscous times).
    rows[k].push_back({std::to_string(n), "1.6", "sigma_star",
                       ResultsTable::number(result.steady.sigma_star, 6), "1",
                       ResultsTable::number(result.steady.sigma_star - 1, 3),
                       ResultsTable::number(result.wall_time_s, 3), options.quick ? "1" : "0"});
    std::cerr << "couette: H/dp = " << n << " done in " << result.wall_time_s
              << " s, sigma* = " << result.steady.sigma_star << "\n";
  });
  for (const auto& block : rows)
    for (const auto& row : block)
      table.add_row(row);
  table.write(options.results_directory, "Start-up of plane Couette flow",
              std::string("./magchain verify couette") + (options.quick ? " --quick" : ""),
              "Walls at -/+ U = 0.01 m/s from t = 0, fluid at rest, Re = 0.5 (nu = 1e-3 m^2/s), "
              "viscous time H^2/nu = 0.625 s. Profiles: mean u_x of each lattice row at the step "
              "nearest the listed time, against the series solution "
              "(verification/reference/newtonian_shear.h). sigma_star: mean wall stress over the "
              "last 0.2 strain divided by eta0 gdot0.");
  std::cerr << "wrote " << options.results_directory << "/couette.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration registration("couette",
                                     "start-up of plane Couette flow against the series solution",
                                     run_couette);

} // namespace
} // namespace magchain::verification
