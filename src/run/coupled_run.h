// The coupled run as an object of named stages, like the run() of deal.II's step-6:
//
//   setup()                      the field at the initial positions, the channel, outputs
//   resume()                     the state of a checkpoint (one assignment of LoopState)
//   for each step of the output grid (grid_step(): one SPH step, or with the projection
//   sub-steps where the last rates ask for a shorter one):
//     cylinders_.position_loads  contact, magnetic, film (the positions at t_n)
//     fluid_rates()              the SPH rates (the time-integration variant is the solver's)
//     cylinders_.body_loads      each cylinder's loads by origin
//     check_time_step()          the force condition against the step
//     observe()                  wall stress, chain, profiles, snapshots (grid points only)
//     advance()                  cylinders and fluid to t_{n+1}
//     after_step()               progress, attached observers, checkpoints
//   finish()                     the last snapshot, rheology and summary.json
#pragma once

#include "src/magnetics/magnetic_coupling.h"
#include "src/run/chain_observer.h"
#include "src/run/channel_flow.h"
#include "src/run/cylinder_coupling.h"
#include "src/run/output.h"
#include "src/run/progress.h"
#include "src/run/run_state.h"
#include "src/run/simulation.h"

#include <deal.II/base/timer.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace magchain {

/// Mean fluid velocity u_x per lattice row (the 1D profile of a shear flow).
void velocity_profile(const sph::ParticleArrays& p, const sph::LatticeInfo& lattice,
                      std::vector<double>& y, std::vector<double>& u);

class CoupledRun {
public:
  CoupledRun(const Scene& scene, const RunOptions& options);
  /// Runs to the end time, the steady state or the first problem.
  RunResult run();

private:
  void setup();
  void print_header() const;
  void open_outputs();
  void resume(const Checkpoint& checkpoint);
  void reserve_stress_rows();

  sph::StepProblem grid_step(long step, double t);
  long step_division(double span) const;
  sph::StepProblem step(long step, double t, double dt, bool grid_point);
  sph::StepProblem fluid_rates(bool first_of_run, double dt);
  sph::StepProblem check_time_step(double dt) const;
  void observe(long step, double t);
  void close_stress_bin(double t);
  sph::StepProblem advance(double t, double dt);
  bool after_step(long step, double t);
  void write_state(long next_step);

  void finish(double t_final);
  JsonObject summary(double t_final, const std::vector<double>& sigma);
  void cylinder_summary(JsonObject& summary);
  void oscillatory_summary(JsonObject& summary, double t_final, const std::vector<double>& sigma);
  void steady_summary(JsonObject& summary) const;
  double elapsed_wall_time_s() const;

  const Scene& scene_;
  const RunOptions& options_;
  std::ostream& log_;
  const std::chrono::steady_clock::time_point wall_start_;
  const double earlier_wall_time_s_; // of the parts before a --resume
  RunResult result_;
  dealii::TimerOutput timer_;
  MagneticCoupling magnetic_;
  ChannelFlow flow_;
  double dt_ = 0; // the scene's step: the output grid's spacing
  // More sub-steps than this and the projection's step nears the acoustic one it replaces
  // (docs/performance.md).
  static constexpr long max_step_division = 32;
  long total_steps_ = 0;
  std::string directory_;
  std::optional<CylinderCoupling> cylinders_;
  LoopState loop_;

  // outputs and observers
  std::unique_ptr<ParticleSnapshotWriter> snapshots_;
  std::ofstream stress_csv_;
  ChainObserver chain_observer_;
  std::optional<ProgressReporter> progress_;
  long steps_per_bin_ = 1, steps_per_snapshot_ = 0;
  std::size_t expected_rows_ = 0, next_profile_ = 0;
  long first_step_of_run_ = 0;
  std::chrono::steady_clock::time_point last_checkpoint_;

  // the step's wall motions and displacements (bodies: walls, then cylinders)
  std::vector<sph::RigidMotion> motions_;
  std::vector<sph::RigidDisplacement> displacements_;
};

} // namespace magchain
