#include "src/magnetics/magnetic_coupling.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

namespace magchain {

MagneticCoupling::MagneticCoupling(const Scene& scene)
    : length_(scene.domain.length),
      threshold_(scene.magnetics.resolve_distance * scene.particles.radius) {
  const bool field = scene.magnetics.applied_field > 0 && scene.particles.count() > 0;
  if (field && scene.magnetics.solver != MagneticSolverKind::none) {
    solver_ = create_magnetic_solver(scene.magnetics.solver, scene);
    solver_->set_report(false);
  }
  loads_.assign(scene.particles.count(), sph::Load{});
}

const std::vector<sph::Load>&
MagneticCoupling::loads(const std::vector<std::array<double, 2>>& centers, const double time) {
  ++requests_;
  if (!solver_)
    return loads_;
  bool moved = solved_at_.size() != centers.size();
  for (std::size_t k = 0; k < centers.size() && !moved; ++k)
    moved =
        std::hypot(centers[k][0] - solved_at_[k][0], centers[k][1] - solved_at_[k][1]) > threshold_;
  if (!moved)
    return loads_;
  wrapped_ = centers;
  for (auto& c : wrapped_)
    c[0] -= length_ * std::floor(c[0] / length_);
  const auto start = std::chrono::steady_clock::now();
  // The FE solve (Trilinos) leaves OpenMP at one thread: restore the SPH loops' count.
  const int threads = omp_get_max_threads();
  MagneticForceReport report = solver_->compute(wrapped_);
  omp_set_num_threads(threads);
  solve_time_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++solves_;
  mesh_regenerations_ += report.remeshed;
  amg_rebuilds_ += report.amg_rebuilt;
  if (solve_log_.is_open()) {
    // max_k |F_k - F_k,previous| / max_k |F_k,previous|: a wrong solve shows as a jump
    double change = 0, scale = 0;
    for (std::size_t k = 0; k < loads_.size() && k < report.loads.size(); ++k) {
      change = std::max(change, std::hypot(report.loads[k].force_x - loads_[k].force_x,
                                           report.loads[k].force_y - loads_[k].force_y));
      scale = std::max(scale, std::hypot(loads_[k].force_x, loads_[k].force_y));
    }
    std::string decision = report.mesh_decision;
    std::replace(decision.begin(), decision.end(), ',', ';');
    solve_log_ << time << ',' << solves_ << ',' << report.remeshed << ',' << report.amg_rebuilt
               << ',' << report.wall_time_s << ',' << report.error_indicator << ','
               << (solves_ > 1 && scale > 0 ? change / scale : 0.0) << ',' << decision
               << std::endl; // flushed: solves are rare, and a crashed run keeps its log
  }
  loads_ = std::move(report.loads);
  method_ = report.method;
  error_indicator_ = report.error_indicator;
  solved_at_ = centers;
  return loads_;
}

void MagneticCoupling::open_solve_log(const std::string& directory,
                                      const std::uint64_t resume_bytes) {
  const std::string path = directory + "/magnetic_solves.csv";
  if (resume_bytes > 0 && std::filesystem::exists(path)) {
    std::filesystem::resize_file(path, resume_bytes);
    solve_log_.open(path, std::ios::out | std::ios::app);
  } else {
    solve_log_.open(path);
    solve_log_ << "t,solve,remeshed,amg_rebuilt,wall_time_s,error_indicator,"
                  "largest_force_change,mesh_decision\n";
  }
  if (!solve_log_)
    throw std::runtime_error("cannot write " + path);
  solve_log_ << std::setprecision(10);
}

std::uint64_t MagneticCoupling::solve_log_bytes() {
  if (!solve_log_.is_open())
    return 0;
  solve_log_.flush();
  return static_cast<std::uint64_t>(solve_log_.tellp());
}

MagneticCouplingState MagneticCoupling::state() const {
  MagneticCouplingState s;
  s.solved_at = solved_at_;
  for (const auto& l : loads_)
    s.loads.insert(s.loads.end(), {l.force_x, l.force_y, l.torque});
  s.solves = solves_;
  s.requests = requests_;
  s.mesh_regenerations = mesh_regenerations_;
  s.amg_rebuilds = amg_rebuilds_;
  s.solve_time = solve_time_;
  s.error_indicator = error_indicator_;
  s.method = method_;
  if (solver_)
    s.mesh_origin = solver_->mesh_origin();
  return s;
}

void MagneticCoupling::restore(const MagneticCouplingState& s) {
  solved_at_ = s.solved_at;
  loads_.resize(s.loads.size() / 3);
  for (std::size_t k = 0; k < loads_.size(); ++k)
    loads_[k] = {s.loads[3 * k], s.loads[3 * k + 1], s.loads[3 * k + 2]};
  solves_ = s.solves;
  requests_ = s.requests;
  mesh_regenerations_ = s.mesh_regenerations;
  amg_rebuilds_ = s.amg_rebuilds;
  solve_time_ = s.solve_time;
  error_indicator_ = s.error_indicator;
  method_ = s.method;
  if (solver_)
    solver_->restore_mesh_origin(s.mesh_origin); // the FE mesh of the interrupted run
}

} // namespace magchain
