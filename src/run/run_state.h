// What the step loop carries from one step to the next, besides the solver's, the cylinders'
// and the magnetic coupling's own state: the step counters, the wall-stress rows with their
// open bin, and the smallest gap seen. A checkpoint embeds it whole.
#pragma once

#include <cmath>
#include <vector>

namespace magchain {

/// The wall-stress rows of stress.csv: one per bin of Output/stress samples per period.
struct StressSeries {
  std::vector<double> time, strain, strain_rate, sigma_bottom, sigma_top;
  std::vector<double> mean_stress; // steady shear: the mean of both walls per row
};

/// The bin being filled: sums of t and of both walls' stress over `count` steps.
struct StressBin {
  double time = 0, bottom = 0, top = 0;
  long count = 0;
};

struct LoopState {
  long step = 0;          // the next step of the output grid to run
  long sub_steps = 0;     // SPH steps taken: the grid's steps and their sub-steps
  long step_division = 1; // sub-steps of the last grid step (the force condition's)
  long largest_step_division = 1;
  StressSeries stress;
  StressBin bin;
  double smallest_gap = INFINITY; // smallest surface gap seen (pairs and walls) [m]
};

} // namespace magchain
