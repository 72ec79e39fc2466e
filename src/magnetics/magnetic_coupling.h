// Magnetic forces inside the coupled loop. The field is re-solved (by the scene's
// fe or sph adapter) only when some cylinder centre has moved more than
// Magnetics/re-solve distance x a since the last solve; in between, the forces of the
// last solve are held (a zeroth-order hold: its error is measured by the table1 study
// at several distances). Rotation does not matter: the cylinders are circles of
// isotropic material. Nothing is created when the scene has no field.
#pragma once

#include "src/input/scene.h"
#include "src/magnetics/magnetic_solver.h"
#include "src/run/checkpoint.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace magchain {

class MagneticCoupling {
public:
  explicit MagneticCoupling(const Scene& scene);

  /// True when the scene has cylinders, a field H0 > 0 and a solver.
  bool active() const { return solver_ != nullptr; }
  /// Forces per cylinder at `centres` (x unwrapped; wrapped into [0, L) for the solver) at
  /// time `time` (for the solve log).
  const std::vector<sph::Load>& loads(const std::vector<std::array<double, 2>>& centers,
                                      double time = 0);
  /// One CSV row per solve in DIR/magnetic_solves.csv: when, the mesh decision and its cost,
  /// the error indicator and the largest change of a force since the previous solve.
  /// resume_bytes > 0: an existing log is cut back to that size and appended to.
  void open_solve_log(const std::string& directory, std::uint64_t resume_bytes = 0);
  std::uint64_t solve_log_bytes();

  long solves() const { return solves_; }
  long requests() const { return requests_; }
  long mesh_regenerations() const { return mesh_regenerations_; }
  long amg_rebuilds() const { return amg_rebuilds_; }
  double solve_wall_time() const { return solve_time_; }
  double last_error_indicator() const { return error_indicator_; }
  std::string method() const { return method_; }
  std::string solver_name() const { return solver_ ? solver_->name() : "none"; }
  /// For checkpoints: the held forces, where they were solved, and the counters.
  MagneticCouplingState state() const;
  void restore(const MagneticCouplingState& state);

private:
  std::unique_ptr<MagneticSolver> solver_;
  double length_ = 0;
  double threshold_ = 0; // [m]
  std::vector<std::array<double, 2>> solved_at_;
  std::vector<std::array<double, 2>> wrapped_;
  std::vector<sph::Load> loads_;
  long solves_ = 0, requests_ = 0, mesh_regenerations_ = 0, amg_rebuilds_ = 0;
  double solve_time_ = 0, error_indicator_ = 0;
  std::string method_;
  std::ofstream solve_log_;
};

} // namespace magchain
