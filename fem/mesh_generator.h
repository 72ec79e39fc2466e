// Conforming all-quad meshes fitted to the cylinders, generated with the gmsh C++ API
// (OpenCASCADE fragment of the domain with the discs, Frontal-Delaunay (algorithm 6),
// recombination and one subdivision: every cell a quadrilateral), then handed to deal.II
// directly from gmsh's node and element arrays (no file).
//
// Ids on the deal.II triangulation:
//   material id   0 = fluid, i + 1 = cylinder i;
//   boundary id   bottom 1 (y = 0), top 2 (y = H), left 3 (x = x0), right 4 (x = x0 + L),
//                 outer 5 (free space);
//   manifold id   i + 1 on the faces of circle i (SphericalManifold about centre i),
//                 outer_manifold_id on the free-space outer circle; cells stay flat
//                 (MappingQ fills the interior of a cell from its curved perimeter).
#pragma once

#include "fem/magnetostatics.h"

#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <vector>

namespace magchain::fem {

namespace boundary_ids {
constexpr unsigned int bottom = 1, top = 2, left = 3, right = 4, outer = 5;
}
constexpr unsigned int outer_manifold_id = 1000;

struct FittedMesh {
  double periodic_cut = 0;                    // channel: mesh spans [x0, x0 + L]
  std::vector<std::array<double, 2>> centers; // cylinder centres in the mesh's frame
  std::array<double, 2> cluster_center{{0, 0}};
  double outer_radius = 0; // free space [m]
  double generation_time = 0;
};

/// Chooses the periodic cut x0 farthest from every cylinder (none may straddle it);
/// throws FEInputError if no cut leaves a clearance of 0.02 a.
double choose_periodic_cut(const ProblemDescription& problem);

/// Generates the mesh into `tria` (cleared first) and attaches the manifolds.
FittedMesh generate_fitted_mesh(const ProblemDescription& problem, const FEOptions& options,
                                dealii::Triangulation<2>& tria);

/// Attaches one SphericalManifold per circle (and the outer circle) to `tria`.
void attach_circle_manifolds(const FittedMesh& mesh, dealii::Triangulation<2>& tria);

} // namespace magchain::fem
