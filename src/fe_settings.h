// Parameters of the deal.II finite-element magnetostatic solver (subsection
// "Magnetics" / "FE" of a scene). Declared and parsed in fe_settings.cpp.
#pragma once

#include <string>

namespace dealii {
class ParameterHandler;
}

namespace magchain {

struct FESettings {
  unsigned int degree = 2;           // FE_Q degree
  unsigned int refinement_cycles = 3; // adaptive refinement cycles after the initial mesh
  std::string linear_solver = "cg-amg"; // cg-amg | direct
  double free_space_radius = 200.0;  // free space: outer boundary half-width in cylinder radii
};

/// Declares the entries of the current subsection (called inside "Magnetics/FE").
void declare_fe_parameters(dealii::ParameterHandler& prm);
/// Reads them (inside "Magnetics/FE"); throws InputError naming Magnetics/FE/<name>.
FESettings parse_fe_parameters(dealii::ParameterHandler& prm);

} // namespace magchain
