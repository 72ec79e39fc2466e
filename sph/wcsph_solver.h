// Weakly compressible SPH solver for a fluid between rigid boundary bodies, periodic in x.
// Time integration: leap-frog (kick-drift), one neighbour pass per step:
//   v^n = v^{n-1/2} + dt/2 a^{n-1},  rho^n = rho^{n-1/2} + dt/2 (drho/dt)^{n-1}   (predict)
//   a^n, (drho/dt)^n from (x^n, v^n, rho^n)                                      (evaluate)
//   v^{n+1/2} = v^{n-1/2} + dt a^n, rho^{n+1/2} = rho^{n-1/2} + dt (drho/dt)^n,
//   x^{n+1} = x^n + dt v^{n+1/2}                                                   (advance)
// With the transport velocity (fluid_forces.h) the particles move with
//   v~^{n+1/2} = v^{n+1/2} + dt/2 b^n,  x^{n+1} = x^n + dt v~^{n+1/2}
// (the velocity-Verlet form of Adami, Hu & Adams 2013, section 3.3). With the summed density
// (FluidModel::summation_density) rho^n comes from the positions x^n instead.
// Boundary particles move rigidly with their body (displacements given by the caller).
#pragma once

#include "cell_list.h"
#include "equation_of_state.h"
#include "fluid_forces.h"
#include "implicit_viscosity.h"
#include "kernel.h"
#include "particle_system.h"
#include "projection_step.h"
#include "rigid_boundary.h"

#include <string>
#include <variant>
#include <vector>

namespace magchain::sph {

struct FluidModel {
  double rest_density = 1000;                // rho0 [kg/m^3]
  double viscosity = 1e-3;                   // eta0 [Pa s]
  double speed_of_sound = 1;                 // c [m/s]
  double background_pressure = 0;            // p_b [Pa], in the equation of state
  double transport_pressure = 0;             // p_t [Pa] of the transport velocity; 0 = off
  double transport_shift_time = 0;           // tau of its shift dv~ = tau/2 b [s]; 0 = the step
  double body_force_x = 0, body_force_y = 0; // g [m/s^2]
  bool corrected_viscosity = true;           // second-moment corrected Morris operator
  bool implicit_viscosity = false;           // implicit viscous step (implicit_viscosity.h)
  double implicit_viscous_theta = 1;         // its theta: 1 backward Euler, 1/2 Crank-Nicolson
  double implicit_viscous_tolerance = 1e-8;  // BiCGSTAB relative residual
  bool implicit_viscous_two_level = false;   // its preconditioner: Jacobi + coarse correction
  // Pressure projection (projection_step.h) instead of the equation of state; needs the
  // implicit viscous step. The density is then rho0 and speed_of_sound plays no part.
  bool projection = false;
  double projection_tolerance = 1e-6;          // conjugate-gradient relative residual
  double projection_density_relaxation = 0.05; // alpha of the density-invariance term
  // The step alpha is per [s] (0: each step's own): a shorter step relaxes alpha dt / dt_alpha,
  // so that the relaxation rate alpha / dt_alpha does not depend on a divided step's sub-steps
  double projection_relaxation_step = 0;
  bool projection_incremental = true; // p^n in the predictor (else p solved whole)
  PressurePreconditioner projection_preconditioner = PressurePreconditioner::jacobi;
  // Density by summation, rho_i = m_i sum_j W_ij / S over fluid and boundary particles, with
  // S = V sum_lattice W of the square lattice of spacing sqrt(V) the run starts from, so that
  // the rest state has rho0 (Adami, Hu & Adams 2013). Else the continuity equation.
  bool summation_density = false;
};

struct SolverGeometry {
  double length = 0;           // periodic length L [m]
  double y_min = 0, y_max = 0; // extent of all particles, boundaries included [m]
  double smoothing_length = 0; // h [m]
  Kernel kernel = Kernel::wendland_c2;
};

/// Why a step could not be completed.
struct StepProblem {
  bool ok = true;
  std::string message; // where and what, for the user
};

class WCSPHSolver {
public:
  WCSPHSolver(ParticleArrays particles, const FluidModel& fluid, const SolverGeometry& geometry,
              std::size_t boundary_bodies);

  /// Evaluates the rates at the current positions with the bodies moving as `motions`
  /// (one per body); returns the fluid's load on each body. Call once per step, then advance().
  /// With the implicit viscous step the viscous rate depends on the step: set_time_step()
  /// first, and advance() must use that step.
  StepProblem evaluate(const std::vector<RigidMotion>& motions);
  /// Advances fluid and boundary particles by dt (rigid displacement per body).
  StepProblem advance(double dt, const std::vector<RigidDisplacement>& displacements,
                      const std::vector<RigidMotion>& motions_before);

  void set_time_step(double dt) { planned_dt_ = dt; }
  /// Bodies whose velocities the implicit viscous step solves with the fluid's (monolithic
  /// coupling, implicit_viscosity.h); nullptr: none. Read at every evaluate(), which writes
  /// their new velocities into it.
  void set_implicit_bodies(ImplicitBodySystem* bodies) { implicit_bodies_ = bodies; }
  /// The implicit viscous solve of the last evaluate() (iterations 0 with the explicit step).
  const ImplicitViscousSummary& last_implicit_viscous_step() const { return implicit_summary_; }
  /// The pressure solve of the last evaluate() (FluidModel::projection).
  const ProjectionSummary& last_projection() const { return projection_summary_; }
  /// p^n of the projection step, in the particles' current order (boundary particles: 0).
  const std::vector<double>& projection_pressure() const { return projection_.pressure(); }
  const std::vector<BodyLoad>& body_loads() const { return loads_; }
  const FluidRateSummary& last_rates() const { return rates_; }
  const ParticleArrays& particles() const { return particles_; }
  ParticleArrays& particles() { return particles_; }
  const CellList& cells() const { return cells_; }
  const FluidModel& fluid() const { return fluid_; }
  const SolverGeometry& geometry() const { return geometry_; }
  double kernel_support() const;
  std::size_t fluid_count() const { return fluid_count_; }
  /// Largest stable time step: acoustic CFL, viscous and force conditions.
  double stable_time_step(double cfl, double viscous_factor) const;
  /// The force condition alone, dt <= 0.25 sqrt(h / |a|max) (infinite before any rates);
  /// with the projection |a| of the explicit terms only (body force, transport velocity).
  double force_time_step() const;
  /// The advection CFL on the last rates' largest fluid speed, cfl h / |v|max (infinite at
  /// rest): the projection's step limit.
  double advection_time_step(double cfl) const;
  /// Integrator state besides the particles (checkpoints): first step still to come, last dt.
  bool first_step() const { return first_step_; }
  double last_time_step() const { return last_dt_; }
  void restore_integrator(bool first_step, double last_dt) {
    first_step_ = first_step;
    last_dt_ = last_dt;
  }
  /// The projection's p^n and last dp (empty without the projection step), for checkpoints.
  const PressureProjection& projection() const { return projection_; }
  void restore_projection(std::vector<double> pressure, std::vector<double> increment) {
    projection_.restore(std::move(pressure), std::move(increment));
  }

private:
  void sort_particles();
  template <typename KernelType>
  void predict_incompressible(const KernelType& kernel, const std::vector<RigidMotion>& motions);
  template <typename KernelType>
  StepProblem evaluate_with(const KernelType& kernel, const std::vector<RigidMotion>& motions);

  ParticleArrays particles_;
  ParticleState scratch_; // the re-sort's buffer
  CellList cells_;
  std::vector<std::uint32_t> order_;
  FluidModel fluid_;
  SolverGeometry geometry_;
  LinearEquationOfState eos_;
  std::vector<BodyLoad> loads_;
  std::vector<BodyLoad> load_scratch_;
  FluidRateSummary rates_;
  std::size_t fluid_count_ = 0;
  double lattice_kernel_sum_ = 1; // S of FluidModel::summation_density
  bool first_step_ = true;
  double last_dt_ = 0;
  double planned_dt_ = 0;
  ImplicitViscousStep implicit_viscosity_;
  ImplicitViscousSummary implicit_summary_;
  ImplicitBodySystem* implicit_bodies_ = nullptr;
  PressureProjection projection_;
  ProjectionSummary projection_summary_;
};

} // namespace magchain::sph
