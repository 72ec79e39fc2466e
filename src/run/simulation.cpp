#include "src/run/simulation.h"

#include "src/run/coupled_run.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace magchain {

RunResult simulate(const Scene& scene, const RunOptions& options) {
  CoupledRun run(scene, options);
  return run.run();
}

int resume_simulation(const std::string& directory) {
  const Checkpoint checkpoint = read_checkpoint(directory);
  Scene scene =
      read_scene_from_string(checkpoint.scene_text, checkpoint.overrides, checkpoint.scene_name);
  scene.output.directory = directory;
  RunOptions options;
  options.resume = &checkpoint;
  return run_simulation(scene, options);
}

namespace {
// The scene's published sigma* at its Mason number, if it has one, and the run's error.
void print_reference_comparison(const Scene& scene, double sigma_star) {
  const double reference = scene.reference_sigma_star();
  if (std::isnan(reference))
    return;
  std::ostringstream line;
  line << (scene.rheology.reference_source.empty() ? std::string("reference")
                                                   : scene.rheology.reference_source)
       << ": sigma* = " << reference << " at Mn = " << scene.dimensionless().mason << "; this run "
       << std::fixed << std::setprecision(3) << std::showpos << 100 * (sigma_star / reference - 1)
       << " %";
  std::cerr << line.str() << "\n";
}
} // namespace

int run_simulation(const Scene& scene, const RunOptions& options) {
  const RunResult result = simulate(scene, options);
  if (!result.completed) {
    std::cerr << "magchain: run stopped: " << result.failure << "\n";
    return 3;
  }
  if (scene.flow.mode == FlowMode::saos)
    std::cerr << "|G*| = " << result.rheology.modulus
              << " Pa, Psi = " << result.rheology.phase_angle_deg << " deg\n";
  if (scene.flow.mode == FlowMode::steady)
    std::cerr << "sigma* = " << result.steady.sigma_star << " (previous window "
              << result.steady.previous_window << ", steady "
              << (result.steady.settled ? "yes" : "no") << ")"
              << (result.cylinders.empty()
                      ? std::string()
                      : ", chain tilt " + std::to_string(result.chain.tilt_deg) + " deg")
              << "\n";
  if (scene.flow.mode == FlowMode::steady && result.steady.sigma_star != 0)
    print_reference_comparison(scene, result.steady.sigma_star);
  return 0;
}

} // namespace magchain
