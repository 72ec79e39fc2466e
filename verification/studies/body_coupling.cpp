// ./magchain verify body-coupling: how the free cylinders' velocities follow the implicit
// viscous step (SPH/body coupling, sph/implicit_viscosity.h). The Table 1 chain
// (cases/table1_chain8.prm, a/dp = 6) without a field, from the vertical chain in the linear
// shear profile: the wall stress of every implicit variant against the explicit step's over
// three windows of the run, at the paper's Re_p = 0.00625 (to gdot t = 0.3) and at a tenth of
// it (to gdot t = 0.1), where the partitioned body update is beyond its stability limit
// dt 2 K a^2 / I < 2 (the rotational coupling number, BodyLoad::viscous_coupling K).
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"

#include <cmath>
#include <iostream>
#include <map>

namespace magchain::verification {
namespace {

struct BodyCouplingCase {
  double re_p;              // Fluid/particle Reynolds number
  std::string viscous_step; // SPH/viscous step
  bool monolithic;          // SPH/body coupling = monolithic
  double cfl = 0.25;        // SPH/CFL number
  // SPH/transport shift time = explicit: the transport velocity's shift tau/2 b with the
  // explicit step's tau instead of the run's dt (sph/fluid_forces.h)
  bool explicit_transport_shift = false;
};

int run_body_coupling(const StudyOptions& options) {
  const double paper_re = 0.00625, low_re = 0.000625;
  std::vector<BodyCouplingCase> cases;
  for (double re : {paper_re, low_re}) {
    cases.push_back({re, "explicit", false}); // the reference of its Re_p
    cases.push_back({re, "implicit", false});
    cases.push_back({re, "implicit", true});
    cases.push_back({re, "crank-nicolson", true});
  }
  // the time-step dependence at the paper's Re_p
  cases.push_back({paper_re, "implicit", false, 0.1});
  cases.push_back({paper_re, "crank-nicolson", true, 0.1});
  // the implicit steps with the explicit step's transport shift
  cases.push_back({paper_re, "crank-nicolson", true, 0.25, true});
  cases.push_back({paper_re, "implicit", false, 0.25, true});
  auto end_strain = [&](double re) { return re == paper_re ? 0.3 : 0.1; };

  struct Outcome {
    RunResult result;
    double stress_scale = 0; // eta gdot0 [Pa]
  };
  std::vector<Outcome> outcomes(cases.size());
  auto run_case = [&](std::size_t k, std::mutex& mutex) {
    const BodyCouplingCase& c = cases[k];
    std::vector<std::string> overrides = {
        "Magnetics/solver=none",
        "Magnetics/Mason number=0",
        "SPH/threads=1",
        "Fluid/particle Reynolds number=" + ResultsTable::number(c.re_p),
        "Time/end strain=" + ResultsTable::number(end_strain(c.re_p)),
        "SPH/viscous step=" + c.viscous_step,
        std::string("SPH/body coupling=") + (c.monolithic ? "monolithic" : "partitioned"),
        "SPH/CFL number=" + ResultsTable::number(c.cfl)};
    if (c.explicit_transport_shift)
      overrides.push_back("SPH/transport shift time=explicit");
    const Scene scene = read_table1_scene(overrides);
    RunOptions run_options;
    RunResult r = simulate_case(scene, run_options);
    std::lock_guard<std::mutex> lock(mutex);
    std::cerr << "body-coupling: Re_p = " << c.re_p << ", " << c.viscous_step << " ("
              << (c.monolithic ? "monolithic" : "partitioned") << "), CFL " << c.cfl << ": "
              << (r.completed ? "completed" : "stopped: " + r.failure) << ", " << r.steps
              << " steps, " << r.wall_time_s << " s\n";
    outcomes[k] = {std::move(r), scene.fluid.viscosity * scene.flow.shear_rate_amplitude};
  };
  run_cases_in_parallel(cases.size(), run_case);

  // Mean wall stress (both walls) over the k-th third of the run, over eta gdot0.
  auto window_mean = [&](const Outcome& o, double end, int window) {
    const RunResult& r = o.result;
    const double from = end * window / 3.0, to = end * (window + 1) / 3.0;
    double sum = 0;
    long count = 0;
    for (std::size_t i = 0; i < r.strain.size(); ++i)
      if (r.strain[i] >= from && r.strain[i] < to) {
        sum += 0.5 * (r.sigma_bottom[i] + r.sigma_top[i]);
        ++count;
      }
    return count > 0 && r.completed ? sum / count / o.stress_scale : NAN;
  };
  std::map<double, std::size_t> reference; // the explicit row of each Re_p
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (cases[k].viscous_step == "explicit")
      reference[cases[k].re_p] = k;

  ResultsTable table("body-coupling",
                     {"re_p", "viscous_step", "body_coupling", "cfl", "transport_shift_time",
                      "dt_s", "end_strain", "stress_over_eta_gdot_last", "window1_percent",
                      "window2_percent", "window3_percent", "rotational_coupling_max",
                      "iterations_mean", "steps", "wall_time_s", "status"});
  int failures = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const BodyCouplingCase& c = cases[k];
    const Outcome& o = outcomes[k];
    const Outcome& ref = outcomes[reference.at(c.re_p)];
    const double end = end_strain(c.re_p);
    std::vector<std::string> windows;
    for (int w = 0; w < 3; ++w)
      windows.push_back(
          c.viscous_step == "explicit"
              ? "0"
              : ResultsTable::number(100 * (window_mean(o, end, w) / window_mean(ref, end, w) - 1),
                                     3));
    const RunResult& r = o.result;
    // the partitioned update beyond its limit is expected to stop: reported, not a failure
    const bool expected_failure =
        !c.monolithic && c.viscous_step != "explicit" && r.rotational_coupling_max > 2.0;
    if (!r.completed && !expected_failure)
      ++failures;
    table.add_row({ResultsTable::number(c.re_p), c.viscous_step,
                   c.monolithic ? "monolithic" : "partitioned", ResultsTable::number(c.cfl),
                   c.explicit_transport_shift ? "explicit" : "step",
                   ResultsTable::number(r.time_step, 4), ResultsTable::number(end),
                   ResultsTable::number(window_mean(o, end, 2), 6), windows[0], windows[1],
                   windows[2], ResultsTable::number(r.rotational_coupling_max, 3),
                   r.implicit_viscous_steps > 0
                       ? ResultsTable::number(
                             double(r.implicit_viscous_iterations) / r.implicit_viscous_steps, 3)
                       : "-",
                   std::to_string(r.steps), ResultsTable::number(r.wall_time_s, 3),
                   r.completed ? "completed" : "stopped at step " + std::to_string(r.steps)});
  }
  table.write(
      options.results_directory, "Body coupling of the implicit viscous step",
      "./magchain verify body-coupling",
      "cases/table1_chain8.prm at a/dp = 6 without a field (Magnetics/solver = none), N = 8 "
      "free, neutrally buoyant cylinders from the vertical chain in the linear shear profile, "
      "one thread per run, two runs at a time. viscous_step: explicit, dt <= 0.0625 h^2/nu; "
      "implicit, backward Euler; crank-nicolson, theta = 1/2 (sph/implicit_viscosity.h), dt "
      "from the acoustic CFL and contact limits. body_coupling: partitioned, Newton-Euler "
      "after the fluid under its loads at t_n; monolithic, the cylinders' velocities solved "
      "with the fluid's (SPH/body coupling). window1-3_percent: mean wall stress over the "
      "first, second and last third of the run against the explicit row of the same Re_p. "
      "stress_over_eta_gdot_last: that mean over the last third, over eta gdot0. "
      "transport_shift_time: tau of the transport velocity's shift tau/2 b (SPH/transport shift "
      "time; step: the run's dt, explicit: the explicit row's dt). "
      "rotational_coupling_max: dt (2 K a^2 + 2 pi eta a^2) / I, the partitioned update's "
      "stability number (< 2). iterations_mean: BiCGSTAB iterations per step. --quick runs "
      "the same cases.");
  std::cerr << "wrote " << options.results_directory << "/body-coupling.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration registration(
    "body-coupling",
    "Table 1 chain without a field: partitioned vs monolithic body update of the implicit "
    "viscous step, against the explicit step, at Re_p = 0.00625 and 0.000625",
    run_body_coupling);

} // namespace
} // namespace magchain::verification
