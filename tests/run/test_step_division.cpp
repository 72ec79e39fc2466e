// The divided grid step (CoupledRun::grid_step): where the fluid's measured speed or
// acceleration asks for a shorter step than the scene's, the run takes sub-steps and keeps
// the output grid of the scene's dt.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "tests/run/quiet_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace magchain;

namespace {

// The Table 1 chain at Mn = 0.016, a/dp = 6, with the projection step, from the linear-shear
// start: the field closes the gaps at several times the wall speed.
RunResult projection_chain(const std::string& cfl, double end_strain) {
  const std::vector<std::string> overrides = {"Magnetics/Mason number=0.016",
                                              "SPH/viscous step=crank-nicolson",
                                              "SPH/pressure step=projection",
                                              "SPH/body coupling=monolithic",
                                              "Contact/implicit=true",
                                              "SPH/implicit viscous preconditioner=two-level",
                                              "SPH/pressure preconditioner=two-level",
                                              "SPH/CFL number=" + cfl,
                                              "Time/end strain=" + std::to_string(end_strain)};
  const Scene scene =
      read_scene(std::string(MAGCHAIN_SOURCE_DIR) + "/cases/table1_chain8.prm", overrides);
  return simulate(scene, test::quiet());
}

// Mean wall stress at strain s, linear between the rows around it.
double stress_at(const RunResult& r, double s) {
  for (std::size_t k = 1; k < r.strain.size(); ++k)
    if (r.strain[k] >= s) {
      const double w = (s - r.strain[k - 1]) / (r.strain[k] - r.strain[k - 1]);
      const double before = 0.5 * (r.sigma_bottom[k - 1] + r.sigma_top[k - 1]);
      const double after = 0.5 * (r.sigma_bottom[k] + r.sigma_top[k]);
      return before + w * (after - before);
    }
  return NAN;
}

} // namespace

TEST(StepDivision, DividedProjectionStepsFollowTheRunAtAQuarterOfTheStep) {
  // At the scene's CFL 0.25 the closing gaps divide the start-up steps; at CFL 1/16 the
  // constant step is short enough by itself. The stress histories agree within the start-up
  // transient's error at the coarse step (docs/method.md#the-divided-step).
  const double end_strain = 0.055;
  const RunResult divided = projection_chain("0.25", end_strain);
  ASSERT_TRUE(divided.completed) << divided.failure;
  EXPECT_GT(divided.largest_step_division, 1);
  EXPECT_GT(divided.sub_steps, divided.steps);
  // the grid is the scene's: steps of time_step up to the end strain
  EXPECT_NEAR(divided.steps * divided.time_step, divided.end_time, divided.time_step);
  const RunResult fine = projection_chain("0.0625", end_strain);
  ASSERT_TRUE(fine.completed) << fine.failure;
  for (const double s : {0.02, 0.03, 0.04, 0.05}) {
    const double reference = stress_at(fine, s);
    EXPECT_NEAR(stress_at(divided, s), reference, 0.04 * std::abs(reference)) << "strain " << s;
  }
}
