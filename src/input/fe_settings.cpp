#include "src/input/fe_settings.h"

#include "src/input/input_error.h"
#include "src/input/parameter_text.h"
#include "src/input/units.h"

#include "fem/mesh_generator.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

namespace magchain {

void declare_fe_parameters(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  const FESettings defaults;
  prm.declare_entry("degree", std::to_string(defaults.degree), Integer(1, 6),
                    "Polynomial degree of the FE_Q elements (>= 1)");
  prm.declare_entry(
      "mapping degree", std::to_string(defaults.mapping_degree), Integer(0),
      "Degree of the MappingQ that curves the cells along the circles; 0 = degree + 1");
  prm.declare_entry("refinement cycles", std::to_string(defaults.refinement_cycles), Integer(0),
                    "Adaptive refinement cycles (flux-jump estimator) after the fitted mesh");
  prm.declare_entry("refine fraction", default_text(defaults.refine_fraction), Double(0, 0.99),
                    "Fraction of the estimated error whose cells are refined per cycle");
  prm.declare_entry("linear solver", defaults.linear_solver, Selection("cg-amg|direct"),
                    "cg-amg: CG with Trilinos ML AMG; direct: UMFPACK (small problems)");
  prm.declare_entry("solver tolerance", default_text(defaults.solver_tolerance), Double(0, 0.1),
                    "CG stopping tolerance relative to the norm of the right-hand side");
  prm.declare_entry("free space radius", default_text(defaults.free_space_radius), Double(2),
                    "Free space: radius of the outer circle in cylinder radii (beyond the "
                    "cluster's extent)");
  prm.declare_entry(
      "free space boundary", defaults.free_space_boundary, Selection("dipole robin|dirichlet"),
      "Free space outer condition: dipole robin: dphi/dr + phi/R = 2 H0 y/R (exact "
      "for the uniform field plus a dipole); dirichlet: phi = H0 y (error ~ (a/R)^2)");
  prm.declare_entry("cylinder mesh size", default_text(defaults.cylinder_mesh_size), Double(0, 1),
                    "Cell size on the circles, in cylinder radii");
  prm.declare_entry("gap cells", default_text(defaults.gap_cells), Double(1, 100),
                    "Cells across the narrowest point of a gap (cylinder-cylinder or wall)");
  prm.declare_entry("mesh grading", default_text(defaults.mesh_grading), Double(0, 2),
                    "Growth of the cell size per unit distance from the circles; 0 = the cylinder "
                    "mesh size, i.e. h = hc (1 + d/a)");
  prm.declare_entry("max mesh size", default_text(defaults.max_mesh_size), Double(0, 1e6),
                    "Channel: largest cell size, in cylinder radii");
  prm.declare_entry("cutoff width", default_text(defaults.cutoff_width), Double(0, 100),
                    "Volume force formula: width of the cut-off shell around each cylinder, in "
                    "radii (shrunk near walls)");
  prm.declare_entry("force formula", defaults.force_formula, Selection("volume|surface"),
                    "Reported force: volume (-int T : grad g, converges ~h^2p) or surface "
                    "(int T n on the fluid side); both are printed on stderr");
  prm.declare_entry("reuse mesh", default_text(defaults.reuse_mesh), Bool(),
                    "Move the mesh with the cylinders instead of regenerating it while the "
                    "gaps changed little");
  prm.declare_entry("reuse strain", default_text(defaults.reuse_strain), Double(0, 1),
                    "Regenerate the mesh once a gap (between cylinders, or a cylinder and a "
                    "wall) changed by more than this fraction of its width since the mesh was "
                    "generated");
  prm.declare_entry("reuse shear", default_text(defaults.reuse_shear), Double(0, 100),
                    "Regenerate the mesh once the two sides of a gap have slid along it, "
                    "relative to each other, by more than this fraction of its width since "
                    "the mesh was generated (its cells shear)");
  prm.declare_entry("gmsh options", "", structured_text,
                    "Numeric gmsh mesh options set after magchain's own, for studies of the "
                    "mesh generator: Mesh.Name = value, separated by commas (e.g. Mesh.Smoothing "
                    "= 0); empty: magchain's choice (Frontal-Delaunay, Blossom recombination)");
  prm.declare_entry("vtu directory", defaults.vtu_directory, structured_text,
                    "If not empty: write phi, H, |H|, mu and the mesh as VTU files there");
}

namespace {
// A number in (low, high]: its pattern admits low as well.
double in_range(dealii::ParameterHandler& prm, const std::string& name, double low, double high,
                const std::string& range) {
  const double value = prm.get_double(name);
  if (!(value > low && value <= high))
    throw InputError("Magnetics/FE/" + name + " must lie in " + range);
  return value;
}
// "Mesh.A = 1, Mesh.B = 0" -> {{"Mesh.A", 1}, {"Mesh.B", 0}}; each name must be a numeric
// gmsh option of the Mesh category.
std::vector<std::pair<std::string, double>> parse_gmsh_options(const std::string& text) {
  std::vector<std::pair<std::string, double>> options;
  const std::string parameter = "Magnetics/FE/gmsh options";
  for (const std::string& item : dealii::Utilities::split_string_list(text, ',')) {
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos)
      throw InputError(parameter + ": expected Mesh.Name = value, got '" + item + "'");
    const std::string name = dealii::Utilities::trim(item.substr(0, equals));
    const std::string value = dealii::Utilities::trim(item.substr(equals + 1));
    if (name.rfind("Mesh.", 0) != 0 || !fem::is_gmsh_number_option(name))
      throw InputError(parameter + ": '" + name + "' is not a numeric gmsh Mesh option");
    const double number =
        parse_quantity(value, Dimension::dimensionless, parameter + " (" + name + ")");
    options.emplace_back(name, number);
  }
  return options;
}
} // namespace

FESettings parse_fe_parameters(dealii::ParameterHandler& prm) {
  FESettings fe;
  fe.degree = static_cast<unsigned int>(prm.get_integer("degree"));
  fe.mapping_degree = static_cast<unsigned int>(prm.get_integer("mapping degree"));
  fe.refinement_cycles = static_cast<unsigned int>(prm.get_integer("refinement cycles"));
  fe.refine_fraction = in_range(prm, "refine fraction", 0, 0.99, "(0, 0.99]");
  fe.linear_solver = prm.get("linear solver");
  fe.solver_tolerance = in_range(prm, "solver tolerance", 0, 0.1, "(0, 0.1]");
  fe.free_space_radius = prm.get_double("free space radius");
  if (fe.free_space_radius <= 2)
    throw InputError("Magnetics/FE/free space radius must be > 2 cylinder radii");
  fe.free_space_boundary = prm.get("free space boundary");
  fe.cylinder_mesh_size = in_range(prm, "cylinder mesh size", 0, 1, "(0, 1] radii");
  fe.gap_cells = prm.get_double("gap cells");
  fe.mesh_grading = prm.get_double("mesh grading");
  if (fe.mesh_grading != 0 && !(fe.mesh_grading > 0.01 && fe.mesh_grading <= 2))
    throw InputError("Magnetics/FE/mesh grading must be 0 or lie in (0.01, 2]");
  fe.max_mesh_size = in_range(prm, "max mesh size", 0, 1e6, "(0, 1e6] radii");
  fe.cutoff_width = in_range(prm, "cutoff width", 0, 100, "(0, 100] radii");
  fe.force_formula = prm.get("force formula");
  fe.reuse_mesh = prm.get_bool("reuse mesh");
  fe.reuse_strain = in_range(prm, "reuse strain", 0, 1, "(0, 1]");
  fe.reuse_shear = in_range(prm, "reuse shear", 0, 100, "(0, 100]");
  fe.vtu_directory = prm.get("vtu directory");
  fe.gmsh_options = parse_gmsh_options(prm.get("gmsh options"));
  return fe;
}

} // namespace magchain
