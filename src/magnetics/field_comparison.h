// `magchain fields CASE.prm [--output DIR] [--grid N]`: the FE and the SPH magnetic field of
// the same scene side by side. Both solvers solve the scene's cylinders; H = grad phi is
// sampled
//   grid      : on a regular cell-centred grid over the channel, spacing a / N (N = points per
//               radius, default 8); FE at the point (deal.II cell search), SPH by the linear
//               MLS fit of the particles of the point's region (sph/magnetostatics.h, M4);
//   particles : at the SPH particles (not the Dirichlet wall particles): the raw SPH
//               particle field (M2) against FE at the particle position.
// Every sample belongs to a region, decided geometrically: cylinder k if |r - c_k| < a
// (periodic in x), else fluid; for particles, the region the lattice gave the particle. The
// field jumps at a cylinder surface, so each solver evaluates the side of the sample's
// region (SPH fits only that region's particles; an FE value from a cell of the other
// material, possible within round-off of the curved surface, is dropped and counted).
// Norms of the difference dH = H_sph - H_fe, relative to H0, per sample set and region:
//   L2  = sqrt(mean over the region's samples of |dH|^2) / H0   (grid: the L2 norm over the
//         region divided by sqrt(its area)),  max = max |dH| / H0,
// for the vector dH and for dHx, dHy and d|H| = |H_sph| - |H_fe|. The "bulk" regions leave
// out the samples within one SPH kernel support (2 h) of any cylinder surface, where SPH
// stencils are one-sided; "fluid gaps" holds the fluid samples within one support of two
// surfaces (the gaps between neighbours). Force difference per cylinder: |F_sph - F_fe| / max_i
// |F_fe,i|. Files in DIR: fields_grid.vtu/.csv, fields_particles.vtu/.csv (Hx, Hy, |H| of each
// solver and the differences, region, distance to the nearest surface), field_norms.csv,
// force_differences.csv.
#pragma once

#include "src/input/scene.h"
#include "src/magnetics/magnetic_solver.h"

#include <ostream>
#include <string>
#include <vector>

namespace magchain {

struct FieldComparisonOptions {
  std::string output_directory; // empty: no files
  double grid_points_per_radius = 8;
  bool at_particles = true;
};

struct FieldDifferenceNorms {
  std::string sample_set; // grid | particles
  std::string region;     // fluid | cylinders | fluid bulk | cylinders bulk | fluid gaps
  std::size_t samples = 0;
  std::size_t missing = 0; // samples of the region without a value from one of the solvers
  // index 0: vector dH, 1: dHx, 2: dHy, 3: d|H|; relative to H0
  double l2[4] = {0, 0, 0, 0};
  double max[4] = {0, 0, 0, 0};
};

/// One sample of both fields; region: 0 fluid, k + 1 cylinder k.
struct ComparedSample {
  double x = 0, y = 0; // [m]
  int region = 0;
  double surface_distance = 0;                         // to the nearest cylinder surface [m]
  double second_surface_distance = 0;                  // to the second nearest [m]
  double fe_hx = 0, fe_hy = 0, sph_hx = 0, sph_hy = 0; // [A/m]
  bool valid = false; // both solvers gave a value of the sample's region (else the H are 0)
};

struct ComparedSampleSet {
  std::string name;                    // grid | particles
  std::vector<ComparedSample> samples; // grid: samples[j * nx + i], x fastest
  std::size_t nx = 0, ny = 0;          // grid size (particles: 0)
};

struct FieldComparison {
  ComparedSampleSet grid, particles;
  std::vector<FieldDifferenceNorms> norms;
  std::vector<sph::Load> fe_loads, sph_loads;
  double force_difference = 0; // max_i |F_sph,i - F_fe,i| / max_i |F_fe,i| (0 if no force)
  double fe_wall_time_s = 0, sph_wall_time_s = 0;
  const FieldDifferenceNorms& find(const std::string& sample_set, const std::string& region) const;
};

/// Solves the scene with both solvers and compares the fields; writes the files if
/// options.output_directory is set. Throws InputError for a scene SPH cannot solve.
FieldComparison compare_fields(const Scene& scene, const FieldComparisonOptions& options);

/// The value of --grid (points per radius, > 0); throws InputError naming --grid.
double parse_grid_option(const std::string& text);

/// The command: compare_fields, then the norms and the force differences as CSV on `out`.
int fields_command(const Scene& scene, const FieldComparisonOptions& options, std::ostream& out);

} // namespace magchain
