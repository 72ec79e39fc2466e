#include "fe_settings.h"

#include "input_error.h"
#include "units.h"

#include <deal.II/base/parameter_handler.h>

namespace magchain {

void declare_fe_parameters(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Anything;
  using dealii::Patterns::Selection;
  prm.declare_entry("degree", "2", Anything(), "Polynomial degree of the FE_Q elements (>= 1)");
  prm.declare_entry("refinement cycles", "3", Anything(), "Adaptive refinement cycles");
  prm.declare_entry("linear solver", "cg-amg", Selection("cg-amg|direct"),
                    "cg-amg: CG with Trilinos ML AMG; direct: UMFPACK (small problems)");
  prm.declare_entry("free space radius", "200", Anything(),
                    "Free space: half-width of the outer box in cylinder radii");
}

FESettings parse_fe_parameters(dealii::ParameterHandler& prm) {
  FESettings fe;
  const double degree = parse_quantity(prm.get("degree"), Dimension::dimensionless, "Magnetics/FE/degree");
  if (degree < 1 || degree != static_cast<int>(degree))
    throw InputError("Magnetics/FE/degree must be an integer >= 1");
  fe.degree = static_cast<unsigned int>(degree);
  const double cycles = parse_quantity(prm.get("refinement cycles"), Dimension::dimensionless,
                                       "Magnetics/FE/refinement cycles");
  if (cycles < 0 || cycles != static_cast<int>(cycles))
    throw InputError("Magnetics/FE/refinement cycles must be an integer >= 0");
  fe.refinement_cycles = static_cast<unsigned int>(cycles);
  fe.linear_solver = prm.get("linear solver");
  fe.free_space_radius = parse_quantity(prm.get("free space radius"), Dimension::dimensionless,
                                        "Magnetics/FE/free space radius");
  if (fe.free_space_radius <= 2)
    throw InputError("Magnetics/FE/free space radius must be > 2 cylinder radii");
  return fe;
}

} // namespace magchain
