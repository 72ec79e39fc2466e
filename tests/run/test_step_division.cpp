// The divided grid step (CoupledRun::grid_step): where the fluid's measured speed or
// acceleration asks the projection for a shorter step than the scene's, the run takes
// sub-steps and keeps the output grid of the scene's dt; the weakly compressible steps stop.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "tests/run/quiet_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace magchain;

namespace {

Scene table1_scene(const std::vector<std::string>& overrides) {
  return read_scene(std::string(MAGCHAIN_SOURCE_DIR) + "/cases/table1_chain8.prm", overrides);
}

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
  return simulate(table1_scene(overrides), test::quiet());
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

TEST(StepDivision, WeaklyCompressibleStepStopsAtItsInstabilityInsteadOfDividing) {
  // The partitioned body update at Re_p = 0.000625 is unstable at the implicit step's dt
  // (dt (2 K a^2 + 2 pi eta a^2) / I > 2, docs/limitations.md): the run stops within a few
  // steps with a time-step collapse and never takes a sub-step.
  const RunResult r =
      simulate(table1_scene({"Magnetics/solver=none", "Magnetics/Mason number=0",
                             "Fluid/particle Reynolds number=0.000625", "SPH/viscous step=implicit",
                             "SPH/body coupling=partitioned", "Time/end strain=0.1"}),
               test::quiet());
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("time step collapse"), std::string::npos) << r.failure;
  EXPECT_LT(r.steps, 100);
  EXPECT_EQ(r.sub_steps, r.steps);
  EXPECT_EQ(r.largest_step_division, 1);
}
