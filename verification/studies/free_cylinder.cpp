// ./magchain verify free-cylinder [--quick]: a neutrally buoyant, torque-free cylinder at
// the centre of a sheared channel (cases/free_cylinder_shear.prm). Its mean rotation rate
// over the run, -theta(t_end) / t_end, over -gdot/2, against the Stokes-flow value of the
// same confined periodic cell (verification/reference/stokes_cylinder.h), and its drift
// from the centre, at several resolutions a/dp and two confinements. --only CASE,...
// (labels such as a8_h16_explicit, a6_h8_pb0.05_explicit, a6_h8_crank-nicolson_monolithic)
// runs some cases and keeps the table's other rows.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/stokes_cylinder.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <iostream>
#include <map>

namespace magchain::verification {
namespace {

struct FreeCylinderCase {
  double a_over_dp;
  double cell_over_a;                    // H = L = cell_over_a x a
  double background_pressure;            // p_b / (rho c^2) in the equation of state
  bool transport_velocity;               // Adami et al. (2013), the default with cylinders
  std::string viscous_step = "explicit"; // SPH/viscous step
  bool monolithic = false;               // SPH/body coupling = monolithic
  bool projection = false;               // SPH/pressure step = projection
  std::string step_label() const {
    return viscous_step + (monolithic ? " (monolithic" : "") +
           (monolithic && projection ? " + projection)" : (monolithic ? ")" : ""));
  }
  std::string label() const {
    return "a" + ResultsTable::number(a_over_dp) + "_h" + ResultsTable::number(cell_over_a) +
           (transport_velocity ? "" : "_pb" + ResultsTable::number(background_pressure)) + "_" +
           viscous_step + (monolithic ? "_monolithic" : "") + (projection ? "_projection" : "");
  }
};

int run_free_cylinder(const StudyOptions& options) {
  std::vector<FreeCylinderCase> cases;
  if (options.quick)
    cases = {{4, 8, 0, true},
             {6, 8, 0, true},
             {4, 8, 0, true, "implicit"},
             {6, 8, 0, true, "implicit"},
             {4, 8, 0, true, "implicit", true},
             {6, 8, 0, true, "implicit", true},
             {4, 8, 0, true, "crank-nicolson", true},
             {6, 8, 0, true, "crank-nicolson", true},
             {4, 8, 0, true, "implicit", true, true},
             {6, 8, 0, true, "implicit", true, true},
             {6, 8, 0, true, "crank-nicolson", true, true}};
  else {
    for (auto [r, cell] : {std::pair{4.0, 8.0},
                           {6.0, 8.0},
                           {8.0, 8.0},
                           {12.0, 8.0},
                           {16.0, 8.0},
                           {4.0, 16.0},
                           {6.0, 16.0},
                           {8.0, 16.0}})
      cases.push_back({r, cell, 0, true});
    // the backward-Euler viscous step (dt from the CFL limit alone)
    for (double r : {4.0, 6.0, 8.0, 12.0, 16.0})
      cases.push_back({r, 8.0, 0, true, "implicit"});
    // the projection step (monolithic bodies, dt from the advection CFL)
    for (double r : {4.0, 6.0, 8.0, 12.0, 16.0})
      cases.push_back({r, 8.0, 0, true, "implicit", true, true});
    // The former default and its variant: background pressure in the equation of state.
    for (double pb : {0.05, 0.02})
      for (auto [r, cell] : {std::pair{4.0, 8.0}, {6.0, 8.0}, {8.0, 8.0}, {4.0, 16.0}, {6.0, 16.0}})
        cases.push_back({r, cell, pb, false});
  }
  cases = select_cases(cases, options);
  const double a = 0.00125, gdot = 1.0, end_strain = 3.0;
  // Stokes-flow free rotation ratio of the same confined, periodic cell (deal.II Taylor-Hood,
  // verification/reference/stokes_cylinder.h, converged to 1e-6): 0.9711283 at 2a/H = 1/4.
  std::map<double, double> stokes_ratio;
  for (const auto& c : cases)
    if (!stokes_ratio.count(c.cell_over_a))
      stokes_ratio[c.cell_over_a] = reference::free_rotation_ratio(2.0 / c.cell_over_a, 1.0);
  ResultsTable table("free-cylinder", {"a_over_dp", "confinement_2a_over_H", "transport_velocity",
                                       "background_pressure", "viscous_step", "rotation_ratio",
                                       "reference", "error_percent", "drift_over_a", "speed_over_U",
                                       "particles", "steps", "wall_time_s", "quick"});
  table.keep_other_cases({"a_over_dp", "confinement_2a_over_H", "transport_velocity",
                          "background_pressure", "viscous_step"});
  std::vector<std::vector<std::string>> rows(cases.size());
  int failures = 0;
  const std::string command =
      std::string("./magchain verify free-cylinder") + (options.quick ? " --quick" : "");
  const std::string notes =
      "cases/free_cylinder_shear.prm: Re_p = 0.05, H = L, cylinder at the centre, "
      "started at rest in the linear shear profile; rotation_ratio = mean rotation "
      "rate over gdot t = 3 divided by -gdot/2; reference: the Stokes-flow ratio of the "
      "same periodic confined cell (./magchain verify stokes-cylinder). drift: distance of "
      "the centre from "
      "the channel centre at the end, speed: its speed over the wall speed. A row of nan: "
      "the run went unstable (time step collapse at a fluid particle next to the "
      "cylinder). transport_velocity: SPH/transport velocity (1 = on, the default with "
      "cylinders; p_t = rho c^2 moves the particles, no background pressure in the "
      "equation of state). background_pressure: SPH/background pressure with the "
      "transport velocity off (0.05 was the default before it). viscous_step: explicit, "
      "dt <= 0.125 h^2/nu; implicit, the backward-Euler viscous step "
      "(sph/implicit_viscosity.h), crank-nicolson the theta = 1/2 one, dt from the "
      "acoustic CFL limit; (monolithic): the cylinder's velocity solved with the "
      "fluid's (SPH/body coupling), else updated after the fluid; + projection: the "
      "incompressible step (SPH/pressure step = projection, sph/projection_step.h), dt from "
      "the advection CFL 0.25 h/U. Cases run one per core, "
      "one thread each.";
  // Rewritten after every finished case, so that a stopped study keeps its finished rows.
  auto write_table = [&] {
    ResultsTable partial = table;
    for (const auto& row : rows)
      if (!row.empty())
        partial.add_row(row);
    partial.write(options.results_directory, "Free cylinder in steady shear", command, notes);
  };
  const auto run_case = [&](std::size_t k, std::mutex& mutex) {
    const auto& c = cases[k];
    const double size = c.cell_over_a * a;
    const std::string size_text = ResultsTable::number(size, 12);
    const std::string center = ResultsTable::number(0.5 * size, 12);
    const Scene scene = read_scene(
        "cases/free_cylinder_shear.prm",
        {"SPH/particles per radius=" + ResultsTable::number(c.a_over_dp),
         "Domain/length=" + size_text, "Domain/height=" + size_text,
         "Particles/centers=" + center + "," + center, "SPH/threads=1",
         "Time/end strain=" + ResultsTable::number(end_strain),
         "SPH/background pressure=" + ResultsTable::number(c.background_pressure),
         std::string("SPH/transport velocity=") + (c.transport_velocity ? "on" : "off"),
         "SPH/viscous step=" + c.viscous_step,
         std::string("SPH/body coupling=") + (c.monolithic ? "monolithic" : "partitioned"),
         std::string("SPH/pressure step=") + (c.projection ? "projection" : "equation of state")});
    RunOptions run_options;
    const RunResult r = simulate_case(scene, run_options);
    std::lock_guard<std::mutex> lock(mutex);
    if (!r.completed || r.cylinders.empty()) {
      // Reported, not hidden: the row says where the run stopped.
      ++failures;
      std::cerr << "free-cylinder: a/dp = " << c.a_over_dp << " failed: " << r.failure << "\n";
      rows[k] = {ResultsTable::number(c.a_over_dp),
                 ResultsTable::number(2.0 / c.cell_over_a, 4),
                 c.transport_velocity ? "1" : "0",
                 ResultsTable::number(c.background_pressure),
                 c.step_label(),
                 "nan",
                 ResultsTable::number(stokes_ratio.at(c.cell_over_a), 7),
                 "nan",
                 "nan",
                 "nan",
                 std::to_string(r.particles),
                 std::to_string(r.steps),
                 ResultsTable::number(r.wall_time_s, 3),
                 options.quick ? "1" : "0"};
      write_table();
      return;
    }
    const auto& cyl = r.cylinders[0];
    const double t_end = r.steps * r.time_step;
    const double ratio = -cyl.angle / (0.5 * gdot * t_end);
    const double drift = std::hypot(cyl.x - 0.5 * size, cyl.y - 0.5 * size) / a;
    const double speed = std::hypot(cyl.vx, cyl.vy) / (0.5 * gdot * size);
    rows[k] = {ResultsTable::number(c.a_over_dp),
               ResultsTable::number(2.0 / c.cell_over_a, 4),
               c.transport_velocity ? "1" : "0",
               ResultsTable::number(c.background_pressure),
               c.step_label(),
               ResultsTable::number(ratio, 5),
               ResultsTable::number(stokes_ratio.at(c.cell_over_a), 7),
               ResultsTable::number(100 * (ratio / stokes_ratio.at(c.cell_over_a) - 1), 3),
               ResultsTable::number(drift, 3),
               ResultsTable::number(speed, 3),
               std::to_string(r.particles),
               std::to_string(r.steps),
               ResultsTable::number(r.wall_time_s, 3),
               options.quick ? "1" : "0"};
    std::cerr << "free-cylinder: a/dp = " << c.a_over_dp << ", 2a/H = " << 2.0 / c.cell_over_a
              << ": Omega / (-gdot/2) = " << ratio << ", drift " << drift << " a, " << r.wall_time_s
              << " s\n";
    write_table();
  };
  run_cases_in_parallel(cases.size(), run_case, 0, [&](std::size_t k) { return cases[k].label(); });
  std::cerr << "wrote " << options.results_directory << "/free-cylinder.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("free-cylinder",
                 "Torque-free cylinder in steady shear: rotation rate and drift vs a/dp",
                 run_free_cylinder, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
