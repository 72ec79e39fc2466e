// ./magchain verify chain-stability [--quick]: the Table 1 chain under hard conditions
// (strong fields down to Mn = 0.005, susceptibility up to chi = 10, gaps of one particle
// spacing, particle Reynolds numbers 1000 times apart): each run must either complete (chain
// held or broken physically) or stop with a clear message; the table records which, with the
// chain's tilt and smallest gap.
#include "sph/periodic.h"
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"

#include <cmath>
#include <iostream>

namespace magchain::verification {
namespace {

int run_chain_stability(const StudyOptions& options) {
  constexpr double table1_re_p = 0.00625;
  struct Case {
    double mason, chi;
    bool implicit_viscosity; // SPH/viscous step = implicit
    bool implicit_contact;   // Contact/implicit = true (with the implicit viscous step)
    double re_p = table1_re_p;
    // SPH/viscous step = crank-nicolson with SPH/body coupling = monolithic (for low Re_p,
    // where the partitioned body update of the implicit step diverges: verify body-coupling)
    bool crank_nicolson_monolithic = false;
    std::string label() const {
      return "mn" + ResultsTable::number(mason) + "_chi" + ResultsTable::number(chi) +
             (re_p != table1_re_p ? "_rep" + ResultsTable::number(re_p) : "") +
             (crank_nicolson_monolithic ? "_cn_monolithic"
                                        : (implicit_viscosity ? "_implicit" : "")) +
             (implicit_contact ? "_contact" : "");
    }
    std::string viscous_step() const {
      return crank_nicolson_monolithic ? "crank-nicolson (monolithic)"
                                       : (implicit_viscosity ? "implicit" : "explicit");
    }
  };
  // explicit; implicit viscous step; implicit viscous step and implicit contact (no contact
  // limit on dt, which binds in strong fields)
  std::vector<Case> cases;
  for (const auto& [implicit_viscosity, implicit_contact] :
       {std::pair{false, false}, {true, false}, {true, true}})
    for (auto [mason, chi] : {std::pair{0.005, 1.0}, {0.016, 10.0}, {0.005, 10.0}})
      cases.push_back({mason, chi, implicit_viscosity, implicit_contact});
  // Inertia 100 and 1000 times the paper's (Re = 250 and 2500: the step is then the acoustic
  // one), and a tenth of it with the step made for low Re_p.
  cases.push_back({0.16, 1.0, false, false, 0.625});
  cases.push_back({0.16, 1.0, false, false, 6.25});
  cases.push_back({0.16, 1.0, true, false, 0.000625, true});
  cases = select_cases(cases, options);
  const double strain = options.quick ? 0.5 : 2.0;
  ResultsTable table("chain-stability",
                     {"mason", "chi", "re_p", "a_over_dp", "viscous_step", "contact_step", "strain",
                      "completed", "failure", "tilt_deg", "smallest_gap_over_dp",
                      "largest_bond_gap_over_a", "speed_of_sound", "time_step", "wall_time_s",
                      "quick"});
  table.keep_other_cases({"mason", "chi", "re_p", "viscous_step", "contact_step"});
  std::vector<std::vector<std::string>> rows(cases.size());
  const std::string command =
      std::string("./magchain verify chain-stability") + (options.quick ? " --quick" : "");
  // after every run, so that a stopped study keeps its finished rows
  auto write_finished = [&] {
    ResultsTable finished = table;
    for (const auto& row : rows)
      if (!row.empty())
        finished.add_row(row);
    finished.write(
        options.results_directory, "Chain of 8 under strong fields: stability", command,
        "cases/table1_chain8.prm (a/dp = 6, FE magnetics, contact range a/18.75 and strength "
        "100) with Mn and chi changed; completed = 1: the run reached the end strain "
        "(the chain held or broke up physically), 0: it stopped with the message in "
        "failure. largest_bond_gap_over_a: the largest surface gap between cylinders that "
        "were neighbours in the initial chain, at the end, in radii (the chain has broken "
        "where it exceeds the contact range a/18.75 = 0.053 a by far). re_p: Fluid/particle "
        "Reynolds number (Table 1: 0.00625; set through the "
        "density, the cylinders neutrally buoyant). viscous_step: explicit (dt <= 0.0625 "
        "h^2/nu), implicit (the backward-Euler viscous step, sph/implicit_viscosity.h; dt from "
        "the acoustic CFL and contact limits) or crank-nicolson (monolithic): the implicit "
        "step with theta = 1/2 and the cylinders' velocities solved with the fluid's. "
        "contact_step: explicit (dt <= 0.2 sqrt(m/2k)) or implicit (the contact force "
        "linearised in the body update, Contact/implicit; no contact limit on dt).");
  };
  run_cases_in_parallel(
      cases.size(),
      [&](std::size_t k, std::mutex& mutex) {
        const Case& c = cases[k];
        const Scene scene = read_table1_scene(
            {"Magnetics/Mason number=" + ResultsTable::number(c.mason),
             "Particles/susceptibility=" + ResultsTable::number(c.chi),
             "Time/end strain=" + ResultsTable::number(strain), "Rheology/steady tolerance=1e-9",
             "Fluid/particle Reynolds number=" + ResultsTable::number(c.re_p),
             std::string("SPH/viscous step=") +
                 (c.crank_nicolson_monolithic ? "crank-nicolson"
                                              : (c.implicit_viscosity ? "implicit" : "explicit")),
             std::string("SPH/body coupling=") +
                 (c.crank_nicolson_monolithic ? "monolithic" : "partitioned"),
             std::string("Contact/implicit=") + (c.implicit_contact ? "true" : "false"),
             "Output/directory=build/verification/chain-stability/" + c.label() +
                 (options.quick ? "_quick" : "")});
        RunOptions run_options;
        CaseTimeReport time_report(scene.end_time());
        run_options.observers = {&time_report};
        run_options.print = false;
        const RunResult r = simulate(scene, run_options);
        // the chain's bonds at the end: cylinders k and k + 1 started as neighbours
        double largest_bond_gap = 0;
        for (std::size_t k = 0; k + 1 < r.cylinders.size(); ++k) {
          const auto& p = r.cylinders[k];
          const auto& q = r.cylinders[k + 1];
          double dx = q.x - p.x;
          dx = sph::nearest_image(dx, scene.domain.length);
          largest_bond_gap =
              std::max(largest_bond_gap, std::hypot(dx, q.y - p.y) - p.radius - q.radius);
        }
        std::lock_guard<std::mutex> lock(mutex);
        std::string failure = r.failure;
        for (char& ch : failure)
          if (ch == ',')
            ch = ';'; // one CSV field
        rows[k] = {ResultsTable::number(c.mason),
                   ResultsTable::number(c.chi),
                   ResultsTable::number(c.re_p),
                   "6",
                   c.viscous_step(),
                   c.implicit_contact ? "implicit" : "explicit",
                   ResultsTable::number(r.steps * r.time_step * scene.flow.shear_rate_amplitude, 4),
                   r.completed ? "1" : "0",
                   failure.empty() ? "-" : failure,
                   ResultsTable::number(r.chain.tilt_deg, 4),
                   ResultsTable::number(r.smallest_gap / scene.particle_spacing(), 3),
                   r.cylinders.empty()
                       ? "-"
                       : ResultsTable::number(largest_bond_gap / scene.particles.radius, 3),
                   ResultsTable::number(r.speed_of_sound, 4),
                   ResultsTable::number(r.time_step, 4),
                   ResultsTable::number(r.wall_time_s, 4),
                   options.quick ? "1" : "0"};
        std::cerr << "chain-stability: Mn = " << c.mason << ", chi = " << c.chi
                  << ", Re_p = " << c.re_p << ", " << c.viscous_step() << ": "
                  << (r.completed ? "completed" : r.failure) << ", tilt " << r.chain.tilt_deg
                  << " deg, smallest gap " << r.smallest_gap / scene.particle_spacing() << " dp, "
                  << r.wall_time_s << " s\n";
        write_finished();
      },
      /*workers=*/1, [&](std::size_t k) { return cases[k].label(); });
  std::cerr << "wrote " << options.results_directory << "/chain-stability.{csv,md}\n";
  return 0;
}

const StudyRegistration
    registration("chain-stability",
                 "Table 1 chain at Mn down to 0.005 and chi up to 10: holds, breaks or stops "
                 "cleanly",
                 run_chain_stability, /*selectable_cases=*/true);

} // namespace
} // namespace magchain::verification
