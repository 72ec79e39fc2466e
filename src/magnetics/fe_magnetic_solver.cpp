#include "src/magnetics/fe_magnetic_solver.h"

#include "fem/magnetostatics.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace magchain {

namespace {

fem::ProblemDescription problem_of(const Scene& scene) {
  fem::ProblemDescription p;
  p.geometry =
      scene.domain.type == DomainType::channel ? fem::Geometry::channel : fem::Geometry::free_space;
  p.length = scene.domain.length;
  p.height = scene.domain.height;
  p.outer_radius = scene.fe.free_space_radius;
  p.free_space_boundary = scene.fe.free_space_boundary == "dirichlet"
                              ? fem::FreeSpaceBoundary::dirichlet
                              : fem::FreeSpaceBoundary::dipole_robin;
  p.radius = scene.particles.radius;
  p.centers = scene.particles.centers;
  p.susceptibility = scene.particles.susceptibility;
  p.applied_field = scene.magnetics.applied_field;
  p.mu0 = scene.magnetics.vacuum_permeability;
  return p;
}

fem::FEOptions options_of(const Scene& scene) {
  const FESettings& s = scene.fe;
  fem::FEOptions o;
  o.degree = s.degree;
  o.mapping_degree = s.mapping_degree;
  o.refinement_cycles = s.refinement_cycles;
  o.refine_fraction = s.refine_fraction;
  o.linear_solver = s.linear_solver;
  o.solver_tolerance = s.solver_tolerance;
  o.cylinder_mesh_size = s.cylinder_mesh_size;
  o.gap_cells = s.gap_cells;
  o.mesh_grading = s.mesh_grading;
  o.max_mesh_size = s.max_mesh_size;
  o.cutoff_width = s.cutoff_width;
  o.force_formula =
      s.force_formula == "surface" ? fem::ForceFormula::surface : fem::ForceFormula::volume;
  o.reuse_mesh = s.reuse_mesh;
  o.reuse_strain = s.reuse_strain;
  o.reuse_shear = s.reuse_shear;
  o.gmsh_options = s.gmsh_options;
  return o;
}

// The one conversion between the libraries' load types (fem/ and sph/ do not see each other).
sph::Load sph_load(const fem::Load& load) {
  return {load.force_x, load.force_y, load.torque};
}

} // namespace

FEMagneticSolver::FEMagneticSolver(const Scene& scene_) : scene(scene_) {
  if (scene.domain.type == DomainType::channel && scene.magnetics.wall_condition != "dirichlet")
    throw InputError("Magnetics/wall condition: the FE solver supports only dirichlet");
  try {
    solver = std::make_unique<fem::MagnetostaticSolver>(problem_of(scene), options_of(scene));
  } catch (const fem::FEInputError& e) {
    throw InputError(e.what());
  }
}

FEMagneticSolver::~FEMagneticSolver() = default;

std::vector<std::array<double, 2>> FEMagneticSolver::mesh_origin() const {
  return solver->mesh_origin();
}

void FEMagneticSolver::restore_mesh_origin(const std::vector<std::array<double, 2>>& centers) {
  if (!centers.empty())
    solver->regenerate_at(centers);
}

MagneticForceReport FEMagneticSolver::compute(const std::vector<std::array<double, 2>>& centers) {
  fem::MagnetostaticResult result;
  ++calls;
  std::string vtu_file;
  if (!scene.fe.vtu_directory.empty()) {
    std::filesystem::create_directories(scene.fe.vtu_directory);
    std::ostringstream file;
    file << scene.fe.vtu_directory << "/" << scene.name << "_fe_" << std::setw(4)
         << std::setfill('0') << calls << ".vtu";
    vtu_file = file.str();
  }
  solver->set_vtu_file(vtu_file);
  solver->set_field_points(field_points_);
  try {
    result = solver->solve(centers);
  } catch (const fem::FEInputError& e) {
    throw InputError(e.what());
  }
  field_samples_ = {};
  for (std::size_t k = 0; k < result.field_samples.size(); ++k) {
    field_samples_.hx.push_back(result.field_samples[k][0]);
    field_samples_.hy.push_back(result.field_samples[k][1]);
    field_samples_.region.push_back(result.field_sample_material[k]);
  }

  MagneticForceReport report;
  report.method = result.method;
  report.error_indicator = result.force_difference;
  report.wall_time_s = result.wall_time;
  report.mesh_decision = result.mesh_decision;
  report.remeshed = result.remeshed;
  report.amg_rebuilt = result.amg_rebuilt;
  for (const auto& l : result.loads)
    report.loads.push_back(sph_load(l));
  if (!report_)
    return report;

  auto& err = std::cerr;
  err << "fe: mesh " << result.mesh_decision << ", " << result.cells << " cells, " << result.dofs
      << " DoFs (Q" << scene.fe.degree << "), " << result.cycles.size() - 1
      << " refinement cycles, " << result.cg_iterations << " CG iterations ("
      << scene.fe.linear_solver << ")\n";
  err << "fe: wall time " << std::setprecision(3) << result.wall_time << " s (cpu "
      << result.cpu_time << " s):";
  for (const auto& [stage, seconds] : result.wall_times)
    err << " " << stage << " " << seconds;
  err << "\n";
  err << std::setprecision(10);
  for (std::size_t i = 0; i < result.loads.size(); ++i)
    err << "fe: cylinder " << i + 1 << ": F_volume = (" << result.volume_loads[i].force_x << ", "
        << result.volume_loads[i].force_y << "), F_surface = (" << result.surface_loads[i].force_x
        << ", " << result.surface_loads[i].force_y << ") N/m\n";
  if (!vtu_file.empty())
    err << "fe: wrote " << vtu_file << "\n";
  err << std::setprecision(3) << "fe: reported " << result.method
      << "; max |F_volume - F_surface| / max |F| = " << result.force_difference << "\n";
  return report;
}

} // namespace magchain
