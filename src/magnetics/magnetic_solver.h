// The one interface to the magnetic field, with two adapters:
//   fe  : deal.II finite elements on a mesh fitted to the cylinders (fem/), the default;
//   sph : the paper's SPH discretisation of div(mu grad phi) = 0 (sph/).
// Both take the cylinder centres (plain data) and return force and torque per unit
// depth on each cylinder from the Maxwell stress T = mu0 (H (x) H - |H|^2/2 I).
#pragma once

#include "sph/load.h"
#include "src/input/scene.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace magchain {

struct MagneticForceReport {
  std::vector<sph::Load> loads; // one per cylinder, in input order
  std::string method;           // e.g. "fe-volume", "sph-ring"
  double error_indicator = 0;   // solver's own estimate (relative), 0 if none
  double wall_time_s = 0;
  std::string mesh_decision; // fe: whether the mesh was reused or regenerated, and why
  bool remeshed = false;     // fe: a mesh was generated for this solve
  bool amg_rebuilt = false;  // fe: CG stalled on the moved mesh; its AMG hierarchy rebuilt
};

/// H = grad phi sampled by a solve at the points given to set_field_points().
struct FieldSamples {
  std::vector<double> hx, hy; // [A/m]; NaN where `region` is -1
  // the region the value belongs to: 0 fluid, k + 1 cylinder k (FE: the material of the
  // mesh cell the point was found in; SPH: the requested region, whose particles were fitted);
  // -1: no value (outside the mesh, or no particle of the region within the kernel support)
  std::vector<int> region;
};

class MagneticSolver {
public:
  virtual ~MagneticSolver() = default;
  /// "fe" or "sph": the `solver` column of `magchain forces`.
  virtual std::string name() const = 0;
  /// Forces on cylinders of the scene's radius and susceptibilities at `centers`.
  virtual MagneticForceReport compute(const std::vector<std::array<double, 2>>& centers) = 0;
  /// Whether compute() prints its per-solve report on stderr (coupled runs turn it off).
  void set_report(bool on) { report_ = on; }
  /// Points where the next compute() samples H, each with the region it lies in (0 fluid,
  /// k + 1 cylinder k): the field jumps at a cylinder surface, so a value belongs to a side.
  void set_field_points(const std::vector<std::array<double, 2>>& points,
                        const std::vector<int>& regions) {
    field_points_ = points;
    field_regions_ = regions;
  }
  /// H at the field points of the last compute(), in their order.
  const FieldSamples& field_samples() const { return field_samples_; }
  /// State beyond the loads that the next compute() depends on, for checkpoints: the FE
  /// mesh's origin (the centres it was generated for); empty for a solver without any.
  virtual std::vector<std::array<double, 2>> mesh_origin() const { return {}; }
  /// Restores it (a restarted run then solves as the uninterrupted one would).
  virtual void restore_mesh_origin(const std::vector<std::array<double, 2>>&) {}

protected:
  bool report_ = true;
  std::vector<std::array<double, 2>> field_points_;
  std::vector<int> field_regions_;
  FieldSamples field_samples_;
};

/// The adapter for `kind`; throws InputError if the scene cannot use it.
std::unique_ptr<MagneticSolver> create_magnetic_solver(MagneticSolverKind kind, const Scene& scene);

} // namespace magchain
