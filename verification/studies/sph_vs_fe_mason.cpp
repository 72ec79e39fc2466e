// `magchain verify sph-vs-fe-mason [--quick]`: the SPH magnetic force error where it matters,
// along the paper's Mason-number range, and the exact H0^2 scaling of both solvers.
//   chain8 : the Table-1 chain (cases/table1_chain8.prm: N = 8, chi = 1, L = 12.5 mm);
//   chain9 : the paper's N = 9 chain (cases/forces_chain9.prm: chi = 0.1, L = 10 mm).
// Each at Mn in {0.16, 0.05, 0.016} ({0.16, 0.016} with --quick), H0 from eq. (8),
//   Mn = gdot0 eta0 / (mu0 bhat^2 H0^2),  bhat = chi / (3 + chi),
// with the scenes' eta0 = 1 Pa s and gdot0 = 0.8 1/s, so H0 grows by sqrt(10) over the range.
// Rows (column `check`):
//   mason      : SPH (a/dp in {6, 12.5, 18.75}; --quick {6, 12.5}) against fine FE (Q3, as
//                in sph-vs-fe); relative error max_i |F_i - F_i^FE| / max_i |F_i^FE|, and the
//                same force error in units of the viscous force scale eta0 gdot0 a per unit
//                depth (the drag the magnetic force balances: F_m / (eta0 gdot0 a) ~ F* / Mn),
//                error_over_drag = max_i |F_i - F_i^FE| / (eta0 gdot0 a);
//   h0-scaling : each solver against itself at the first Mn: reference (H0 / H0_ref)^2,
//                computed F_y / F_y,ref of the largest-force cylinder, relative error
//                max_i |F_i - (H0 / H0_ref)^2 F_i,ref| / max_i |F_i| (round-off if exact).
#include "src/input/scene.h"
#include "src/magnetics/fe_magnetic_solver.h"
#include "src/magnetics/sph_magnetic_solver.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace magchain;
using namespace magchain::verification;

double largest_force(const std::vector<sph::Load>& loads, std::size_t& which) {
  double scale = 0;
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const double f = std::hypot(loads[i].force_x, loads[i].force_y);
    if (f > scale) {
      scale = f;
      which = i;
    }
  }
  return scale;
}

// max_i |F_i - factor G_i|
double largest_difference(const std::vector<sph::Load>& f, const std::vector<sph::Load>& g,
                          double factor = 1.0) {
  double d = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    d = std::max(
        d, std::hypot(f[i].force_x - factor * g[i].force_x, f[i].force_y - factor * g[i].force_y));
  return d;
}

const StudyRegistration registration(
    "sph-vs-fe-mason",
    "SPH vs FE magnetic force error over the paper's Mason range (N = 8 and N = 9 chains) "
    "and the H0^2 scaling of both solvers",
    [](const StudyOptions& options) {
      struct Configuration {
        std::string name, case_file;
      };
      const std::vector<Configuration> configurations = {{"chain8", "cases/table1_chain8.prm"},
                                                         {"chain9", "cases/forces_chain9.prm"}};
      for (const auto& c : configurations)
        if (!std::filesystem::exists(c.case_file))
          throw InputError("sph-vs-fe-mason: run from the repository root (needs " + c.case_file +
                           ")");
      const std::vector<double> masons =
          options.quick ? std::vector<double>{0.16, 0.016} : std::vector<double>{0.16, 0.05, 0.016};
      const std::vector<double> resolutions =
          options.quick ? std::vector<double>{6, 12.5} : std::vector<double>{6, 12.5, 18.75};

      ResultsTable table("sph-vs-fe-mason",
                         {"configuration", "check", "solver", "chi", "mason_number",
                          "applied_field_A_per_m", "a_over_dp", "quantity", "computed", "reference",
                          "relative_error", "fe_force_over_drag", "error_over_drag", "wall_time_s",
                          "fe_wall_time_s", "quick"});
      const std::string notes =
          "H0 from Mn = gdot0 eta0 / (mu0 bhat^2 H0^2), bhat = chi/(3 + chi), eta0 = 1 Pa s, "
          "gdot0 = 0.8 1/s (the scenes' values). chain8: cases/table1_chain8.prm (N = 8, chi = "
          "1, L = 12.5 mm); chain9: cases/forces_chain9.prm (N = 9, chi = 0.1, L = 10 mm); gaps "
          "a/18.75, a = 1.25 mm, H = 25 mm. mason rows: SPH (as in sph-vs-fe) against FE Q3, "
          "cylinder mesh size a/10, 6 cells per gap; relative_error = max_i |F_i - F_i^FE| / "
          "max_i |F_i^FE|; drag scale eta0 gdot0 a per unit depth: fe_force_over_drag = max_i "
          "|F_i^FE| / (eta0 gdot0 a), error_over_drag = max_i |F_i - F_i^FE| / (eta0 gdot0 a). "
          "h0-scaling rows: each solver against its own solve at the first Mn (0.16); reference "
          "(H0/H0_ref)^2, computed Fy/Fy_ref of the largest-force cylinder, relative_error = "
          "max_i |F_i - (H0/H0_ref)^2 F_i,ref| / max_i |F_i|. Wall times on a shared 2-core "
          "machine.";
      const std::string command =
          std::string("./magchain verify sph-vs-fe-mason") + (options.quick ? " --quick" : "");
      const std::string quick = options.quick ? "1" : "0";

      for (const auto& configuration : configurations) {
        std::vector<sph::Load> fe_first;
        std::map<double, std::vector<sph::Load>> sph_first;
        double first_field = 0;
        for (const double mason : masons) {
          const std::vector<std::string> overrides = {"Magnetics/Mason number=" +
                                                      ResultsTable::number(mason, 6)};
          std::vector<std::string> fe_overrides = overrides;
          fe_overrides.insert(fe_overrides.end(),
                              {"Magnetics/FE/degree=3", "Magnetics/FE/cylinder mesh size=0.1",
                               "Magnetics/FE/gap cells=6"});
          const Scene fe_scene = read_scene(configuration.case_file, fe_overrides);
          const double h0 = fe_scene.magnetics.applied_field;
          const double chi = fe_scene.particles.susceptibility.front();
          const double drag = fe_scene.fluid.viscosity * fe_scene.flow.shear_rate_amplitude *
                              fe_scene.particles.radius;
          FEMagneticSolver fe(fe_scene);
          const MagneticForceReport reference = fe.compute(fe_scene.particles.centers);
          std::size_t largest = 0;
          const double scale = largest_force(reference.loads, largest);
          const std::string quantity = "Fy of cylinder " + std::to_string(largest + 1) + " [N/m]";
          const bool first = fe_first.empty();
          if (first) {
            fe_first = reference.loads;
            first_field = h0;
          }
          const double factor = (h0 / first_field) * (h0 / first_field);
          auto scaling_row = [&](const std::string& solver, const std::string& resolution,
                                 const std::vector<sph::Load>& loads,
                                 const std::vector<sph::Load>& base, double wall_time) {
            std::size_t k = 0;
            const double own_scale = largest_force(loads, k);
            table.add_row(
                {configuration.name, "h0-scaling", solver, ResultsTable::number(chi, 3),
                 ResultsTable::number(mason, 4), ResultsTable::number(h0, 8), resolution,
                 "Fy/Fy_ref of cylinder " + std::to_string(k + 1),
                 ResultsTable::number(loads[k].force_y / base[k].force_y, 14),
                 ResultsTable::number(factor, 14),
                 ResultsTable::number(largest_difference(loads, base, factor) / own_scale, 3), "",
                 "", ResultsTable::number(wall_time, 3), "", quick});
          };
          if (!first)
            scaling_row("fe", "", reference.loads, fe_first, reference.wall_time_s);
          for (const double resolution : resolutions) {
            std::vector<std::string> sph_overrides = overrides;
            sph_overrides.push_back("SPH/particles per radius=" +
                                    ResultsTable::number(resolution, 6));
            const Scene scene = read_scene(configuration.case_file, sph_overrides);
            SPHMagneticSolver sph(scene);
            const MagneticForceReport r = sph.compute(scene.particles.centers);
            const double error = largest_difference(r.loads, reference.loads);
            table.add_row(
                {configuration.name, "mason", "sph", ResultsTable::number(chi, 3),
                 ResultsTable::number(mason, 4), ResultsTable::number(h0, 8),
                 ResultsTable::number(resolution, 4), quantity,
                 ResultsTable::number(r.loads[largest].force_y, 8),
                 ResultsTable::number(reference.loads[largest].force_y, 8),
                 ResultsTable::number(error / scale, 3), ResultsTable::number(scale / drag, 4),
                 ResultsTable::number(error / drag, 3), ResultsTable::number(r.wall_time_s, 3),
                 ResultsTable::number(reference.wall_time_s, 3), quick});
            std::cerr << "sph-vs-fe-mason: " << configuration.name << " Mn " << mason << " H0 "
                      << h0 << " a/dp " << resolution << ": relative error " << error / scale
                      << ", error / drag scale " << error / drag << "\n";
            if (first)
              sph_first[resolution] = r.loads;
            else
              scaling_row("sph", ResultsTable::number(resolution, 4), r.loads,
                          sph_first[resolution], r.wall_time_s);
            table.write(options.results_directory,
                        "SPH vs FE magnetic force over the Mason range, and H0^2 scaling", command,
                        notes);
          }
        }
      }
      return 0;
    });

} // namespace
