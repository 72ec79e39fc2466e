// Plain-data interface of the deal.II finite-element magnetostatic solver (fem/).
//
// Problem: div(mu grad phi) = 0, mu = mu0 in the fluid and beta mu0 = (1 + chi) mu0 in
// each cylinder, H = grad phi, on a conforming all-quad mesh fitted to the cylinders.
//   channel    : x0 + s y <= x <= x0 + s y + L, 0 <= y <= H, periodic in x, phi = 0 at
//                y = 0, H0 H at y = H; the periodic cut is vertical (s = 0) unless every
//                vertical line meets a cylinder;
//   free space : a disc of radius R around the cluster, with the dipole far-field
//                (Robin) condition d(phi)/dr + phi/R = 2 H0 (y - yc)/R, exact for the
//                uniform field plus any dipole (the n = 1 multipole), or phi = H0 y.
// Returns force and torque per unit depth on each cylinder from the Maxwell stress
// T = mu0 (H (x) H - |H|^2/2 I) of the fluid, by the surface integral and the volume
// (cut-off) form. No deal.II type appears here: the caller passes plain data.
#pragma once

#include "fem/physical_constants.h"
#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace magchain::fem {

/// Invalid geometry or options (overlapping cylinders, degree 0, ...).
class FEInputError : public std::invalid_argument {
public:
  explicit FEInputError(const std::string& message) : std::invalid_argument(message) {}
};

enum class Geometry { channel, free_space };
enum class FreeSpaceBoundary { dipole_robin, dirichlet };
enum class ForceFormula { volume, surface };

struct ProblemDescription {
  Geometry geometry = Geometry::channel;
  double length = 0.01;  // channel: periodic length L [m]
  double height = 0.025; // channel: wall distance H [m]
  // free space: outer boundary radius (disc) in cylinder radii, from the cluster centre
  // plus the cluster extent
  double outer_radius = 100.0;
  FreeSpaceBoundary free_space_boundary = FreeSpaceBoundary::dipole_robin;

  double radius = 0.00125;                    // a [m]
  std::vector<std::array<double, 2>> centers; // [m]
  std::vector<double> susceptibility;         // chi per cylinder (one value broadcast)
  double applied_field = 1.0;                 // H0 [A/m] along y
  double mu0 = vacuum_permeability;
};

struct FEOptions {
  unsigned int degree = 2;         // FE_Q degree (>= 1)
  unsigned int mapping_degree = 0; // MappingQ degree; 0 = degree + 1
  unsigned int refinement_cycles = 0;
  double refine_fraction = 0.3;         // fraction of the estimated error refined per cycle
  std::string linear_solver = "cg-amg"; // cg-amg | direct
  double solver_tolerance = 1e-10;      // CG: relative to |rhs|
  // Mesh sizes of the generated mesh in cylinder radii (after gmsh's quad subdivision).
  double cylinder_mesh_size = 0.2; // on the circles
  double gap_cells = 3.0;          // cells across the narrowest gap between surfaces
  // size growth per unit distance from the circles; 0 = cylinder_mesh_size, i.e.
  // h(d) = hc (1 + d/a): the relative resolution of the dipole far field is then hc/a
  double mesh_grading = 0;
  double max_mesh_size = 2.0; // cap (channel); free space: R/4
  double cutoff_width = 1.0;  // volume force: shell width of the cut-off in radii
  ForceFormula force_formula = ForceFormula::volume; // the one reported as "loads"
  std::string vtu_file;                              // empty: no VTU output
  bool verbose = false;                              // per-cycle lines on stderr
  std::vector<std::array<double, 2>> field_points;   // H is sampled there (results)
  // mesh reuse while, since generation, no gap between two surfaces (or a surface and a
  // wall or the periodic cut) changed by more than reuse_strain of its width, and their
  // relative displacement along the gap is at most reuse_shear of its width
  double reuse_strain = 0.2;
  double reuse_shear = 0.5;
  bool reuse_mesh = true;
  // CG on a moved mesh starts with the AMG hierarchy of the earlier matrix, which may no
  // longer precondition well once gaps have narrowed: after this many iterations (a fresh
  // hierarchy needs 15-25 for the chains here) it is rebuilt and CG restarted; if that fails
  // too (max(1000, 2x this) iterations), the mesh is regenerated
  unsigned int stale_amg_iterations = 500;
  // A solve on a moved mesh whose volume-surface force difference exceeds both this many
  // times that of the mesh's first solve and the floor is repeated on a new mesh
  double reuse_indicator_growth = 10;
  double reuse_indicator_floor = 0.01;
  bool force_slanted_cut = false; // channel: slanted periodic cut even if a vertical one fits
  // gmsh options set after magchain's own (name, value), e.g. {"Mesh.Smoothing", 0}: for
  // studies of the mesh generator (verification/fe_chain9_options.sh)
  std::vector<std::pair<std::string, double>> gmsh_options;
};

/// The one 2D load of fem/: force [N/m] and torque about the cylinder centre [N m/m] per
/// unit depth (src/magnetics converts it to sph::Load).
struct Load {
  double force_x = 0, force_y = 0, torque = 0;
};

struct CycleStats {
  unsigned int cycle = 0;
  unsigned int cells = 0;
  unsigned int dofs = 0;
  unsigned int cg_iterations = 0;
  double estimated_error = 0;  // flux-jump estimator, sqrt(sum eta_K^2)
  double force_difference = 0; // max |F_vol - F_surf| / max |F_vol|
};

struct MagnetostaticResult {
  std::vector<Load> loads;                          // by options.force_formula
  std::vector<Load> volume_loads;                   // F = -int_fluid T : grad g
  std::vector<Load> surface_loads;                  // F = int_dC T n ds (fluid side)
  std::string method;                               // "fe-volume" or "fe-surface"
  double force_difference = 0;                      // max_i |F_vol,i - F_surf,i| / max_i |F_vol,i|
  double field_energy = 0;                          // int mu |grad phi|^2 over the domain [J/m]
  std::vector<std::array<double, 2>> field_samples; // H at options.field_points
  // material id of the cell each field point was found in (0 fluid, k + 1 cylinder k);
  // -1: outside the mesh (that sample is NaN)
  std::vector<int> field_sample_material;
  std::vector<CycleStats> cycles;
  unsigned int dofs = 0, cells = 0, cg_iterations = 0;
  double periodic_cut = 0;       // channel: the mesh's cut x = x0 + s y: x0
  double periodic_cut_slope = 0; // s (0: vertical cut, mesh [x0, x0 + L])
  bool remeshed = true;          // false: the previous mesh was moved and reused
  bool amg_rebuilt = false;      // CG stalled on the moved mesh with the old AMG hierarchy
  std::string mesh_decision;     // why the mesh was (re)generated or reused
  std::map<std::string, double> wall_times; // stage -> seconds
  double wall_time = 0;
  double cpu_time = 0; // CPU seconds of this process during solve() (all threads)
};

/// Checks the description and options; throws FEInputError with a one-line message.
void validate(const ProblemDescription& problem, const FEOptions& options);

/// A solver kept across calls: the first solve() generates (and adaptively refines) the
/// mesh; later calls with moved cylinders reuse it, moving the vertices with the
/// cylinders (a smooth blend of their displacements since generation, interface vertices
/// rigidly: the moved mesh depends on the current centres only), while every gap (between
/// cylinders, to a wall, to the periodic cut) changed by at most options.reuse_strain of its
/// width and its sides slid along it by at most options.reuse_shear of it; otherwise the
/// mesh is regenerated. The decision and its cost are in the result (remeshed, wall_times).
class MagnetostaticSolver {
public:
  MagnetostaticSolver(const ProblemDescription& problem, const FEOptions& options);
  ~MagnetostaticSolver();
  MagnetostaticSolver(const MagnetostaticSolver&) = delete;
  MagnetostaticSolver& operator=(const MagnetostaticSolver&) = delete;
  /// Forces for cylinders at `centers` (same count, radius and chi as the problem).
  MagnetostaticResult solve(const std::vector<std::array<double, 2>>& centers);
  /// VTU file of the next solve() (empty: none).
  void set_vtu_file(const std::string& file);
  /// Points where the next solve() samples H = grad phi (result.field_samples).
  void set_field_points(const std::vector<std::array<double, 2>>& points);
  /// The centres the current mesh was generated for (empty before the first solve). A
  /// moved mesh depends on them and the current centres only, so a solver given them by
  /// regenerate_at() (for a restarted run) continues as this one would.
  std::vector<std::array<double, 2>> mesh_origin() const;
  /// Drops the mesh and solves on a new one generated for `centers` (result discarded).
  void regenerate_at(const std::vector<std::array<double, 2>>& centers);

private:
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Mesh, solve (with options.refinement_cycles adaptive cycles) and forces, from scratch.
MagnetostaticResult solve_magnetostatics(const ProblemDescription& problem,
                                         const FEOptions& options);

/// Exact single cylinder in free space (uniform H0 along y): interior field factor
/// 2 / (1 + beta) (H inside = 2 H0 / (1 + beta) e_y).
inline double single_cylinder_interior_factor(double chi) {
  return 2.0 / (2.0 + chi);
}

} // namespace magchain::fem
