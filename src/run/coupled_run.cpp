#include "src/run/coupled_run.h"

#include "src/input/input_error.h"
#include "src/run/run_messages.h"

#include <deal.II/base/multithread_info.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace magchain {

namespace {

std::string output_directory(const Scene& scene) {
  return scene.output.directory.empty() ? "output/" + scene.name : scene.output.directory;
}

const char* mode_name(FlowMode mode) {
  return mode == FlowMode::saos ? "saos" : mode == FlowMode::steady ? "steady" : "rest";
}

// The scene checked for a run, with its thread limit applied (OpenMP and the FE solver's tasks).
const Scene& prepared(const Scene& scene) {
  if (scene.domain.type != DomainType::channel)
    throw InputError("Domain/type: `magchain run` simulates the channel; free space is for "
                     "`magchain forces`");
  if (scene.particles.count() > 0 && scene.magnetics.applied_field > 0 &&
      scene.magnetics.solver == MagneticSolverKind::none)
    throw InputError("Magnetics/solver: the scene applies a field to its cylinders; choose fe "
                     "or sph (or set Magnetics/applied field = 0)");
  if (scene.sph.threads > 0) {
    omp_set_num_threads(scene.sph.threads);
    dealii::MultithreadInfo::set_thread_limit(scene.sph.threads);
  }
  return scene;
}

// Duration of one stress row: a boxcar over a fixed time, which attenuates the fundamental by
// sinc(pi / samples) (< 1e-4 for 400 samples per period).
double stress_bin_duration(const Scene& scene) {
  return scene.flow.mode == FlowMode::saos
             ? 2.0 * M_PI / scene.flow.angular_frequency / scene.output.stress_samples_per_period
             : 1.0 / (scene.flow.shear_rate_amplitude * scene.output.stress_samples_per_period);
}

} // namespace

CoupledRun::CoupledRun(const Scene& scene, const RunOptions& options)
    : scene_(prepared(scene)), options_(options), log_(std::cerr),
      wall_start_(std::chrono::steady_clock::now()),
      earlier_wall_time_s_(options.resume ? options.resume->elapsed_wall_time_s : 0.0),
      timer_(std::cerr, options.print ? dealii::TimerOutput::summary : dealii::TimerOutput::never,
             dealii::TimerOutput::wall_times),
      magnetic_(scene), directory_(output_directory(scene)) {
  setup();
}

// The field at the initial positions first: its forces may enter the speed of sound (Morris et
// al. 1997: c^2 >= |F| a / delta for a body force F per unit mass; off by default, SPH/magnetic
// loads in speed of sound). Then the channel, the outputs and the header.
void CoupledRun::setup() {
  if (options_.write_files && !options_.resume && magnetic_.active()) {
    std::filesystem::create_directories(directory_);
    magnetic_.open_solve_log(directory_); // from the first solve (resume appends)
  }
  double magnetic_acceleration = 0;
  if (magnetic_.active()) {
    dealii::TimerOutput::Scope scope(timer_, magnetic_stage_name(magnetic_));
    const double mass =
        scene_.cylinder_density() * M_PI * scene_.particles.radius * scene_.particles.radius;
    for (const auto& load : magnetic_.loads(scene_.particles.centers))
      magnetic_acceleration =
          std::max(magnetic_acceleration, std::hypot(load.force_x, load.force_y) / mass);
  }
  {
    dealii::TimerOutput::Scope scope(timer_, "setup");
    flow_ = build_channel_flow(
        scene_, scene_.sph.magnetic_loads_in_speed_of_sound ? magnetic_acceleration : 0.0);
  }
  dt_ = flow_.time_step;
  const double end_time = scene_.end_time();
  total_steps_ = static_cast<long>(std::ceil(end_time / dt_ - 1e-9));
  if (scene_.time.max_steps > 0)
    total_steps_ = std::min(total_steps_, scene_.time.max_steps);
  result_.particles = flow_.solver->particles().size();
  result_.fluid_particles = flow_.solver->fluid_count();
  result_.time_step = dt_;
  result_.speed_of_sound = flow_.speed_of_sound;
  result_.end_time = end_time;
  cylinders_.emplace(scene_, options_, flow_, dt_, total_steps_ * dt_, result_);
  if (options_.print)
    print_header();

  steps_per_bin_ = std::max(1L, std::lround(stress_bin_duration(scene_) / dt_));
  // The stress rows are reserved up front: no reallocation inside the step loop.
  expected_rows_ = static_cast<std::size_t>(total_steps_ / steps_per_bin_) + 2;
  steps_per_snapshot_ = scene_.output.snapshot_interval > 0
                            ? std::max(1L, std::lround(scene_.output.snapshot_interval / dt_))
                            : 0;
  open_outputs();
  if (options_.resume)
    resume(*options_.resume);
  reserve_stress_rows();
}

void CoupledRun::print_header() const {
  const DimensionlessNumbers numbers = scene_.dimensionless();
  const sph::FluidModel& fluid = flow_.solver->fluid();
  log_ << "magchain run " << scene_.name << ": " << mode_name(scene_.flow.mode)
       << ", H = " << scene_.domain.height << " m, L = " << scene_.domain.length
       << " m, dp = " << flow_.spacing << " m (H/dp = " << flow_.lattice.cells_y << ")\n"
       << "  Re = " << numbers.reynolds << ", Re_p = " << numbers.particle_reynolds
       << ", Mn = " << numbers.mason << ", gamma0 = " << numbers.strain_amplitude << "\n"
       << "  particles: " << result_.particles << " (" << result_.fluid_particles
       << " fluid), c = " << flow_.speed_of_sound << " m/s, dt = " << dt_
       << " s, steps = " << total_steps_ << ", threads = " << omp_get_max_threads() << "\n";
  const double shift_time = fluid.transport_shift_time; // 0: the step
  if (fluid.transport_pressure > 0)
    log_ << "  transport velocity: p_t = " << fluid.transport_pressure << " Pa ("
         << scene_.sph.transport_pressure
         << " rho c_flow^2, c_flow = " << flow_.transport_speed_of_sound << " m/s), shift time "
         << (shift_time > 0 ? shift_time : dt_)
         << (shift_time <= 0 ? " s (the step)\n"
             : scene_.sph.transport_shift_explicit_step
                 ? " s (the explicit step)\n"
                 : " s (the weakly compressible step, at most "
                   "0.25 rho h^2 / (p_t dt))\n");
  if (scene_.flow.body_force != 0)
    log_ << "  body force g = " << scene_.flow.body_force
         << " m/s^2 along x (Poiseuille centreline speed g H^2/(8 nu) = "
         << scene_.flow.poiseuille_speed(scene_.domain.height, scene_.kinematic_viscosity())
         << " m/s)\n";
  if (cylinders_->count() == 0)
    return;
  log_ << "  cylinders: " << cylinders_->count()
       << (scene_.particles.fixed          ? " (fixed)"
           : scene_.particles.hold_centers ? " (centres held, turning freely)"
                                           : " (free)")
       << ", rho_s = " << scene_.cylinder_density()
       << " kg/m^3, magnetics: " << magnetic_.solver_name();
  if (magnetic_.active())
    log_ << " (H0 = " << scene_.magnetics.applied_field << " A/m, re-solve after "
         << scene_.magnetics.resolve_distance << " a)";
  log_ << "\n  contact: range " << flow_.contact.range << " m, F_c = " << flow_.contact.force_scale
       << " N/m, dt limit " << flow_.contact_time_step << " s"
       << (scene_.contact.implicit ? " (not applied: Contact/implicit)" : "") << "\n";
  if (flow_.lubrication.active())
    log_ << "  lubrication film below gap " << flow_.lubrication.cutoff_gap << " m (h_min "
         << flow_.lubrication.minimum_gap << " m" << (flow_.lubrication.walls ? ", walls too" : "")
         << "), implicit in the body update\n";
}

// New outputs, or on --resume the existing ones cut back to what they held at the checkpoint.
void CoupledRun::open_outputs() {
  if (!options_.write_files)
    return;
  const bool cylinders = cylinders_->count() > 0;
  const Checkpoint* resume = options_.resume;
  if (!resume) {
    std::filesystem::create_directories(directory_);
    snapshots_ = std::make_unique<ParticleSnapshotWriter>(directory_);
    stress_csv_.open(directory_ + "/stress.csv");
    stress_csv_ << "t,strain,strain_rate,sigma_bottom,sigma_top\n" << std::setprecision(10);
    if (cylinders)
      chain_observer_.open(directory_);
    return;
  }
  const OutputLengths& lengths = resume->outputs;
  snapshots_ = std::make_unique<ParticleSnapshotWriter>(directory_, lengths.snapshot_times,
                                                        lengths.snapshot_sizes);
  std::filesystem::resize_file(directory_ + "/stress.csv", lengths.stress_csv_bytes);
  stress_csv_.open(directory_ + "/stress.csv", std::ios::out | std::ios::app);
  stress_csv_ << std::setprecision(10);
  if (cylinders)
    chain_observer_.resume(directory_, lengths.cylinders_csv_bytes, lengths.chain_csv_bytes);
  if (magnetic_.active())
    magnetic_.open_solve_log(directory_, lengths.magnetic_solves_csv_bytes);
}

void CoupledRun::resume(const Checkpoint& checkpoint) {
  sph::WCSPHSolver& solver = *flow_.solver;
  if (checkpoint.particles.size() != solver.particles().size() ||
      checkpoint.cylinders.size() != cylinders_->count())
    throw InputError("--resume: the checkpoint does not match its scene");
  loop_ = checkpoint.loop;
  solver.particles() = checkpoint.particles;
  solver.restore_integrator(checkpoint.solver_first_step, checkpoint.solver_last_dt);
  solver.restore_projection(checkpoint.projection_pressure, checkpoint.projection_increment);
  flow_.cylinders.cylinders() = checkpoint.cylinders;
  flow_.cylinders.set_started(checkpoint.cylinders_started);
  flow_.cylinders.set_last_time_step(checkpoint.cylinders_last_dt);
  magnetic_.restore(checkpoint.magnetic);
  if (options_.print)
    log_ << "  resumed at step " << loop_.step << " (t = " << loop_.step * dt_ << " s)\n";
}

void CoupledRun::reserve_stress_rows() {
  StressSeries& s = loop_.stress;
  for (auto* column : {&s.time, &s.strain, &s.strain_rate, &s.sigma_bottom, &s.sigma_top})
    column->reserve(expected_rows_);
  if (scene_.flow.mode == FlowMode::steady)
    s.mean_stress.reserve(expected_rows_);
}

RunResult CoupledRun::run() {
  if (options_.print)
    progress_.emplace(total_steps_ * dt_, scene_.output.progress_interval, loop_.step,
                      loop_.step * dt_);
  last_checkpoint_ = std::chrono::steady_clock::now();
  first_step_of_run_ = loop_.step;
  long& n = loop_.step;
  for (; n < total_steps_; ++n) {
    const double t = n * dt_;
    const sph::StepProblem problem = grid_step(n, t);
    if (!problem.ok) {
      std::ostringstream message;
      message << "unstable at t = " << t << " s (step " << n << "): " << problem.message;
      result_.failure = message.str();
      break;
    }
    if (!after_step(n, t)) {
      ++n;
      break;
    }
  }
  finish(n * dt_);
  return std::move(result_);
}

// The step of the output grid from t_n to t_n + dt_: one SPH step, or equal sub-steps where
// the last rates ask for a shorter one (step_division). The grid (stress rows, snapshots,
// SAOS phase, checkpoints) stays that of the scene's dt.
sph::StepProblem CoupledRun::grid_step(long n, double t) {
  // the sub-steps grow back by one division per grid step, not at once
  long left = n == first_step_of_run_ ? loop_.step_division
                                      : std::max(step_division(dt_), loop_.step_division - 1);
  double sub = dt_ / left, done = 0;
  for (bool grid_point = true; left > 0; grid_point = false) {
    loop_.step_division = std::lround(dt_ / sub);
    loop_.largest_step_division = std::max(loop_.largest_step_division, loop_.step_division);
    if (loop_.step_division > max_step_division) {
      std::ostringstream message;
      message << "time step collapse: more than " << max_step_division
              << " sub-steps of the scene's dt = " << dt_
              << " s (force condition: dt <= " << flow_.solver->force_time_step()
              << " s; advection at the fluid's largest speed: dt <= "
              << flow_.solver->advection_time_step(scene_.sph.cfl_number) << " s)";
      return {false, message.str()};
    }
    const double dt = left == 1 ? dt_ - done : sub;
    if (const sph::StepProblem problem = step(n, t + done, dt, grid_point); !problem.ok)
      return problem;
    ++loop_.sub_steps;
    done += dt;
    if (--left > 0 && step_division(sub) > 1) { // the rest, re-divided by the new rates
      left = step_division(dt_ - done);
      sub = (dt_ - done) / left;
    }
  }
  return {};
}

// Sub-steps for a span from the last rates, for the projection, whose dt is the advection
// CFL on a velocity scale: the weakly compressible steps' dt bounds every rate already, and
// there a failing force condition is an instability that sub-steps would hide. The force
// condition divides as soon as it fails, into sub-steps within it: the check's factor 2 is
// the margin for the accelerations' growth within one. The advection CFL divides where the
// measured fluid speed exceeds the scale 1.5 times (a squeeze flow in a closing gap), into
// sub-steps at that CFL on the measured speed; the margin keeps the wall-adjacent fluid,
// which moves at about the wall speed, from dividing every step.
long CoupledRun::step_division(double span) const {
  const sph::WCSPHSolver& solver = *flow_.solver;
  long division = 1;
  if (!scene_.time.divide_steps || !scene_.sph.projection)
    return division;
  auto divide = [&](double target_step, double tolerance) {
    if (tolerance * target_step < span)
      division = std::max(division, static_cast<long>(std::ceil(span / target_step)));
  };
  divide(solver.force_time_step(), 1.0);
  divide(solver.advection_time_step(scene_.sph.cfl_number), 1.5);
  return division;
}

// One SPH step from t to t + dt: its stages in order, stopping at the first problem. The
// observers see the first step of each grid step.
sph::StepProblem CoupledRun::step(long n, double t, double dt, bool grid_point) {
  flow_.wall_motions(t, motions_);
  flow_.cylinders.motions_at_step(motions_, ChannelFlow::first_cylinder_body);
  flow_.solver->set_time_step(dt);
  const bool cylinders = cylinders_->count() > 0;
  const bool first_of_run = grid_point && n == first_step_of_run_;
  sph::StepProblem problem;
  if (cylinders) {
    cylinders_->set_time_step(dt);
    problem = cylinders_->position_loads(t, motions_, magnetic_, timer_, loop_.smallest_gap);
  }
  if (problem.ok)
    problem = fluid_rates(first_of_run, dt);
  if (problem.ok && cylinders)
    problem = cylinders_->body_loads(first_of_run, grid_point, t, motions_);
  if (problem.ok)
    problem = check_time_step(dt);
  if (!problem.ok)
    return problem;
  if (grid_point)
    observe(n, t);
  return advance(t, dt);
}

// The SPH rates at t_n; the variant (explicit, implicit viscous, Crank-Nicolson, projection)
// is the solver's. Records the viscous number and the linear solves' iterations.
sph::StepProblem CoupledRun::fluid_rates(bool first_of_run, double dt) {
  sph::StepProblem problem;
  {
    dealii::TimerOutput::Scope scope(timer_, "SPH fluid: rates");
    problem = flow_.solver->evaluate(motions_);
  }
  if (!problem.ok)
    return problem;
  const double viscous_number = dt * flow_.solver->last_rates().max_viscous_rate;
  if (first_of_run)
    result_.viscous_number_initial = viscous_number;
  result_.viscous_number_max = std::max(result_.viscous_number_max, viscous_number);
  if (!scene_.sph.implicit_viscosity)
    return problem;
  const sph::ImplicitViscousSummary& implicit = flow_.solver->last_implicit_viscous_step();
  ++result_.implicit_viscous_steps;
  result_.implicit_viscous_iterations += implicit.iterations;
  result_.implicit_viscous_iterations_max =
      std::max(result_.implicit_viscous_iterations_max, implicit.iterations);
  result_.implicit_viscous_residual_max =
      std::max(result_.implicit_viscous_residual_max, implicit.relative_residual);
  if (!implicit.converged) {
    std::ostringstream message;
    message << "the implicit viscous solve did not converge (relative residual "
            << implicit.relative_residual << " after " << implicit.iterations << " iterations)";
    return {false, message.str()};
  }
  if (!scene_.sph.projection)
    return problem;
  const sph::ProjectionSummary& pressure = flow_.solver->last_projection();
  result_.pressure_iterations += pressure.iterations;
  result_.pressure_iterations_max = std::max(result_.pressure_iterations_max, pressure.iterations);
  result_.pressure_residual_max =
      std::max(result_.pressure_residual_max, pressure.relative_residual);
  return problem; // (a failed pressure solve is the solver's StepProblem)
}

// The accelerations have grown within one step until it violates the force condition
// dt <= 0.25 sqrt(h/|a|) by more than a factor 2: the run is blowing up.
sph::StepProblem CoupledRun::check_time_step(double dt) const {
  const sph::WCSPHSolver& solver = *flow_.solver;
  if (solver.force_time_step() >= 0.5 * dt)
    return {};
  const sph::ParticleArrays& p = solver.particles();
  std::size_t worst = 0;
  double worst_a2 = -1;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i] > worst_a2) {
      worst_a2 = p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i];
      worst = i;
    }
  std::ostringstream message;
  message << "time step collapse: the force condition needs dt <= " << solver.force_time_step()
          << " s, the step is " << dt << " s (max |a| = " << solver.last_rates().max_acceleration
          << " m/s^2 at fluid particle " << p.id[worst] << ", x = " << p.x[worst]
          << " m, y = " << p.y[worst] << " m)";
  return {false, message.str()};
}

// Observers at t_n (the state the rates were evaluated at): the wall stress into its bin,
// profiles and snapshots.
void CoupledRun::observe(long n, double t) {
  double sigma_bottom, sigma_top;
  wall_shear_stress(flow_.solver->body_loads(), scene_.domain.length, sigma_bottom, sigma_top);
  // The films' reaction on the walls (sigma = F_bottom,x / L = -F_top,x / L).
  sigma_bottom += cylinders_->film_wall_force()[0] / scene_.domain.length;
  sigma_top -= cylinders_->film_wall_force()[1] / scene_.domain.length;
  StressBin& bin = loop_.bin;
  bin.time += t;
  bin.bottom += sigma_bottom;
  bin.top += sigma_top;
  ++bin.count;
  if (bin.count == steps_per_bin_)
    close_stress_bin(t);
  if (options_.profiles && next_profile_ < options_.profile_times.size() &&
      t + 0.5 * dt_ >= options_.profile_times[next_profile_]) {
    std::vector<double> y, u;
    velocity_profile(flow_.solver->particles(), flow_.lattice, y, u);
    options_.profiles->push_back(u);
    result_.profile_y = y;
    result_.profile_times.push_back(t);
    ++next_profile_;
  }
  if (snapshots_ && (n == 0 || (steps_per_snapshot_ > 0 && n % steps_per_snapshot_ == 0))) {
    dealii::TimerOutput::Scope scope(timer_, "output");
    snapshots_->write(flow_.solver->particles(), t);
  }
}

// A full bin becomes a stress row (stress.csv, the chain's rows, the steady-state test).
void CoupledRun::close_stress_bin(double t) {
  {
    // Largest |rho/rho0 - 1| of the fluid (the speed of sound aims at delta).
    const sph::ParticleArrays& p = flow_.solver->particles();
    const double rho0 = scene_.fluid.density;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i))
        result_.density_variation_max =
            std::max(result_.density_variation_max, std::abs(p.density[i] / rho0 - 1.0));
  }
  StressBin& bin = loop_.bin;
  StressSeries& s = loop_.stress;
  const double tb = bin.time / bin.count;
  s.time.push_back(tb);
  s.strain.push_back(flow_.walls.strain(tb));
  s.strain_rate.push_back(flow_.walls.strain_rate(tb));
  s.sigma_bottom.push_back(bin.bottom / bin.count);
  s.sigma_top.push_back(bin.top / bin.count);
  if (stress_csv_)
    stress_csv_ << tb << ',' << s.strain.back() << ',' << s.strain_rate.back() << ','
                << s.sigma_bottom.back() << ',' << s.sigma_top.back() << '\n';
  bin = StressBin{};
  if (cylinders_->count() > 0)
    chain_observer_.record(t, flow_.walls.strain(t), flow_.cylinders.cylinders(), motions_,
                           ChannelFlow::first_cylinder_body, cylinders_->loads(),
                           chain_shape(flow_.cylinders.cylinders(), cylinders_->initial_centers()),
                           cylinders_->smallest_current_gap(), magnetic_.solves());
  if (scene_.flow.mode == FlowMode::steady) {
    s.mean_stress.push_back(0.5 * (s.sigma_bottom.back() + s.sigma_top.back()));
    result_.steady = steady_shear(s.strain, s.mean_stress, scene_.flow.shear_rate_amplitude,
                                  scene_.fluid.viscosity, scene_.rheology.steady_window_strain,
                                  scene_.rheology.steady_tolerance);
  }
}

sph::StepProblem CoupledRun::advance(double t, double dt) {
  dealii::TimerOutput::Scope scope(timer_, "SPH fluid: advance");
  flow_.wall_displacements(t, dt, displacements_);
  if (cylinders_->count() > 0)
    cylinders_->advance(dt, displacements_);
  return flow_.solver->advance(dt, displacements_, motions_);
}

// Progress, the steady-state stop, the attached observers and the checkpoints. Returns false
// when the run has reached its steady state.
bool CoupledRun::after_step(long n, double t) {
  if (progress_)
    progress_->update(n, t);
  if (scene_.flow.mode == FlowMode::steady && result_.steady.settled)
    return false;
  bool checkpoint_requested = false;
  for (RunObserver* observer : options_.observers)
    checkpoint_requested = observer->after_step(n, t) || checkpoint_requested;
  if (!options_.write_files)
    return true;
  const auto now = std::chrono::steady_clock::now();
  const bool by_time = scene_.output.checkpoint_interval > 0 &&
                       std::chrono::duration<double>(now - last_checkpoint_).count() >=
                           scene_.output.checkpoint_interval;
  if (checkpoint_requested || by_time) {
    dealii::TimerOutput::Scope scope(timer_, "output");
    write_state(n + 1);
    last_checkpoint_ = now;
  }
  return true;
}

double CoupledRun::elapsed_wall_time_s() const {
  return earlier_wall_time_s_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

// Everything the loop carries to the next step, for --resume.
void CoupledRun::write_state(long next_step) {
  const sph::WCSPHSolver& solver = *flow_.solver;
  Checkpoint c;
  c.scene_name = scene_.name;
  c.scene_text = scene_.source_text;
  c.overrides = scene_.overrides;
  c.elapsed_wall_time_s = elapsed_wall_time_s();
  c.loop = loop_;
  c.loop.step = next_step;
  c.particles = solver.particles();
  c.solver_first_step = solver.first_step();
  c.solver_last_dt = solver.last_time_step();
  c.projection_pressure = solver.projection().pressure();
  c.projection_increment = solver.projection().increment();
  c.cylinders = flow_.cylinders.cylinders();
  c.cylinders_started = flow_.cylinders.started();
  c.cylinders_last_dt = flow_.cylinders.last_time_step();
  c.magnetic = magnetic_.state();
  c.outputs.snapshot_times = snapshots_->times();
  c.outputs.snapshot_sizes = snapshots_->sizes();
  stress_csv_.flush();
  chain_observer_.flush();
  c.outputs.stress_csv_bytes = static_cast<std::uint64_t>(stress_csv_.tellp());
  c.outputs.cylinders_csv_bytes = chain_observer_.cylinders_bytes();
  c.outputs.chain_csv_bytes = chain_observer_.chain_bytes();
  c.outputs.magnetic_solves_csv_bytes = magnetic_.solve_log_bytes();
  write_checkpoint(directory_, c);
}

} // namespace magchain
