// ./magchain verify fixed-cylinder [--quick]: a cylinder held fixed (no translation, no
// rotation) in the periodic channel, in body-force-driven Poiseuille flow
// (cases/fixed_cylinder_poiseuille.prm: the drag) and in wall-driven shear
// (cases/fixed_cylinder_shear.prm: the torque), against the Stokes-flow loads of the same
// periodic cell (verification/reference/stokes_cylinder.h, solve_fixed_cylinder; deal.II, no
// SPH code). The loads are the means over the last quarter of the run (t >= 0.75 H^2/nu).
//
// Why the shear torque: a free cylinder turns at Omega* = -T0/T1 (T0 this torque, T1 that of
// a cylinder turning in fluid at rest). A fixed cylinder has Omega = 0, so the traction
// correction -2 pi eta a^2 Omega of the free cylinder's torque (sph/rigid_cylinders.h) is
// absent here: the error of T0 is the pair forces' alone, and what remains of the free
// rotation's error (verify free-cylinder) belongs to T1.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "verification/case_runner.h"
#include "verification/reference/stokes_cylinder.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

// rotating: walls at rest, fluid started at rest, the cylinder held in place and turned at
// Omega = -gdot/2 (the fluid's rotation rate in the shear case): its torque is T1 Omega.
enum class Flow { poiseuille, shear, rotating };

struct FixedCylinderCase {
  Flow flow;
  double a_over_dp;
  double offset_over_a = 0;        // (H/2 - y_c) / a
  bool transport_velocity = true;  // the default with cylinders
  double background_pressure = 0;  // p_b / (rho c^2), with the transport velocity off
  bool corrected_viscosity = true; // SPH/viscous operator
  double density_factor = 1;       // rho / rho of the case file (Re scales with it)
};

const char* flow_name(Flow f) {
  return f == Flow::poiseuille ? "poiseuille" : f == Flow::shear ? "shear" : "rotating";
}

int run_fixed_cylinder(const StudyOptions& options) {
  std::vector<FixedCylinderCase> cases;
  if (options.quick) {
    for (double r : {6.0, 4.0})
      for (Flow f : {Flow::poiseuille, Flow::shear, Flow::rotating})
        cases.push_back({f, r});
  } else {
    // The most expensive first, so that the two workers finish together.
    for (double r : {12.0, 8.0, 6.0, 4.0})
      for (Flow f : {Flow::poiseuille, Flow::shear, Flow::rotating})
        cases.push_back({f, r});
    // Off-centre (y_c = H/2 - a): drag and torque in both flows.
    for (Flow f : {Flow::poiseuille, Flow::shear})
      cases.push_back({f, 8, 1});
    // Sensitivity at a/dp = 8: the former particle transport (background pressure 0.05 in
    // the equation of state), the uncorrected Morris operator; at a/dp = 6: Re / 4.
    for (Flow f : {Flow::poiseuille, Flow::shear}) {
      cases.push_back({f, 8, 0, false, 0.05});
      cases.push_back({f, 8, 0, true, 0, false});
      cases.push_back({f, 6, 0, true, 0, true, 0.25});
    }
  }
  const double a = 0.00125, H = 8 * a, L = 8 * a;
  // Stokes reference of each cell (Q3, 2 refinements: 1e-6 of the converged loads, see
  // verification/results/stokes-fixed-cylinder.md), per unit body force f = 1 N/m^3 and per
  // unit shear rate gdot = 1 1/s, eta = 1; the loads are linear in both.
  std::map<double, reference::FixedCylinderResult> stokes;
  // T1: the torque on the centred cylinder turning at Omega = 1 with the walls at rest.
  reference::StokesOptions q3;
  q3.degree = 3;
  q3.refinements = 2;
  const double stokes_t1 =
      reference::solve_channel_cylinder(a, H, L, 1.0, q3).cylinder_turning.volume;
  for (const auto& c : cases)
    if (!stokes.count(c.offset_over_a)) {
      reference::StokesOptions o;
      o.degree = 3;
      o.refinements = 2;
      stokes[c.offset_over_a] =
          reference::solve_fixed_cylinder(a, H, L, 0.5 * H - c.offset_over_a * a, 1.0, o);
    }
  ResultsTable table("fixed-cylinder",
                     {"flow", "a_over_dp", "offset_over_a", "transport_velocity",
                      "background_pressure", "viscous_operator", "reynolds", "drag_sph",
                      "drag_reference", "drag_error_percent", "torque_sph", "torque_reference",
                      "torque_error_percent", "lift_sph", "late_change_percent", "particles",
                      "steps", "wall_time_s", "quick"});
  std::vector<std::vector<std::string>> rows(cases.size());
  std::vector<double> torques(cases.size(), NAN); // SPH mean torque [N m/m]
  int failures = 0;
  run_cases_in_parallel(cases.size(), [&](std::size_t k, std::mutex& mutex) {
    const auto& c = cases[k];
    const std::string file = c.flow == Flow::poiseuille ? "cases/fixed_cylinder_poiseuille.prm"
                                                        : "cases/fixed_cylinder_shear.prm";
    const double omega = -0.5; // rotating: -gdot/2 of the shear case [1/s]
    const double yc = 0.5 * H - c.offset_over_a * a;
    std::vector<std::string> overrides = {
        "SPH/particles per radius=" + ResultsTable::number(c.a_over_dp),
        "Particles/centers=" + ResultsTable::number(0.5 * L, 12) + "," +
            ResultsTable::number(yc, 12),
        "SPH/threads=1",
        std::string("SPH/transport velocity=") + (c.transport_velocity ? "on" : "off"),
        "SPH/background pressure=" + ResultsTable::number(c.background_pressure),
        std::string("SPH/viscous operator=") +
            (c.corrected_viscosity ? "corrected morris" : "morris")};
    if (c.flow == Flow::rotating)
      overrides.insert(overrides.end(),
                       {"Flow/mode=rest", "Flow/initial velocity=rest",
                        "Particles/angular velocity=" + ResultsTable::number(omega) + " rad/s"});
    Scene scene = read_scene(file, overrides);
    if (c.density_factor != 1) {
      // Lower Re at the same viscosity and velocities: rho and g / rho scale together.
      overrides.push_back("Fluid/particle Reynolds number=" +
                          ResultsTable::number(0.05 * c.density_factor, 12));
      overrides.push_back(
          "Flow/body force=" + ResultsTable::number(scene.flow.body_force / c.density_factor, 12) +
          " m/s^2");
      overrides.push_back(
          "Time/end time=" + ResultsTable::number(scene.end_time() * c.density_factor, 12) + " s");
      scene = read_scene(file, overrides);
    }
    const double eta = scene.fluid.viscosity, rho = scene.fluid.density;
    const double nu = eta / rho;
    // Velocity scale: the centreline speed g H^2/(8 nu) of the Poiseuille flow without the
    // cylinder, or the wall speed gdot H / 2 (5 mm/s in both case files).
    const double U = c.flow == Flow::poiseuille ? scene.flow.poiseuille_speed(H, nu)
                     : c.flow == Flow::shear    ? scene.flow.wall_speed(H)
                                                : std::abs(omega) * a;
    RunOptions run_options;
    run_options.load_average_from = 0.75 * scene.end_time();
    const RunResult r = simulate_case(scene, run_options);
    // Reference loads scaled from f = 1, gdot = 1, eta = 1 (Stokes flow is linear in them).
    const auto& ref = stokes.at(c.offset_over_a);
    const reference::StokesLoad& ref_load = c.flow == Flow::poiseuille ? ref.poiseuille : ref.shear;
    const double scale = c.flow == Flow::poiseuille ? rho * scene.flow.body_force
                                                    : eta * scene.flow.shear_rate_amplitude;
    double drag_ref = scale * ref_load.force_x.volume / (eta * U);
    double torque_ref = scale * ref_load.torque.volume / (eta * U * a);
    if (c.flow == Flow::rotating) {
      if (c.offset_over_a != 0)
        throw std::logic_error("fixed-cylinder: the rotating case is centred only");
      drag_ref = 0;
      torque_ref = eta * omega * stokes_t1 / (eta * U * a);
    }
    const double reynolds = rho * U * a / eta;
    std::lock_guard<std::mutex> lock(mutex);
    auto percent = [](double value, double reference) {
      // No error where the reference vanishes by symmetry (centred: Poiseuille torque,
      // shear drag).
      return std::abs(reference) < 1e-6 ? std::string("nan")
                                        : ResultsTable::number(100 * (value / reference - 1), 3);
    };
    std::vector<std::string> row = {flow_name(c.flow),
                                    ResultsTable::number(c.a_over_dp),
                                    ResultsTable::number(c.offset_over_a),
                                    c.transport_velocity ? "1" : "0",
                                    ResultsTable::number(c.background_pressure),
                                    c.corrected_viscosity ? "corrected" : "morris",
                                    ResultsTable::number(reynolds, 3)};
    if (!r.completed || r.hydrodynamic_mean.empty() || r.hydrodynamic_mean_steps == 0) {
      ++failures;
      std::cerr << "fixed-cylinder: " << flow_name(c.flow) << " a/dp = " << c.a_over_dp
                << " failed: " << r.failure << "\n";
      for (int i = 0; i < 8; ++i)
        row.push_back("nan");
    } else {
      const auto& mean = r.hydrodynamic_mean[0];
      const auto& late = r.hydrodynamic_mean_late[0];
      const double drag = mean.force_x / (eta * U), torque = mean.torque / (eta * U * a);
      // Change of the primary load between the whole averaging window and its late half.
      const double primary = c.flow == Flow::poiseuille ? mean.force_x : mean.torque;
      const double primary_late = c.flow == Flow::poiseuille ? late.force_x : late.torque;
      torques[k] = mean.torque;
      row.insert(row.end(), {ResultsTable::number(drag, 5), ResultsTable::number(drag_ref, 6),
                             percent(drag, drag_ref), ResultsTable::number(torque, 5),
                             ResultsTable::number(torque_ref, 6), percent(torque, torque_ref),
                             ResultsTable::number(mean.force_y / (eta * U), 3),
                             ResultsTable::number(100 * (primary_late / primary - 1), 2)});
      std::cerr << "fixed-cylinder: " << flow_name(c.flow) << " a/dp = " << c.a_over_dp
                << ", offset " << c.offset_over_a << " a: F/(eta U) = " << drag << " (Stokes "
                << drag_ref << "), T/(eta U a) = " << torque << " (Stokes " << torque_ref << "), "
                << r.wall_time_s << " s\n";
    }
    row.insert(row.end(), {std::to_string(r.particles), std::to_string(r.steps),
                           ResultsTable::number(r.wall_time_s, 3), options.quick ? "1" : "0"});
    rows[k] = row;
  });
  for (const auto& row : rows)
    if (!row.empty())
      table.add_row(row);
  const std::string command =
      std::string("./magchain verify fixed-cylinder") + (options.quick ? " --quick" : "");
  table.write(
      options.results_directory, "Fixed cylinder in Poiseuille and in shear flow", command,
      "A cylinder of radius a held at rest (no translation, no rotation) at (L/2, H/2 - "
      "offset) in the periodic channel H = L = 8a. poiseuille: cases/fixed_cylinder_poiseuille.prm "
      "(walls at rest, body force g along x on the fluid, started at rest); shear: "
      "cases/fixed_cylinder_shear.prm (walls at -/+U, started in the linear profile); rotating: "
      "the same with the walls and the fluid at rest and the cylinder turned at Omega = -gdot/2 "
      "= -0.5 rad/s (Particles/angular velocity; its torque is T1 Omega). All run "
      "to t = H^2/nu; the loads are the means over t >= 0.75 H^2/nu. drag = F_x / (eta U), "
      "torque = T / (eta U a), lift = F_y / (eta U), U = the Poiseuille centreline speed "
      "g H^2 / (8 nu), the wall speed (5 mm/s in both) or |Omega| a (rotating), reynolds = "
      "rho U a / eta. reference: "
      "the Stokes-flow loads of the same periodic cell (Q3/Q2, 2 refinements; "
      "./magchain verify stokes-cylinder, stokes-fixed-cylinder.md); error_percent = sph / "
      "reference - 1 (nan where the load vanishes by symmetry). The SPH torque of a cylinder at "
      "rest is the pair forces' alone (the traction correction -2 pi eta a^2 Omega of "
      "sph/rigid_cylinders.h vanishes at Omega = 0); the rotating rows include it. "
      "late_change_percent: mean over the last "
      "half of the window against the whole window (steadiness). Defaults: transport velocity "
      "on, corrected Morris viscous operator; the other rows are the sensitivity to them and "
      "to Re (the density divided by 4 at the same viscosity and velocities).");
  std::cerr << "wrote " << options.results_directory << "/fixed-cylinder.{csv,md}\n";

  // The free rotation from the two fixed-cylinder torques, Omega* = -T0 / T1 (Stokes flow is
  // linear: the torque of a cylinder turning at Omega in shear is T0 + Omega T1), per a/dp
  // with the default settings, against the Stokes ratio and verify free-cylinder.
  const double stokes_ratio = reference::free_rotation_ratio(0.25, 1.0);
  ResultsTable balance("fixed-cylinder-rotation",
                       {"a_over_dp", "T0_error_percent", "T1_error_percent", "implied_ratio",
                        "stokes_ratio", "implied_error_percent", "quick"});
  auto is_default = [](const FixedCylinderCase& x) {
    return x.offset_over_a == 0 && x.transport_velocity && x.corrected_viscosity &&
           x.density_factor == 1;
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& c = cases[k];
    if (c.flow != Flow::shear || !is_default(c))
      continue;
    for (std::size_t j = 0; j < cases.size(); ++j)
      if (cases[j].flow == Flow::rotating && is_default(cases[j]) &&
          cases[j].a_over_dp == c.a_over_dp && std::isfinite(torques[k]) &&
          std::isfinite(torques[j])) {
        // Both case files: eta = 1 Pa s, gdot = 1 1/s; rotating at Omega = -0.5 1/s.
        const double gdot = 1, omega = -0.5;
        const double t0_ref = stokes.at(0.0).shear.torque.volume * gdot;
        const double t1 = torques[j] / omega;
        const double ratio = (-torques[k] / t1) / (-0.5 * gdot);
        balance.add_row({ResultsTable::number(c.a_over_dp),
                         ResultsTable::number(100 * (torques[k] / t0_ref - 1), 3),
                         ResultsTable::number(100 * (t1 / stokes_t1 - 1), 3),
                         ResultsTable::number(ratio, 5), ResultsTable::number(stokes_ratio, 7),
                         ResultsTable::number(100 * (ratio / stokes_ratio - 1), 3),
                         options.quick ? "1" : "0"});
      }
  }
  balance.write(options.results_directory, "Free rotation implied by the fixed-cylinder torques",
                command,
                "From the rows of fixed-cylinder.csv with the default settings (centred, H = L = "
                "8a, eta = 1 Pa s, gdot = 1 1/s): T0 = the torque on the cylinder held at rest "
                "in shear, T1 = the torque of the rotating row over its Omega (pair forces plus "
                "the traction correction -2 pi eta a^2 Omega), each against the Stokes value of "
                "the cell; implied_ratio = (-T0/T1) / (-gdot/2), the rotation rate a free "
                "cylinder would take if its torque were T0 + Omega T1, against the Stokes ratio "
                "(verify stokes-cylinder) and to be compared with verify free-cylinder.");
  std::cerr << "wrote " << options.results_directory << "/fixed-cylinder-rotation.{csv,md}\n";
  return failures == 0 ? 0 : 1;
}

const StudyRegistration
    registration("fixed-cylinder",
                 "Fixed cylinder: drag in Poiseuille flow and torque in shear vs a/dp, against "
                 "the Stokes reference",
                 run_fixed_cylinder);

} // namespace
} // namespace magchain::verification
