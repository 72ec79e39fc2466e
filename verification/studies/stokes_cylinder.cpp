// ./magchain verify stokes-cylinder [--quick]: the Stokes-flow reference for the free-cylinder
// study (verification/studies/free_cylinder.cpp). A torque-free cylinder at the centre of a
// periodic Couette channel turns at Omega* = -T0/T1 (T0: cylinder held, walls at -/+U; T1:
// walls held, cylinder at Omega = 1); the table gives Omega* / (-gdot/2) for the
// confinements of that study (2a/H = 0.25 and 0.125, L = H), its convergence under global
// refinement for Q2/Q1 and Q3/Q2, the trend towards the unbounded value 1, and one longer
// period L = 2H. Solver: verification/reference/stokes_cylinder.h (deal.II, no SPH code).
#include "verification/reference/stokes_cylinder.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

struct StokesRun {
  double confinement;
  double length_over_H;
  unsigned int degree;
  unsigned int refinements;
};

int run_stokes_cylinder(const StudyOptions& options) {
  std::vector<StokesRun> runs;
  auto add = [&](double confinement, double length_over_H, unsigned int degree, unsigned int from,
                 unsigned int to) {
    for (unsigned int r = from; r <= to; ++r)
      runs.push_back({confinement, length_over_H, degree, r});
  };
  if (options.quick) {
    for (double c : {0.25, 0.125}) {
      add(c, 1, 2, 1, 3);
      add(c, 1, 3, 2, 2);
    }
  } else {
    add(0.25, 1, 2, 0, 4);
    add(0.25, 1, 3, 0, 3);
    add(0.125, 1, 2, 0, 3);
    add(0.125, 1, 3, 0, 3);
    for (double c : {0.0625, 0.03125, 0.015625})
      add(c, 1, 3, 1, 2);
    add(0.25, 2, 3, 1, 2);
  }
  const double a = 0.00125, eta = 1, pi = 3.14159265358979323846;
  std::vector<reference::StokesCylinderResult> results;
  for (const auto& run : runs) {
    reference::StokesOptions o;
    o.degree = run.degree;
    o.refinements = run.refinements;
    const double H = 2 * a / run.confinement;
    results.push_back(reference::solve_channel_cylinder(a, H, run.length_over_H * H, eta, o));
    const auto& r = results.back();
    std::cerr << "stokes-cylinder: 2a/H = " << run.confinement << ", L/H = " << run.length_over_H
              << ", Q" << run.degree << ", " << run.refinements << " refinements, " << r.dofs
              << " dofs: ratio " << ResultsTable::number(r.ratio, 10) << " (boundary form "
              << ResultsTable::number(r.ratio_boundary, 10) << "), " << r.wall_time_s << " s\n";
  }
  // Reference of each configuration: its finest run of the highest degree (self-convergence).
  ResultsTable table("stokes-cylinder",
                     {"confinement_2a_over_H", "length_over_H", "degree", "refinements", "cells",
                      "dofs", "T0_over_2pi_eta_a2_gdot", "T1_over_rotlet", "ratio_boundary",
                      "ratio_volume", "reference", "relative_error", "wall_time_s", "quick"});
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::size_t best = k;
    for (std::size_t j = 0; j < runs.size(); ++j)
      if (runs[j].confinement == runs[k].confinement &&
          runs[j].length_over_H == runs[k].length_over_H &&
          (runs[j].degree > runs[best].degree ||
           (runs[j].degree == runs[best].degree && runs[j].refinements > runs[best].refinements)))
        best = j;
    const auto& r = results[k];
    const double gdot = 1;
    table.add_row(
        {ResultsTable::number(runs[k].confinement), ResultsTable::number(runs[k].length_over_H),
         std::to_string(runs[k].degree), std::to_string(runs[k].refinements),
         std::to_string(r.cells), std::to_string(r.dofs),
         ResultsTable::number(r.walls_moving.volume / (2 * pi * eta * a * a * gdot), 10),
         ResultsTable::number(
             r.cylinder_turning.volume / reference::unbounded_rotlet_torque(a, eta, 1), 10),
         ResultsTable::number(r.ratio_boundary, 10), ResultsTable::number(r.ratio, 10),
         ResultsTable::number(results[best].ratio, 10),
         ResultsTable::number(r.ratio / results[best].ratio - 1, 3),
         ResultsTable::number(r.wall_time_s, 3), options.quick ? "1" : "0"});
  }
  const std::string command =
      std::string("./magchain verify stokes-cylinder") + (options.quick ? " --quick" : "");
  table.write(
      options.results_directory,
      "Stokes-flow rotation of a torque-free cylinder in a periodic Couette channel", command,
      "Cylinder radius a at the centre of [0, L] x [0, H], periodic in x, walls at -/+U "
      "(gdot = 2U/H), Stokes flow, eta = 1 (the ratio does not depend on a or eta). "
      "ratio = Omega* / (-gdot/2) with Omega* = -T0/T1: T0 torque with the cylinder held and "
      "the walls moving (column T0_over_2pi_eta_a2_gdot = T0 / (2 pi eta a^2 gdot); -1 in "
      "unbounded shear), T1 torque with the walls held and the cylinder at Omega = 1 "
      "(column T1_over_rotlet = T1 / (-4 pi eta a^2), 1 for the unbounded rotlet). "
      "ratio_volume from the volume (reaction) torque -int sigma(u_h, p_h) : grad v_h with "
      "v_h the rigid rotation at the circle's DoFs, ratio_boundary from the surface "
      "integral of (x - c) x sigma n; the volume form converges like h^(2k) and is the "
      "reported value. reference: the finest run of the highest degree of the same "
      "configuration (self-convergence); relative_error = ratio_volume / reference - 1. "
      "deal.II Taylor-Hood Q_k/Q_(k-1), degree = k, MappingQ(k), plate_with_a_hole mesh "
      "(square of half-side min(L, H)/4 around the circle, graded towards it for weak "
      "confinement), refinements = global refinements, UMFPACK. The unbounded trend is "
      "1 - ratio = 0.462 (2a/H)^2 at 2a/H = 0.25 and 0.458 (2a/H)^2 as 2a/H -> 0 (L = H). Checks "
      "(tests/reference/"
      "test_stokes_cylinder.cpp): the annulus a < r < R against the exact torque "
      "-4 pi eta Omega a^2 R^2 / (R^2 - a^2), rigid co-rotation exerts no torque, the "
      "channel T1 tends to the rotlet -4 pi eta a^2 as H grows, independence of a and eta.");
  std::cerr << "wrote " << options.results_directory << "/stokes-cylinder.{csv,md}\n";
  return 0;
}

const StudyRegistration registration(
    "stokes-cylinder",
    "Stokes-flow free rotation of a centred cylinder in a periodic Couette channel (FE reference "
    "for free-cylinder)",
    run_stokes_cylinder);

} // namespace
} // namespace magchain::verification
