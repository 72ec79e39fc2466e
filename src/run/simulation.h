// The coupled run: SPH fluid in the sheared channel (+ cylinders and magnetics as the
// scene asks), observers, rheology, outputs. One call of run_simulation() is one
// `magchain run`; simulate() is the same for drivers that want the numbers back. The run's
// stages are in coupled_run.h.
#pragma once

#include "src/input/scene.h"
#include "src/run/chain_observer.h"
#include "src/run/checkpoint.h"
#include "src/run/rheology.h"

#include <string>
#include <vector>

namespace magchain {

struct RunResult {
  bool completed = false;         // reached the end time (or the steady state)
  std::string failure;            // why it stopped early (instability), empty otherwise
  long steps = 0;                 // steps of the output grid, each time_step long
  long sub_steps = 0;             // SPH steps taken (a grid step divided by the force condition)
  long largest_step_division = 1; // most sub-steps in one grid step
  std::size_t particles = 0;
  std::size_t fluid_particles = 0;
  double time_step = 0;
  double speed_of_sound = 0;
  double end_time = 0;
  double wall_time_s = 0;
  // stress.csv columns
  std::vector<double> time, strain, strain_rate, sigma_bottom, sigma_top;
  // SAOS
  OscillatoryRheology rheology; // from the mean of bottom and top wall stresses
  HarmonicFit fit;
  // steady
  SteadyShearResult steady;
  // velocity profile u(y) at the end (fluid, binned by lattice row)
  std::vector<double> profile_y, profile_u;
  std::vector<double> profile_times; // when the RunOptions::profiles were taken [s]
  // Cylinders (when the scene has them): final state and chain shape.
  std::vector<sph::RigidCylinder> cylinders;
  ChainShape chain;
  double smallest_gap = 0; // smallest surface gap seen (pairs and walls) [m]
  // Explicit body-coupling numbers dt 2 K a^2 / I (rotation) and dt 2 K / m (translation),
  // K = BodyLoad::viscous_coupling: at the first step and the largest seen.
  double rotational_coupling_initial = 0, rotational_coupling_max = 0;
  double translational_coupling_max = 0;
  double viscous_number_initial = 0, viscous_number_max = 0; // dt x max_viscous_rate
  // implicit viscous step: conjugate-gradient iterations per step, largest final residual
  long implicit_viscous_iterations = 0;
  unsigned int implicit_viscous_iterations_max = 0;
  double implicit_viscous_residual_max = 0;
  long implicit_viscous_steps = 0;
  // projection step: pressure conjugate-gradient iterations, largest final residual
  long pressure_iterations = 0;
  unsigned int pressure_iterations_max = 0;
  double pressure_residual_max = 0;
  double density_variation_max = 0; // largest |rho/rho0 - 1| of the fluid (sampled per bin)
  // RunOptions::load_average_from >= 0: per cylinder, the mean hydrodynamic load (pair forces
  // + traction correction, as integrated) over the steps with t >= load_average_from, and over
  // the last half of that window (their difference shows whether the load has settled).
  std::vector<sph::Load> hydrodynamic_mean, hydrodynamic_mean_late;
  std::vector<double> rotation_rate_mean; // per cylinder, the mean Omega of those steps [1/s]
  long hydrodynamic_mean_steps = 0;
  // Energy budget of the free cylinders over this run (not carried over a --resume): the
  // work sum_n dt (F^n . V^n + T^n Omega^n) of each load [J/m], and the kinetic energy at the
  // first and the last step; the works add up to its change (to the time discretisation).
  struct BodyWork {
    double hydrodynamic = 0, magnetic = 0, contact = 0, film = 0;
    double kinetic_initial = 0, kinetic_final = 0;
  } body_work;
  long magnetic_solves = 0;    // field solves (the rest of the steps held the forces)
  double magnetic_time_s = 0;  // wall time in the magnetic solver
  std::string magnetic_method; // e.g. fe-volume, sph-ring
};

/// Watches a run from outside (drivers, tests), after every completed step.
class RunObserver {
public:
  virtual ~RunObserver() = default;
  /// Step `step` (counted from 0) has ended at time `time` [s]. Returns true to write a
  /// checkpoint now (with file outputs on). May throw to abandon the run like a killed
  /// process: no final outputs.
  virtual bool after_step(long step, double time) = 0;
};

struct RunOptions {
  bool write_files = true; // summary.json, stress.csv, snapshots
  bool print = true;       // header, progress and timing on stderr
  /// Times at which profile_u(y) is also recorded (couette verification).
  std::vector<double> profile_times;
  std::vector<std::vector<double>>* profiles = nullptr; // one per profile time
  /// Drivers: average the cylinders' hydrodynamic loads over t >= this [s] (< 0: none; not
  /// carried over a --resume).
  double load_average_from = -1;
  /// Continue from this checkpoint (its outputs are in scene.output.directory).
  const Checkpoint* resume = nullptr;
  /// Called after every step, in this order.
  std::vector<RunObserver*> observers;
};

RunResult simulate(const Scene& scene, const RunOptions& options = {});

/// Runs the scene with outputs in scene.output.directory (default output/<name>);
/// returns the process exit code (0, or 3 if the run went unstable).
int run_simulation(const Scene& scene, const RunOptions& options = {});
/// `magchain run --resume DIR`: continues the run whose checkpoint is DIR/checkpoint.h5.
int resume_simulation(const std::string& directory);

} // namespace magchain
