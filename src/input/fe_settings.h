// Parameters of the deal.II finite-element magnetostatic solver (subsection
// "Magnetics" / "FE" of a scene). Declared, with these members' initialisers as the
// defaults, and parsed in fe_settings.cpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace magchain {

struct FESettings {
  unsigned int degree = 2;              // FE_Q degree
  unsigned int mapping_degree = 0;      // MappingQ degree; 0 = degree + 1
  unsigned int refinement_cycles = 0;   // adaptive (flux-jump) cycles after the initial mesh
  double refine_fraction = 0.3;         // fixed-fraction marking
  std::string linear_solver = "cg-amg"; // cg-amg | direct
  double solver_tolerance = 1e-10;      // CG, relative to |rhs|
  double free_space_radius = 200.0;     // free space: outer circle radius in cylinder radii
  std::string free_space_boundary = "dipole robin"; // dipole robin | dirichlet
  double cylinder_mesh_size = 0.2;                  // cell size on the circles [radii]
  double gap_cells = 3.0;                           // cells across a narrow gap
  double mesh_grading = 0;              // size growth per unit distance; 0 = cylinder mesh size
  double max_mesh_size = 2.0;           // channel: largest cell [radii]
  double cutoff_width = 1.0;            // volume force: cut-off shell width [radii]
  std::string force_formula = "volume"; // volume | surface
  bool reuse_mesh = true;               // move the mesh with the cylinders when possible
  double reuse_strain = 0.2;            // ... while gaps changed by less than this
  double reuse_shear = 0.5;             // ... and slid along by less than this (of a gap)
  std::string vtu_directory;            // empty: no VTU output
  // "gmsh options": numeric gmsh Mesh.* options set after magchain's own (mesh studies)
  std::vector<std::pair<std::string, double>> gmsh_options;
};

/// Declares the entries of the current subsection (called inside "Magnetics/FE").
void declare_fe_parameters(dealii::ParameterHandler& prm);
/// Reads them (inside "Magnetics/FE"); throws InputError naming Magnetics/FE/<name>.
FESettings parse_fe_parameters(dealii::ParameterHandler& prm);

} // namespace magchain
