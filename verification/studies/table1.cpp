// ./magchain verify table1 [--quick]: the paper's verification table (Table 1). A periodic
// array of vertical chains of N = 8 cylinders (chi = 1) in steady shear at Re_p = 0.00625,
// Mn = 0.16 and 0.016; sigma* = sigma_xy / (eta0 gdot0) against the Stokes-flow DNS of
// Kang et al. (2012), 2.704 and 3.921, with FE and with SPH magnetics, at several a/dp.
// Scene: cases/table1_chain8.prm. Each run's outputs stay in build/verification/table1/.
// The full study starts at a/dp = 9 (the a/dp = 6 run is the --quick row); its runs take
// hours, so each writes a checkpoint and a stopped study continues from it when rerun
// (delete build/verification/table1/CASE to start that case afresh). --only CASE,...
// (labels fe_mn0.16_a9 etc.) runs some cases and keeps the table's other rows.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_checkpoint.h"
#include "verification/case_runner.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"
#include "verification/time_integrations.h"

#include "src/input/input_error.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

namespace magchain::verification {
namespace {

struct Table1Case {
  std::string magnetics; // fe | sph | sph-interface (Magnetics/SPH formulation = interface)
  double mason;
  double a_over_dp;
  bool implicit_viscosity = false; // SPH/viscous step = implicit (label suffix _implicit)
  bool implicit_contact = false;   // and Contact/implicit = true (suffix _implicit_contact)
  // Crank-Nicolson (theta = 1/2) with SPH/body coupling = monolithic (suffix _cn_monolithic)
  bool crank_nicolson_monolithic = false;
  // and SPH/transport shift time = explicit (suffix _explicit_shift)
  bool explicit_transport_shift = false;
  // a time integration of verification/time_integrations.h instead (suffix _NAME): its
  // settings replace the flags above
  std::string integration = {};
  std::string label() const {
    std::ostringstream s;
    s << magnetics << "_mn" << mason << "_a" << a_over_dp;
    if (!integration.empty())
      return s.str() + "_" + integration;
    s << (crank_nicolson_monolithic ? "_cn_monolithic" : (implicit_viscosity ? "_implicit" : ""))
      << (implicit_contact ? "_contact" : "")
      << (explicit_transport_shift ? "_explicit_shift" : "");
    return s.str();
  }
  std::string viscous_step() const {
    return crank_nicolson_monolithic ? "crank-nicolson"
                                     : (implicit_viscosity ? "implicit" : "explicit");
  }
  // the table's viscous_step column
  std::string viscous_step_label() const {
    if (!integration.empty())
      return integration;
    return viscous_step() +
           (crank_nicolson_monolithic
                ? (explicit_transport_shift ? " (monolithic + explicit shift)" : " (monolithic)")
                : "");
  }
};

int run_table1(const StudyOptions& options) {
  // Cheapest first, so that a long full study that is stopped has its coarse rows (the
  // cost grows like (a/dp)^4: the time step is viscous, dt ~ dp^2).
  std::vector<double> resolutions =
      options.quick ? std::vector<double>{6} : std::vector<double>{9, 12.5, 18.75};
  // FE magnetics with every viscous step; SPH magnetics with the explicit and the
  // backward-Euler ones.
  std::vector<Table1Case> cases;
  for (double r : resolutions)
    for (const char* solver : {"fe", "sph"})
      for (double mason : {0.016, 0.16}) {
        if (std::string(solver) == "fe") {
          cases.push_back({solver, mason, r, true, true});
          cases.push_back({solver, mason, r, true});
          cases.push_back({solver, mason, r, true, false, true});
          cases.push_back({solver, mason, r, true, false, true, true});
          // the projection step with the two-level solves (verify time-to-solution)
          if (!options.quick)
            cases.push_back({solver, mason, r, false, false, false, false, "projection-two-level"});
        }
        if (std::string(solver) == "fe" || r <= 12.5)
          cases.push_back({solver, mason, r, false});
        if (std::string(solver) == "sph") { // the backward-Euler step: affordable at every a/dp
          cases.push_back({solver, mason, r, true});
          // SPH magnetics in the interface formulation (Magnetics/SPH formulation = interface)
          if (!options.quick)
            cases.push_back({"sph-interface", mason, r, true});
        }
      }
  cases = select_cases(cases, options);

  ResultsTable table("table1", {"magnetics", "viscous_step", "contact_step", "mason", "a_over_dp",
                                "sigma_star", "reference", "error_percent", "wall_time_s", "quick",
                                "steady_reached", "strain", "sigma_star_previous_window",
                                "tilt_deg", "smallest_gap_over_dp", "magnetic_solves",
                                "magnetic_time_s", "particles", "steps"});
  table.keep_other_cases({"magnetics", "viscous_step", "contact_step", "mason", "a_over_dp"});
  std::vector<std::vector<std::string>> rows(cases.size());
  std::vector<bool> done(cases.size(), false);
  int failures = 0;
  const std::string command =
      std::string("./magchain verify table1") + (options.quick ? " --quick" : "");
  const std::string notes =
      "Scene cases/table1_chain8.prm: N = 8, chi = 1 (bhat = 0.25), a = 1.25 mm, H = 0.025 m, "
      "L = 0.0125 m, Re_p = 0.00625, gdot0 = 0.8 1/s, chain vertical and centred with gaps "
      "of a/18.75 (the paper's dp) at every resolution, fluid started in the linear shear "
      "profile, neutrally buoyant cylinders (Newton-Euler), contact range a/18.75 and "
      "strength 100, magnetic field re-solved after 0.01 a of motion (forces held in "
      "between), transport velocity with p_t = rho c_flow^2 (c_flow: the speed of sound "
      "without the magnetic loads) and no background pressure in the equation of state. "
      "sigma* = mean of both wall stresses "
      "over the last 0.5 strain (up to gdot t = 8 simulated; rows with strain 3 were run when "
      "the limit was 3); steady_reached: three "
      "successive windows within 2e-3. magnetics: fe (deal.II), sph (the paper's SPH "
      "formulation), sph-interface (Magnetics/SPH formulation = interface, sph/magnetostatics.h "
      "M6-M8). viscous_step: explicit, dt <= 0.0625 h^2/nu; implicit, "
      "the backward-Euler viscous step (sph/implicit_viscosity.h), dt from the acoustic CFL "
      "and contact limits; crank-nicolson (monolithic): the theta = 1/2 step with the "
      "cylinders' velocities solved with the fluid's (SPH/body coupling = monolithic); explicit "
      "shift: the transport velocity's shift tau/2 b with the explicit step's tau instead of "
      "the run's dt (SPH/transport shift time = explicit). "
      "contact_step: explicit, dt <= 0.2 sqrt(m/2k); implicit, the contact "
      "force linearised in the body update (Contact/implicit, sph/contact_force.h), no contact "
      "limit. projection-two-level: the incompressible step of verify time-to-solution "
      "(verification/time_integrations.h). Runs one after the other on 2 threads. The full "
      "study's rows start at a/dp = 9 (the a/dp = 6 run is the quick row); a stopped run "
      "continues from its checkpoint when the study is rerun, and its wall time counts all "
      "its parts. Reference: Kang et al. (2012), Stokes-flow DNS.";

  run_cases_in_parallel(
      cases.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const Table1Case& c = cases[k];
        const std::string directory =
            "build/verification/table1/" + c.label() + (options.quick ? "_quick" : "");
        const bool interface = c.magnetics == "sph-interface";
        std::vector<std::string> overrides = {
            "Magnetics/solver=" + std::string(interface ? "sph" : c.magnetics),
            "Magnetics/Mason number=" + ResultsTable::number(c.mason),
            "SPH/particles per radius=" + ResultsTable::number(c.a_over_dp),
            "SPH/viscous step=" + c.viscous_step(),
            std::string("Contact/implicit=") + (c.implicit_contact ? "true" : "false"),
            "Output/directory=" + directory};
        if (interface)
          overrides.push_back("Magnetics/SPH formulation=interface");
        else if (c.magnetics == "sph")
          overrides.push_back("Magnetics/SPH formulation=paper");
        if (c.crank_nicolson_monolithic)
          overrides.push_back("SPH/body coupling=monolithic");
        if (c.explicit_transport_shift)
          overrides.push_back("SPH/transport shift time=explicit");
        if (!c.integration.empty())
          for (const auto& setting : time_integration(c.integration).overrides)
            overrides.push_back(setting);
        Scene scene = read_table1_scene(overrides);
        RunOptions run_options;
        // One case at a time (workers = 1): the run's own header and progress lines (time,
        // steps/s, ETA) follow the runner's "started" line.
        run_options.print = true;
        // A run stopped before it finished continues from its checkpoint.
        const std::optional<Checkpoint> checkpoint =
            checkpoint_to_continue(directory, scene, "table1", c.label());
        if (checkpoint)
          run_options.resume = &*checkpoint;
        const RunResult result = simulate(scene, run_options);
        const double reference = scene.reference_sigma_star();
        const double sigma = result.steady.sigma_star;
        std::lock_guard<std::mutex> lock(mutex);
        if (!result.completed) {
          ++failures;
          std::cerr << "table1: " << c.magnetics << " Mn = " << c.mason << " a/dp = " << c.a_over_dp
                    << " failed: " << result.failure << "\n";
        }
        const double strain = result.steps * result.time_step * scene.flow.shear_rate_amplitude;
        rows[k] = {c.magnetics,
                   c.viscous_step_label(),
                   scene.contact.implicit ? "implicit" : "explicit",
                   ResultsTable::number(c.mason),
                   ResultsTable::number(c.a_over_dp),
                   result.completed ? ResultsTable::number(sigma, 5) : "nan",
                   ResultsTable::number(reference, 4),
                   result.completed ? ResultsTable::number(100 * (sigma / reference - 1), 3)
                                    : "nan",
                   ResultsTable::number(result.wall_time_s, 4),
                   options.quick ? "1" : "0",
                   result.steady.settled ? "1" : "0",
                   ResultsTable::number(strain, 4),
                   ResultsTable::number(result.steady.previous_window, 5),
                   ResultsTable::number(result.chain.tilt_deg, 4),
                   ResultsTable::number(result.smallest_gap / scene.particle_spacing(), 3),
                   std::to_string(result.magnetic_solves),
                   ResultsTable::number(result.magnetic_time_s, 4),
                   std::to_string(result.particles),
                   std::to_string(result.steps)};
        done[k] = true;
        std::cerr << "table1: " << c.magnetics << " Mn = " << c.mason << " a/dp = " << c.a_over_dp
                  << ": sigma* = " << sigma << " (Kang " << reference << "), tilt "
                  << result.chain.tilt_deg << " deg, " << result.wall_time_s << " s\n";
        ResultsTable partial = table;
        for (std::size_t r = 0; r < rows.size(); ++r)
          if (done[r])
            partial.add_row(rows[r]);
        partial.write(options.results_directory, "Verification table (paper, Table 1)", command,
                      notes);
      },
      /*workers=*/1, // one run at a time on all cores: the FE solver (gmsh, Trilinos) is
                     // not re-entrant
      [&](std::size_t k) { return cases[k].label(); });
  for (const auto& row : rows)
    table.add_row(row);
  table.write(options.results_directory, "Verification table (paper, Table 1)", command, notes);
  std::cerr << "wrote " << options.results_directory << "/table1.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

// ./magchain verify table1-sensitivity: the modelling and coupling parameters of the
// chain runs varied one at a time around the table1 defaults (a/dp = 6, FE magnetics):
// contact range and strength, the transport pressure, the magnetic re-solve distance, the
// film cut-off and the density variation (c twice as high); sigma*, tilt and gap. Every variant
// exists twice: with the speed of sound from the flow (the default since the Mn = 0.016 excess was
// traced to it) and, as measured before that, with the cylinders' magnetic loads in it (labels
// ..._cmag_...).
int run_table1_sensitivity(const StudyOptions& options) {
  struct Variant {
    std::string label, parameter, value;
  };
  const std::vector<Variant> variants = {
      {"baseline", "baseline", ""},
      {"contact_range_half", "Contact/range", "0.0333333 mm"},
      {"contact_range_double", "Contact/range", "0.133333 mm"},
      {"contact_range_quarter", "Contact/range", "0.0166667 mm"},
      {"contact_strength_300", "Contact/strength", "300"},
      {"transport_0.3", "SPH/transport pressure", "0.3"},
      {"transport_3", "SPH/transport pressure", "3"},
      {"resolve_0.003", "Magnetics/re-solve distance", "0.003"},
      {"resolve_0.03", "Magnetics/re-solve distance", "0.03"},
      {"film_0.5", "Lubrication/cutoff", "0.5"},
      {"film_1", "Lubrication/cutoff", "1"},
      {"film_2", "Lubrication/cutoff", "2"},
      {"density_variation_0.0025", "SPH/density variation", "0.0025"}};
  const std::vector<double> masons =
      options.quick ? std::vector<double>{0.016} : std::vector<double>{0.016, 0.16};
  struct Run {
    double mason;
    bool magnetic_loads_in_speed_of_sound;
    Variant variant;
    std::string label() const {
      return variant.label + (magnetic_loads_in_speed_of_sound ? "_cmag" : "") + "_mn" +
             ResultsTable::number(mason);
    }
  };
  // The former rows (c with the magnetic loads) were measured with the explicit viscous
  // step; the rows around the current default use the implicit one, within 0.06 % of the
  // explicit step for this chain at Mn = 0.016 (verify table1 --quick) in half the steps.
  auto viscous_step = [](const Run& run) {
    return run.magnetic_loads_in_speed_of_sound ? "explicit" : "implicit";
  };
  std::vector<Run> runs;
  for (double mason : masons)
    for (const bool loads_in_c : {false, true})
      for (const auto& v : variants)
        runs.push_back({mason, loads_in_c, v});
  runs = select_cases(runs, options);
  ResultsTable table("table1-sensitivity",
                     {"mason", "speed_of_sound", "viscous_step", "parameter", "value", "sigma_star",
                      "reference", "error_percent", "tilt_deg", "smallest_gap_over_dp",
                      "magnetic_solves", "wall_time_s", "steady_reached", "quick"});
  table.keep_other_cases({"mason", "speed_of_sound", "parameter", "value"});
  std::vector<std::vector<std::string>> rows(runs.size());
  std::vector<bool> done(runs.size(), false);
  int failures = 0;
  const std::string command =
      std::string("./magchain verify table1-sensitivity") + (options.quick ? " --quick" : "");
  const std::string notes =
      "cases/table1_chain8.prm at a/dp = 6 with FE magnetics, one parameter changed per row "
      "(baseline: Contact/range = a/18.75 = 0.0667 mm, Contact/strength = 100, "
      "SPH/transport pressure = 1 (p_t = rho c_flow^2, c_flow the speed of sound without "
      "the magnetic loads), Magnetics/re-solve distance = 0.01 a, Lubrication/cutoff = 0: "
      "no sub-grid film (pinned; the film rows switch it on with h_c in particle spacings), "
      "SPH/density variation = 0.01 (its row: 0.0025, c twice as high)). "
      "speed_of_sound = flow: c from the flow alone (the default, c = 0.40 m/s); "
      "flow+magnetic: SPH/magnetic loads in speed of sound = true, c also from the "
      "cylinders' largest magnetic force per mass (c = 1.31 m/s at Mn = 0.016), as every "
      "run was before the Mn = 0.016 excess was traced to it. viscous_step: explicit for the "
      "flow+magnetic rows (as measured then), implicit (sph/implicit_viscosity.h) for the "
      "flow rows. sigma* over the last 0.5 of "
      "gdot t = 8 (or earlier if steady); steady_reached: 1 if three successive windows "
      "agreed within 2e-3 before gdot t = 8, 0 if not (sigma* is then only the last window's), "
      "empty for the rows measured before the column was added. --only LABEL_mnMASON,... (e.g. "
      "film_2_mn0.016, or "
      "film_2_cmag_mn0.016 for the former speed of sound) reruns some rows and keeps the "
      "others.";
  auto write = [&](ResultsTable& t) {
    t.write(options.results_directory, "Table 1 chain: sensitivity to model parameters", command,
            notes);
  };
  run_cases_in_parallel(
      runs.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const Run& run = runs[k];
        std::vector<std::string> overrides = {
            "Magnetics/solver=fe",
            "Magnetics/Mason number=" + ResultsTable::number(run.mason),
            "SPH/particles per radius=6",
            "Lubrication/cutoff=0",
            std::string("SPH/viscous step=") + viscous_step(run),
            std::string("SPH/magnetic loads in speed of sound=") +
                (run.magnetic_loads_in_speed_of_sound ? "true" : "false"),
            "Output/directory=build/verification/table1-sensitivity/" + run.label()};
        if (run.variant.parameter != "baseline")
          overrides.push_back(run.variant.parameter + "=" + run.variant.value);
        const Scene scene = read_table1_scene(overrides);
        RunOptions run_options;
        // One case at a time (workers = 1): the run's own header and progress lines (time,
        // steps/s, ETA) follow the runner's "started" line.
        run_options.print = true;
        const RunResult result = simulate(scene, run_options);
        const double reference = scene.reference_sigma_star();
        const double sigma = result.steady.sigma_star;
        std::lock_guard<std::mutex> lock(mutex);
        if (!result.completed) {
          ++failures;
          std::cerr << "table1-sensitivity: " << run.variant.parameter << " = " << run.variant.value
                    << " failed: " << result.failure << "\n";
        }
        rows[k] = {ResultsTable::number(run.mason),
                   run.magnetic_loads_in_speed_of_sound ? "flow+magnetic" : "flow",
                   viscous_step(run),
                   run.variant.parameter,
                   run.variant.value,
                   result.completed ? ResultsTable::number(sigma, 5) : "nan",
                   ResultsTable::number(reference, 4),
                   result.completed ? ResultsTable::number(100 * (sigma / reference - 1), 3)
                                    : "nan",
                   ResultsTable::number(result.chain.tilt_deg, 4),
                   ResultsTable::number(result.smallest_gap / scene.particle_spacing(), 3),
                   std::to_string(result.magnetic_solves),
                   ResultsTable::number(result.wall_time_s, 4),
                   result.steady.settled ? "1" : "0",
                   options.quick ? "1" : "0"};
        done[k] = true;
        std::cerr << "table1-sensitivity: Mn = " << run.mason << ", " << run.variant.parameter
                  << " " << run.variant.value << ": sigma* = " << sigma << ", "
                  << result.wall_time_s << " s\n";
        ResultsTable partial = table;
        for (std::size_t r = 0; r < rows.size(); ++r)
          if (done[r])
            partial.add_row(rows[r]);
        write(partial);
      },
      /*workers=*/1, [&](std::size_t k) { return runs[k].label(); });
  for (const auto& row : rows)
    table.add_row(row);
  write(table);
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("table1",
                 "Chain of 8 cylinders in steady shear: sigma* against Kang et al. (Table 1)",
                 run_table1, /*selectable_cases=*/true);
const StudyRegistration sensitivity_registration(
    "table1-sensitivity",
    "Table 1 chain at a/dp = 6: contact, transport pressure, re-solve distance, film cut-off",
    run_table1_sensitivity, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
