// The suspended cylinders inside the step: the loads that depend on their positions
// (contact, magnetic, sub-grid film), their Newton-Euler rows in the implicit viscous solve
// (SPH/body coupling = monolithic), the loads by origin after the fluid's rates, and their
// advance. The body coupling (partitioned or monolithic) is decided here, not in the loop.
#pragma once

#include "sph/contact_force.h"
#include "sph/implicit_viscosity.h"
#include "sph/lubrication_force.h"
#include "sph/wcsph_solver.h"
#include "src/magnetics/magnetic_coupling.h"
#include "src/run/chain_observer.h"
#include "src/run/channel_flow.h"
#include "src/run/simulation.h"

#include <deal.II/base/timer.h>

#include <array>
#include <string>
#include <vector>

namespace magchain {

class CylinderCoupling {
public:
  /// `average_end`: the end time of the run's load average (RunOptions::load_average_from).
  CylinderCoupling(const Scene& scene, const RunOptions& options, ChannelFlow& flow,
                   double time_step, double average_end, RunResult& result);

  std::size_t count() const { return count_; }
  /// The step the next position_loads() and body_loads() are for (the implicit contact's
  /// dt K, the coupling numbers, the work).
  void set_time_step(double dt) { dt_ = dt; }

  /// Loads at t_n that depend on the positions only: contact, magnetic (re-solved as the
  /// coupling decides), the film, the implicit contact; then the monolithic rows. A failed
  /// magnetic solve is returned as the step's problem.
  sph::StepProblem position_loads(double t, const std::vector<sph::RigidMotion>& motions,
                                  MagneticCoupling& magnetic, dealii::TimerOutput& timer,
                                  double& smallest_gap);
  /// After the fluid's rates: each cylinder's loads by origin, their sum for the update, the
  /// explicit coupling numbers and the energy budget; a cylinder that left the channel, a
  /// non-finite load or an overlap beyond a/2 is returned as the step's problem.
  /// `sample`: a step of the output grid, the steps the load averages are over (a divided
  /// step samples its first sub-step).
  sph::StepProblem body_loads(bool first_step_of_run, bool sample, double t,
                              const std::vector<sph::RigidMotion>& motions);
  /// Newton-Euler update over dt, the cylinders' boundary particles' displacements written
  /// into `displacements` (bodies from ChannelFlow::first_cylinder_body).
  void advance(double dt, std::vector<sph::RigidDisplacement>& displacements);
  /// The load averages (RunOptions::load_average_from) divided by their step counts.
  void finish_load_averages();

  const std::vector<CylinderLoads>& loads() const { return loads_; }
  const sph::ContactSummary& contact_summary() const { return contact_summary_; }
  double smallest_current_gap() const {
    return std::min(contact_summary_.min_pair_gap, contact_summary_.min_wall_gap);
  }
  /// x force of the films on the bottom and top walls [N/m].
  const std::array<double, 2>& film_wall_force() const { return film_wall_force_; }
  const std::vector<std::array<double, 2>>& initial_centers() const { return initial_centers_; }
  long film_steps() const { return film_steps_; }

private:
  void film_loads(const std::vector<sph::RigidMotion>& motions);
  void implicit_contact_load();
  void monolithic_rows();
  double traction_angular_velocity(std::size_t k,
                                   const std::vector<sph::RigidMotion>& motions) const;
  void record_coupling_numbers(bool first_step_of_run, std::size_t k, const sph::BodyLoad& hydro);
  void record_work(bool first_step_of_run, std::size_t k, const sph::RigidMotion& v);
  sph::StepProblem check_cylinder(std::size_t k) const;

  const Scene& scene_;
  const RunOptions& options_;
  ChannelFlow& flow_;
  RunResult& result_;
  double dt_;
  const std::size_t count_;
  const bool implicit_contact_; // Contact/implicit: the contact in the body update's R
  const bool monolithic_;       // SPH/body coupling = monolithic
  const double late_from_;      // start of the late half of the load average [s]
  long late_steps_ = 0;

  std::vector<std::array<double, 2>> centers_, initial_centers_, contact_;
  std::vector<CylinderLoads> loads_;
  std::vector<sph::Load> total_loads_;
  sph::ContactSummary contact_summary_;
  std::vector<sph::LubricatedGap> lubricated_gaps_;
  sph::LinearResistance film_load_;          // the sub-grid film, applied implicitly
  sph::LinearResistance body_implicit_load_; // Contact/implicit: film + linearised contact
  std::vector<double> body_velocities_;
  const std::vector<sph::Load>* magnetic_loads_ = nullptr;
  sph::ImplicitBodySystem implicit_bodies_;
  std::array<double, 2> film_wall_force_{{0.0, 0.0}};
  long film_steps_ = 0; // steps with at least one film
};

} // namespace magchain
