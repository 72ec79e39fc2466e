// ./magchain verify stokes-chain [--quick]: the Stokes-flow reference of the wall shear stress
// sigma* = sigma_xy / (eta gdot) for the paper's Table 1 geometry without magnetism: a
// vertical chain of N = 8 cylinders (a = 1.25 mm, surface gaps a/18.75) centred in the
// periodic Couette channel H = 25 mm, L = 12.5 mm, its centres held fixed, (a) not turning
// and (b) every cylinder torque-free (verification/reference/stokes_chain.h). N = 1 in the
// same channel cross-checks the fitted gmsh mesh against the plate_with_a_hole mesh of
// stokes_cylinder.h. Convergence under global refinement for Q2/Q1 and Q3/Q2, and the
// comparison with SPH's fixed-chain sigma* (measured runs, listed in sph_runs below).
#include "verification/reference/stokes_chain.h"
#include "verification/reference/stokes_cylinder.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include "src/input/input_error.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

// Table 1 geometry (cases/table1_chain8.prm).
constexpr double a = 0.00125, H = 0.025, L = 0.0125, gap = a / 18.75, eta = 1;

struct ChainRun {
  unsigned int cylinders;
  unsigned int degree;
  unsigned int refinements;
  std::string label() const {
    return "n" + std::to_string(cylinders) + "_q" + std::to_string(degree) + "_r" +
           std::to_string(refinements);
  }
};

// SPH runs of the same fixed chain (./magchain run; sigma* from summary.json), measured
// once (built at commit 6a1ce12, one thread, other jobs on the 2-core machine), not rerun by
// this study: SPH/transport pressure at its default 1 (times rho c^2).
struct SphRun {
  double a_over_dp;
  double sigma_star;
  double wall_time_s;
  const char* command;
};
const std::vector<SphRun> sph_runs = {
    {6, 4.20047017, 240.3,
     "./magchain run cases/table1_chain8.prm --set \"Particles/fixed=true\" --set "
     "\"Magnetics/Mason number=inf\" --set \"Time/end strain=2\" --set \"SPH/threads=1\" "
     "--set \"SPH/viscous step=explicit\" --set \"SPH/transport shift time=step\""},
    {9, 4.212281334, 1416.9,
     "./magchain run cases/table1_chain8.prm --set \"Particles/fixed=true\" --set "
     "\"Magnetics/Mason number=inf\" --set \"Time/end strain=2\" --set \"SPH/threads=1\" "
     "--set \"SPH/viscous step=explicit\" --set \"SPH/transport shift time=step\" "
     "--set \"SPH/particles per radius=9\""},
};

std::string rates_list(const std::vector<double>& rates) {
  // Omega_i / (-gdot/2), bottom cylinder first, gdot = 1.
  std::ostringstream s;
  for (std::size_t i = 0; i < rates.size(); ++i)
    s << (i ? ";" : "") << ResultsTable::number(rates[i] / -0.5, 6);
  return s.str();
}

int run_stokes_chain(const StudyOptions& options) {
  // Cheapest first: the table is rewritten after each run, so a stopped study keeps its rows.
  // N = 8 with Q3 and 2 refinements (425,835 DoFs) is left out: UMFPACK returns a solution
  // with |b - A x| / |b| of 3e2 to 2e6 there, which iterative refinement does not reduce (the
  // solver throws); neither MappingQ2, a finer coarse mesh (0.35 a) nor lengths scaled by
  // 800 change it. Not understood; Q2 up to 694,411 DoFs and Q3 up to 108,011 solve to
  // round-off and agree to 5e-8.
  const std::vector<ChainRun> all_runs =
      options.quick
          ? std::vector<ChainRun>{{1, 2, 0}, {1, 2, 1}, {8, 2, 0}, {8, 2, 1}}
          : std::vector<ChainRun>{{1, 2, 0}, {1, 2, 1}, {1, 2, 2}, {1, 3, 0}, {1, 3, 1}, {1, 3, 2},
                                  {8, 2, 0}, {8, 3, 0}, {8, 2, 1}, {8, 3, 1}, {8, 2, 2}, {8, 2, 3}};
  // --only n8_q3_r2,...: those runs; the table keeps its other rows.
  std::vector<ChainRun> runs;
  for (const auto& run : all_runs)
    if (options.only.empty() ||
        std::find(options.only.begin(), options.only.end(), run.label()) != options.only.end())
      runs.push_back(run);
  if (runs.size() != (options.only.empty() ? all_runs.size() : options.only.size()))
    throw InputError("--only: the cases are n<N>_q<degree>_r<refinements> of the run list "
                     "in verification/studies/stokes_chain.cpp");

  // The single cylinder on the plate_with_a_hole mesh of stokes_cylinder.h (Q3; 3
  // refinements: the finest of the stokes-cylinder study's meshes): the fixed sigma* and the
  // free rotation ratio.
  reference::StokesOptions plate;
  plate.degree = 3;
  plate.refinements = options.quick ? 1 : 3;
  const auto plate_fixed = reference::solve_fixed_cylinder(a, H, L, 0.5 * H, eta, plate);
  const auto plate_free = reference::solve_channel_cylinder(a, H, L, eta, plate);

  std::ostringstream sph;
  for (const auto& s : sph_runs)
    sph << " a/dp = " << ResultsTable::number(s.a_over_dp) << ": `" << s.command << "`.";
  const std::string command =
      std::string("./magchain verify stokes-chain") + (options.quick ? " --quick" : "");
  const std::string notes =
      "Geometry of cases/table1_chain8.prm without magnetism: channel H = 25 mm, period L = "
      "12.5 mm, walls at y = 0 and H moving at -U and +U, gdot = 2U/H = 1 1/s, eta = 1 "
      "(sigma* does not depend on them); N cylinders of radius a = 1.25 mm in a vertical line "
      "at x = L/2 centred on y = H/2, surface gaps a/18.75 = 0.0667 mm (N = 8: blockage 0.8, "
      "wall gaps 2.27 mm). Stokes flow, centres held fixed. sigma_star_fixed: no cylinder "
      "turns; sigma_star_torque_free: every cylinder turns freely, rates from N + 1 solves on "
      "one factorisation and the N x N zero-torque system (column "
      "rotation_rates_over_minus_half_gdot, Omega_i / (-gdot/2), bottom cylinder first; 1 is "
      "the rotation of unbounded shear, negative values turn counter-clockwise). sigma* = "
      "-F_top,x / (L eta gdot), the x force of the fluid on the top wall in the volume "
      "(reaction) form (the reported value), in the boundary form (oint sigma n ds, converging "
      "more slowly), and by dissipation, int 2 eta D:D / (eta gdot^2 L H). relative_error_*: "
      "against the finest run of the highest degree of the same N (self-convergence); for "
      "N = 8 Q2 with 3 refinements and Q3 with 1 share 7 digits (5e-8) of both sigma*. "
      "N = 8 with Q3 and 2 refinements (425,835 DoFs) is left out: UMFPACK's solution has "
      "a relative residual |b - A x| / |b| of 3e2 to 2e6 there (column solver_residual: "
      "the others' after at most 5 steps of iterative refinement), not understood. Mesh: "
      "fem::generate_fitted_mesh (gmsh all-quad, cylinder mesh size 0.4 a, one coarse cell "
      "across each gap between cylinders, cells up to 2 a) with the disc cells removed, "
      "SphericalManifolds on the circles, MappingQ(k), then `refinements` global refinements "
      "(2^refinements cells across each gap); deal.II Taylor-Hood Q_k/Q_(k-1), UMFPACK "
      "(verification/reference/stokes_chain.h). plate_with_a_hole row: the single cylinder on "
      "the mesh of stokes_cylinder.h (solve_fixed_cylinder, solve_channel_cylinder; its rate "
      "column is the free rotation ratio Omega*/(-gdot/2)). By the minimum-dissipation theorem "
      "sigma_star_torque_free <= sigma_star_fixed. sph rows: SPH's sigma* (steady mean, "
      "summary.json) for the same fixed non-rotating chain (cylinders held, no field), "
      "SPH/transport pressure = 1 (the default, times rho c^2), measured once with one thread "
      "and not rerun by this study (constants in "
      "verification/studies/stokes_chain.cpp); relative_error_fixed against the finest FE "
      "row of N = 8. Commands:" +
      sph.str() +
      " The Table 1 reference of Kang et al. (2012), sigma* = 3.921 at Mn = 0.016, is for a "
      "free magnetic chain, not this fixed one.";

  ResultsTable table("stokes-chain",
                     {"cylinders", "mesh", "degree", "refinements", "coarse_cells", "cells", "dofs",
                      "solver_residual", "sigma_star_fixed", "sigma_star_fixed_boundary_form",
                      "sigma_star_fixed_dissipation", "relative_error_fixed",
                      "sigma_star_torque_free", "sigma_star_torque_free_boundary_form",
                      "sigma_star_torque_free_dissipation", "relative_error_torque_free",
                      "rotation_rates_over_minus_half_gdot", "wall_time_s", "quick"});
  std::vector<reference::StokesChainResult> results;
  auto write = [&] {
    ResultsTable t = table;
    if (!options.only.empty())
      t.keep_other_cases({"cylinders", "mesh", "degree", "refinements"});
    for (std::size_t k = 0; k < results.size(); ++k) {
      // Reference of each N: its finest finished run of the highest degree.
      std::size_t best = k;
      for (std::size_t j = 0; j < results.size(); ++j)
        if (runs[j].cylinders == runs[k].cylinders &&
            (runs[j].degree > runs[best].degree ||
             (runs[j].degree == runs[best].degree && runs[j].refinements > runs[best].refinements)))
          best = j;
      const auto& r = results[k];
      const auto& ref = results[best];
      t.add_row(
          {std::to_string(runs[k].cylinders), "gmsh-fitted", std::to_string(runs[k].degree),
           std::to_string(runs[k].refinements), std::to_string(r.coarse_cells),
           std::to_string(r.cells), std::to_string(r.dofs),
           ResultsTable::number(r.solver_residual, 2),
           ResultsTable::number(r.fixed.sigma_star.volume, 10),
           ResultsTable::number(r.fixed.sigma_star.boundary, 10),
           ResultsTable::number(r.fixed.sigma_star_dissipation, 10),
           ResultsTable::number(r.fixed.sigma_star.volume / ref.fixed.sigma_star.volume - 1, 3),
           ResultsTable::number(r.torque_free.sigma_star.volume, 10),
           ResultsTable::number(r.torque_free.sigma_star.boundary, 10),
           ResultsTable::number(r.torque_free.sigma_star_dissipation, 10),
           ResultsTable::number(
               r.torque_free.sigma_star.volume / ref.torque_free.sigma_star.volume - 1, 3),
           rates_list(r.torque_free.rotation_rates), ResultsTable::number(r.wall_time_s, 3),
           options.quick ? "1" : "0"});
    }
    t.add_row({"1", "plate_with_a_hole", "3", std::to_string(plate.refinements), "nan",
               std::to_string(plate_fixed.cells), std::to_string(plate_fixed.dofs), "nan",
               ResultsTable::number(plate_fixed.shear_sigma_star.volume, 10),
               ResultsTable::number(plate_fixed.shear_sigma_star.boundary, 10), "nan", "nan", "nan",
               "nan", "nan", "nan", ResultsTable::number(plate_free.ratio, 6),
               ResultsTable::number(plate_fixed.wall_time_s + plate_free.wall_time_s, 3),
               options.quick ? "1" : "0"});
    // SPH rows: relative_error_fixed against the finest FE run of the chain so far.
    std::size_t best_chain = results.size();
    for (std::size_t j = 0; j < results.size(); ++j)
      if (runs[j].cylinders == 8 &&
          (best_chain == results.size() || runs[j].degree > runs[best_chain].degree ||
           (runs[j].degree == runs[best_chain].degree &&
            runs[j].refinements > runs[best_chain].refinements)))
        best_chain = j;
    for (const auto& sph : sph_runs)
      t.add_row({"8", "sph a/dp=" + ResultsTable::number(sph.a_over_dp), "nan", "nan", "nan", "nan",
                 "nan", "nan", ResultsTable::number(sph.sigma_star, 7), "nan", "nan",
                 best_chain == results.size()
                     ? "nan"
                     : ResultsTable::number(
                           sph.sigma_star / results[best_chain].fixed.sigma_star.volume - 1, 3),
                 "nan", "nan", "nan", "nan", "nan", ResultsTable::number(sph.wall_time_s, 4),
                 options.quick ? "1" : "0"});
    t.write(options.results_directory,
            "Stokes-flow wall shear stress of a fixed chain of cylinders in the periodic "
            "Couette channel (Table 1 geometry)",
            command, notes);
  };
  for (const auto& run : runs) {
    reference::ChainChannel channel;
    channel.radius = a;
    channel.height = H;
    channel.length = L;
    channel.viscosity = eta;
    channel.centers = reference::vertical_chain_centers(run.cylinders, a, gap, L, H);
    reference::StokesChainOptions o;
    o.stokes.degree = run.degree;
    o.stokes.refinements = run.refinements;
    results.push_back(reference::solve_channel_chain(channel, o));
    const auto& r = results.back();
    std::cerr << "stokes-chain: N = " << run.cylinders << ", Q" << run.degree << ", "
              << run.refinements << " refinements, " << r.dofs << " dofs (residual "
              << r.solver_residual << "): sigma* fixed "
              << ResultsTable::number(r.fixed.sigma_star.volume, 10) << ", torque-free "
              << ResultsTable::number(r.torque_free.sigma_star.volume, 10) << ", " << r.wall_time_s
              << " s\n";
    write();
  }
  std::cerr << "wrote " << options.results_directory << "/stokes-chain.{csv,md}\n";
  return 0;
}

const StudyRegistration registration(
    "stokes-chain",
    "Stokes-flow wall shear stress sigma* of the Table 1 chain held fixed (not turning, and "
    "torque-free) in the periodic Couette channel (FE reference for SPH)",
    run_stokes_chain, true);

} // namespace
} // namespace magchain::verification
