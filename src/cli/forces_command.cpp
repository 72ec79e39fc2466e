#include "src/cli/forces_command.h"

#include "src/magnetics/magnetic_solver.h"

#include <iomanip>
#include <iostream>
#include <vector>

namespace magchain {

int forces_command(const Scene& scene, const std::string& solver_option, std::ostream& csv) {
  std::vector<MagneticSolverKind> solvers;
  if (solver_option == "both")
    solvers = {MagneticSolverKind::fe, MagneticSolverKind::sph};
  else if (solver_option == "fe")
    solvers = {MagneticSolverKind::fe};
  else if (solver_option == "sph")
    solvers = {MagneticSolverKind::sph};
  else if (solver_option.empty())
    solvers = {scene.magnetics.solver == MagneticSolverKind::sph ? MagneticSolverKind::sph
                                                                 : MagneticSolverKind::fe};
  else
    throw InputError("--solver must be fe, sph or both (got '" + solver_option + "')");
  if (scene.particles.count() == 0)
    throw InputError("Particles/centers: the scene has no cylinders to compute forces on");

  csv << "solver,cylinder,x,y,Fx,Fy,Tz\n";
  for (const auto kind : solvers) {
    auto solver = create_magnetic_solver(kind, scene);
    const MagneticForceReport report = solver->compute(scene.particles.centers);
    std::cerr << "forces: " << solver->name() << " (" << report.method << ") in "
              << report.wall_time_s << " s, error indicator " << report.error_indicator << "\n";
    csv << std::setprecision(12);
    for (std::size_t i = 0; i < report.loads.size(); ++i) {
      const auto& c = scene.particles.centers[i];
      const auto& load = report.loads[i];
      csv << solver->name() << ',' << i + 1 << ',' << c[0] << ',' << c[1] << ',' << load.force_x
          << ',' << load.force_y << ',' << load.torque << '\n';
    }
  }
  return 0;
}

} // namespace magchain
