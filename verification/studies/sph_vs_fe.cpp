// `magchain verify sph-vs-fe [--quick]`: the SPH magnetic forces (sph/magnetostatics.h, the
// paper's method, through src/sph_magnetic_solver.h) against the FE forces of the same
// channel (src/fe_magnetic_solver.h, fine Q3: cylinder mesh size a/10, 6 cells per gap).
//   chain9 : the paper's N = 9 chain (cases/forces_chain9.prm: L = 10 mm, H = 25 mm, gap dp
//            at a/dp = 18.75, i.e. a fixed gap of a/18.75 at every SPH resolution);
//   pair   : two cylinders along H0 at gap a (centre distance 3 a), centred in that channel.
// chi in {0.1, 1, 10, 100, 1000}; a/dp in {6, 9, 12.5} (--quick) plus 18.75 (full). An SPH
// solve whose CG does not converge gives a row that says so (computed = "SPH failed: ...").
// Relative error: max_i |F_i - F_i^FE| / max_i |F_i^FE| over the cylinders; the quantity
// column names the y-force of the cylinder with the largest FE force (computed, reference).
#include "src/fe_magnetic_solver.h"
#include "src/scene.h"
#include "src/sph_magnetic_solver.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace magchain;
using namespace magchain::verification;

const StudyRegistration registration(
    "sph-vs-fe", "SPH magnetic forces (paper's method) against fine FE: N = 9 chain and a pair",
    [](const StudyOptions& options) {
      const std::string case_file = "cases/forces_chain9.prm";
      if (!std::filesystem::exists(case_file))
        throw InputError("sph-vs-fe: run from the repository root (needs " + case_file + ")");
      const std::vector<double> resolutions =
          options.quick ? std::vector<double>{6, 9, 12.5} : std::vector<double>{6, 9, 12.5, 18.75};
      const double a = 0.00125, height = 0.025, length = 0.01;
      const std::string pair_centers = ResultsTable::number(0.5 * length, 12) + "," +
                                       ResultsTable::number(0.5 * height - 1.5 * a, 12) + "; " +
                                       ResultsTable::number(0.5 * length, 12) + "," +
                                       ResultsTable::number(0.5 * height + 1.5 * a, 12);
      struct Configuration {
        std::string name;
        std::vector<std::string> overrides;
      };
      const std::vector<Configuration> configurations = {
          {"chain9", {}}, {"pair gap a", {"Particles/centers=" + pair_centers}}};

      ResultsTable table("sph-vs-fe",
                         {"configuration", "chi", "a_over_dp", "particles", "cg_iterations",
                          "quantity", "computed", "reference", "relative_error", "wall_time_s",
                          "fe_reference", "fe_wall_time_s", "quick"});
      for (const auto& configuration : configurations) {
        for (const double chi : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
          std::vector<std::string> overrides = configuration.overrides;
          overrides.push_back("Particles/susceptibility=" + ResultsTable::number(chi, 6));
          std::vector<std::string> fe_overrides = overrides;
          fe_overrides.insert(fe_overrides.end(),
                              {"Magnetics/FE/degree=3", "Magnetics/FE/cylinder mesh size=0.1",
                               "Magnetics/FE/gap cells=6"});
          const Scene fe_scene = read_scene(case_file, fe_overrides);
          FEMagneticSolver fe(fe_scene);
          const MagneticForceReport reference = fe.compute(fe_scene.particles.centers);
          double scale = 0;
          std::size_t largest = 0;
          for (std::size_t i = 0; i < reference.loads.size(); ++i) {
            const double f = std::hypot(reference.loads[i].force_x, reference.loads[i].force_y);
            if (f > scale) {
              scale = f;
              largest = i;
            }
          }
          for (const double resolution : resolutions) {
            std::vector<std::string> sph_overrides = overrides;
            sph_overrides.push_back("SPH/particles per radius=" +
                                    ResultsTable::number(resolution, 6));
            const Scene scene = read_scene(case_file, sph_overrides);
            SPHMagneticSolver sph(scene);
            MagneticForceReport r;
            try {
              r = sph.compute(scene.particles.centers);
            } catch (const std::runtime_error& e) { // e.g. CG did not converge
              std::cerr << "sph-vs-fe: " << configuration.name << " chi " << chi << " a/dp "
                        << resolution << ": SPH failed: " << e.what() << "\n";
              table.add_row({configuration.name, ResultsTable::number(chi, 3),
                             ResultsTable::number(resolution, 4), "", "",
                             "Fy of cylinder " + std::to_string(largest + 1) + " [N/m]",
                             std::string("SPH failed: ") + e.what(),
                             ResultsTable::number(reference.loads[largest].force_y, 8), "", "",
                             "Q3", ResultsTable::number(reference.wall_time_s, 3),
                             options.quick ? "1" : "0"});
              continue;
            }
            double error = 0;
            for (std::size_t i = 0; i < r.loads.size(); ++i)
              error = std::max(error, std::hypot(r.loads[i].force_x - reference.loads[i].force_x,
                                                 r.loads[i].force_y - reference.loads[i].force_y));
            error /= scale;
            table.add_row(
                {configuration.name, ResultsTable::number(chi, 3),
                 ResultsTable::number(resolution, 4), std::to_string(sph.last_field().x.size()),
                 std::to_string(sph.last_iterations()),
                 "Fy of cylinder " + std::to_string(largest + 1) + " [N/m]",
                 ResultsTable::number(r.loads[largest].force_y, 8),
                 ResultsTable::number(reference.loads[largest].force_y, 8),
                 ResultsTable::number(error, 3), ResultsTable::number(r.wall_time_s, 3), "Q3",
                 ResultsTable::number(reference.wall_time_s, 3), options.quick ? "1" : "0"});
            std::cerr << "sph-vs-fe: " << configuration.name << " chi " << chi << " a/dp "
                      << resolution << ": relative error " << error << ", SPH " << r.wall_time_s
                      << " s, FE " << reference.wall_time_s << " s\n";
            table.write(
                options.results_directory,
                "SPH magnetic forces against fine FE (N = 9 chain and a pair in the channel)",
                std::string("./magchain verify sph-vs-fe") + (options.quick ? " --quick" : ""),
                "SPH: Morris/Cleary-Monaghan Laplacian with harmonic-mean permeability, CG "
                "(diagonal, rel. tol. 1e-10), renormalised gradient; Maxwell stress on a circle "
                "of radius a + min(2 kernel supports, half the gap) from a linear MLS fit of the "
                "fluid-particle field where half the gap exceeds one kernel support (the pair), "
                "else on the surface r = a from the MLS fit of the cylinder's own particle "
                "field and the interface conditions (the chain; sph/magnetostatics.h, M3-M5); "
                "Wendland C2, h = 1.3 dp. "
                "Reference: deal.II FE, Q3, cylinder mesh size a/10, 6 cells per gap, volume "
                "force formula. Relative error: max_i |F_i - F_i^FE| / max_i |F_i^FE|. In the "
                "chain the gap is a/18.75 at every a/dp (dp/3 at a/dp = 6: no fluid particle in "
                "it). H0 = 1000 A/m, a = 1.25 mm, L = 10 mm, H = 25 mm. Wall "
                "times on a shared 2-core machine (SPH: lattice + assembly + CG + forces; FE: "
                "mesh + solve + forces).");
          }
        }
      }
      return 0;
    });

} // namespace
