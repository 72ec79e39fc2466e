// The end of a coupled run: the last snapshot, the rheology of the wall stress and
// summary.json.
#include "src/run/coupled_run.h"

#include <cmath>
#include <iostream>

namespace magchain {

namespace {

const char* mode_name(FlowMode mode) {
  return mode == FlowMode::saos ? "saos" : mode == FlowMode::steady ? "steady" : "rest";
}

JsonObject dimensionless_json(const DimensionlessNumbers& d) {
  JsonObject o;
  o.set("Re", d.reynolds).set("Re_p", d.particle_reynolds).set("Mn", d.mason);
  o.set("Mn_star", d.mason_frequency).set("gamma0", d.strain_amplitude).set("blockage", d.blockage);
  return o;
}

// A linear solve of every step: its tolerance, iterations (mean and largest) and residual.
JsonObject solve_json(double tolerance, long iterations, unsigned int iterations_max,
                      double residual_max, long steps) {
  JsonObject o;
  o.set("tolerance", tolerance)
      .set("iterations_mean", steps > 0 ? double(iterations) / steps : 0.0)
      .set("iterations_max", static_cast<long>(iterations_max))
      .set("relative_residual_max", residual_max);
  return o;
}

} // namespace

void velocity_profile(const sph::ParticleArrays& p, const sph::LatticeInfo& lattice,
                      std::vector<double>& y, std::vector<double>& u) {
  const int rows = lattice.cells_y;
  std::vector<double> sum(rows, 0.0);
  std::vector<int> count(rows, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i))
      continue;
    const int row = static_cast<int>(std::floor(p.y[i] / lattice.spacing_y));
    if (row < 0 || row >= rows)
      continue;
    sum[row] += p.velocity_x[i];
    ++count[row];
  }
  y.resize(rows);
  u.resize(rows);
  for (int r = 0; r < rows; ++r) {
    y[r] = (r + 0.5) * lattice.spacing_y;
    u[r] = count[r] ? sum[r] / count[r] : 0.0;
  }
}

void CoupledRun::finish(double t_final) {
  result_.steps = loop_.step;
  result_.sub_steps = loop_.sub_steps;
  result_.largest_step_division = loop_.largest_step_division;
  result_.completed = result_.failure.empty();
  cylinders_->finish_load_averages();
  if (progress_)
    progress_->finish(loop_.step, t_final);
  velocity_profile(flow_.solver->particles(), flow_.lattice, result_.profile_y, result_.profile_u);
  if (snapshots_) {
    dealii::TimerOutput::Scope scope(timer_, "output");
    snapshots_->write(flow_.solver->particles(), t_final);
  }
  // Rheology from the mean of both walls (they carry the same stress by symmetry).
  StressSeries& s = loop_.stress;
  std::vector<double> sigma(s.time.size());
  for (std::size_t k = 0; k < sigma.size(); ++k)
    sigma[k] = 0.5 * (s.sigma_bottom[k] + s.sigma_top[k]);
  result_.time = s.time;
  result_.strain = s.strain;
  result_.strain_rate = s.strain_rate;
  result_.sigma_bottom = s.sigma_bottom;
  result_.sigma_top = s.sigma_top;
  JsonObject json = summary(t_final, sigma);
  // A resumed run reports the wall time of all its parts.
  result_.wall_time_s = elapsed_wall_time_s();
  json.set("wall_time_s", result_.wall_time_s);
  json.set("particle_steps_per_second",
           result_.wall_time_s > 0
               ? result_.particles * double(result_.sub_steps) / result_.wall_time_s
               : 0.0);
  if (!options_.write_files)
    return;
  json.write(directory_ + "/summary.json");
  if (options_.print)
    log_ << "wrote " << directory_ << "/{summary.json, stress.csv, particles.h5, particles.xmf"
         << (cylinders_->count() > 0 ? ", cylinders.csv, chain.csv" : "")
         << (magnetic_.active() ? ", magnetic_solves.csv" : "") << "}\n";
}

JsonObject CoupledRun::summary(double t_final, const std::vector<double>& sigma) {
  const sph::FluidModel& fluid = flow_.solver->fluid();
  JsonObject summary;
  summary.set("case", scene_.name)
      .set("source", scene_.source_file)
      .set("mode", mode_name(scene_.flow.mode));
  summary.set("status", result_.completed ? std::string("completed") : "unstable");
  if (!result_.completed)
    summary.set("failure", result_.failure);
  summary.set("dimensionless", dimensionless_json(scene_.dimensionless()));
  summary.set("particles", static_cast<long>(result_.particles));
  summary.set("fluid_particles", static_cast<long>(result_.fluid_particles));
  summary.set("particle_spacing", flow_.spacing)
      .set("H_over_dp", static_cast<long>(flow_.lattice.cells_y));
  summary.set("fluid_viscosity", scene_.fluid.viscosity);
  summary.set("speed_of_sound", flow_.speed_of_sound).set("time_step", dt_);
  summary.set("transport_pressure", fluid.transport_pressure);
  if (scene_.flow.body_force != 0)
    summary.set("body_force", scene_.flow.body_force);
  summary.set("steps", result_.steps).set("simulated_time", t_final);
  summary.set("sph_steps", result_.sub_steps)
      .set("largest_step_division", result_.largest_step_division);
  summary.set("viscous_number_initial", result_.viscous_number_initial)
      .set("viscous_number_max", result_.viscous_number_max)
      .set("viscous_step", scene_.sph.viscous_step())
      .set("body_coupling", scene_.sph.monolithic_body_coupling ? "monolithic" : "partitioned")
      .set("transport_shift_time_s",
           fluid.transport_pressure > 0
               ? (fluid.transport_shift_time > 0 ? fluid.transport_shift_time : dt_)
               : 0.0)
      .set("density_variation_max", result_.density_variation_max);
  // the linear solves per step: iterations and the largest final residual
  if (scene_.sph.implicit_viscosity)
    summary.set("implicit_viscous_solve",
                solve_json(scene_.sph.implicit_viscous_tolerance,
                           result_.implicit_viscous_iterations,
                           result_.implicit_viscous_iterations_max,
                           result_.implicit_viscous_residual_max, result_.implicit_viscous_steps));
  summary.set("pressure_step", scene_.sph.projection ? "projection" : "equation of state");
  if (!scene_.sph.projection)
    summary.set("density", scene_.sph.summation_density ? "summation" : "continuity");
  else
    summary.set("pressure_density_relaxation", scene_.sph.projection_density_relaxation);
  if (scene_.sph.projection)
    summary.set("pressure_solve",
                solve_json(scene_.sph.projection_tolerance, result_.pressure_iterations,
                           result_.pressure_iterations_max, result_.pressure_residual_max,
                           result_.implicit_viscous_steps));
  if (cylinders_->count() > 0)
    cylinder_summary(summary);
  if (scene_.flow.mode == FlowMode::saos)
    oscillatory_summary(summary, t_final, sigma);
  else if (scene_.flow.mode == FlowMode::steady)
    steady_summary(summary);
  return summary;
}

void CoupledRun::cylinder_summary(JsonObject& summary) {
  result_.cylinders = flow_.cylinders.cylinders();
  result_.chain = chain_shape(result_.cylinders, cylinders_->initial_centers());
  result_.smallest_gap = loop_.smallest_gap;
  result_.magnetic_solves = magnetic_.solves();
  result_.magnetic_time_s = magnetic_.solve_wall_time();
  result_.magnetic_method = magnetic_.method();
  JsonObject cylinders;
  cylinders.set("count", static_cast<long>(cylinders_->count()))
      .set("fixed", scene_.particles.fixed);
  cylinders.set("density", scene_.cylinder_density());
  cylinders.set("tilt_deg", result_.chain.tilt_deg)
      .set("P1_dx", result_.chain.bottom_deflection_x)
      .set("P1_dy", result_.chain.bottom_deflection_y);
  cylinders.set("smallest_gap", loop_.smallest_gap)
      .set("smallest_gap_over_dp", loop_.smallest_gap / flow_.spacing);
  cylinders.set("contact_range", flow_.contact.range)
      .set("contact_force_scale", flow_.contact.force_scale)
      .set("contact_implicit", scene_.contact.implicit)
      .set("lubrication_cutoff", flow_.lubrication.cutoff_gap)
      .set("lubrication_minimum_gap", flow_.lubrication.minimum_gap)
      .set("lubrication_steps", cylinders_->film_steps());
  const RunResult::BodyWork& w = result_.body_work;
  JsonObject work;
  work.set("hydrodynamic", w.hydrodynamic)
      .set("magnetic", w.magnetic)
      .set("contact", w.contact)
      .set("film", w.film)
      .set("kinetic_initial", w.kinetic_initial)
      .set("kinetic_final", w.kinetic_final);
  cylinders.set("work", work);
  cylinders.set("rotational_coupling_initial", result_.rotational_coupling_initial)
      .set("rotational_coupling_max", result_.rotational_coupling_max)
      .set("translational_coupling_max", result_.translational_coupling_max);
  JsonObject magnetics;
  magnetics.set("solver", magnetic_.solver_name()).set("method", magnetic_.method());
  magnetics.set("applied_field", scene_.magnetics.applied_field);
  magnetics.set("re_solve_distance", scene_.magnetics.resolve_distance);
  magnetics.set("solves", magnetic_.solves())
      .set("mesh_regenerations", magnetic_.mesh_regenerations())
      .set("amg_rebuilds", magnetic_.amg_rebuilds());
  magnetics.set("solve_wall_time_s", magnetic_.solve_wall_time());
  magnetics.set("last_error_indicator", magnetic_.last_error_indicator());
  cylinders.set("magnetics", magnetics);
  summary.set("cylinders", cylinders);
  if (options_.print && magnetic_.active())
    log_ << "magnetics: " << magnetic_.solves() << " solves (" << magnetic_.mesh_regenerations()
         << " new meshes, " << magnetic_.amg_rebuilds() << " AMG rebuilds) for "
         << magnetic_.requests() << " steps, " << magnetic_.solve_wall_time() << " s\n";
}

// The harmonic analysis over the last Rheology/analysis periods (any starting phase: the fit
// is over whole periods).
void CoupledRun::oscillatory_summary(JsonObject& summary, double t_final,
                                     const std::vector<double>& sigma) {
  const double period = 2.0 * M_PI / scene_.flow.angular_frequency;
  const double analysis_end = t_final;
  const double analysis_begin = analysis_end - scene_.rheology.analysis_periods * period;
  if (!(analysis_begin >= -1e-12 && !sigma.empty())) {
    summary.set("G_abs", std::nan("")).set("psi_deg", std::nan(""));
    summary.set("note", "shorter than Rheology/analysis periods: no harmonic analysis");
    return;
  }
  result_.fit = fit_harmonics(result_.time, sigma, scene_.flow.angular_frequency, analysis_begin,
                              analysis_end);
  result_.rheology = oscillatory_rheology(result_.fit, scene_.flow.strain_amplitude(),
                                          scene_.flow.angular_frequency);
  const auto& r = result_.rheology;
  const double eta_w = scene_.fluid.viscosity * scene_.flow.angular_frequency;
  summary.set("analysis_window", std::vector<double>{analysis_begin, analysis_end});
  summary.set("G_abs", r.modulus).set("G_abs_norm", r.modulus / eta_w);
  summary.set("psi_deg", r.phase_angle_deg);
  summary.set("G_storage", r.storage_modulus).set("G_loss", r.loss_modulus);
  summary.set("eta_dynamic", r.dynamic_viscosity).set("eta_out_of_phase", r.out_of_phase_viscosity);
  JsonObject harmonics;
  harmonics.set("sigma1_sin", result_.fit.sine[0]).set("sigma1_cos", result_.fit.cosine[0]);
  harmonics.set("third_ratio", r.third_harmonic_ratio).set("fifth_ratio", r.fifth_harmonic_ratio);
  harmonics.set("mean", result_.fit.mean).set("residual_rms", result_.fit.residual_rms);
  summary.set("harmonics", harmonics);
  summary.set("lissajous", "stress.csv: strain vs sigma (elastic), strain_rate vs sigma (viscous)");
}

// sigma* and its history window by window from zero strain (`magchain windows` reads the same
// from stress.csv, also for other window lengths).
void CoupledRun::steady_summary(JsonObject& summary) const {
  summary.set("sigma_star", result_.steady.sigma_star);
  summary.set("sigma_star_previous_window", result_.steady.previous_window);
  summary.set("steady_state_reached", result_.steady.settled);
  std::vector<double> history;
  for (const StrainWindow& w : strain_windows(
           loop_.stress.strain, loop_.stress.mean_stress, scene_.flow.shear_rate_amplitude,
           scene_.fluid.viscosity, scene_.rheology.steady_window_strain))
    history.push_back(w.sigma_star);
  summary.set("sigma_star_windows", history);
  summary.set("sigma_star_window_strain", scene_.rheology.steady_window_strain);
}

} // namespace magchain
