// Observers of the suspended cylinders: per-cylinder state and loads (cylinders.csv) and
// the chain's shape (chain.csv): tilt of the least-squares line through the centres,
// measured from the field direction y (positive towards +x, the top wall's motion), and
// the deflection of the bottom cylinder P1 from its initial position.
#pragma once

#include "sph/rigid_cylinders.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace magchain {

/// Loads on one cylinder by origin [N/m, N m/m].
struct CylinderLoads {
  sph::Load hydrodynamic, magnetic, contact;
  sph::Load lubrication; // the sub-grid film at t_n (applied implicitly)
};

struct ChainShape {
  double tilt_deg = 0;            // atan of dx/dy of the line through the centres
  double bottom_deflection_x = 0; // P1: x - x(0) of the lowest cylinder [m]
  double bottom_deflection_y = 0; // [m]
};

/// Shape of the chain; `initial` are the centres at t = 0 (x unwrapped throughout).
ChainShape chain_shape(const std::vector<sph::RigidCylinder>& cylinders,
                       const std::vector<std::array<double, 2>>& initial);

class ChainObserver {
public:
  ChainObserver() = default;
  /// Opens DIR/cylinders.csv and DIR/chain.csv with their headers.
  void open(const std::string& directory);
  /// Resumes them: cut back to the given lengths [bytes], then appended to.
  void resume(const std::string& directory, std::uint64_t cylinders_bytes,
              std::uint64_t chain_bytes);
  /// Current lengths [bytes] (after a flush), for checkpoints.
  std::uint64_t cylinders_bytes() {
    return cylinders_csv_ ? std::uint64_t(cylinders_csv_.tellp()) : 0;
  }
  std::uint64_t chain_bytes() { return chain_csv_ ? std::uint64_t(chain_csv_.tellp()) : 0; }
  /// One row per cylinder at t_n: centre, velocities of `motions` (from entry `first`),
  /// rotation angle and loads; one chain row.
  void record(double time, double strain, const std::vector<sph::RigidCylinder>& cylinders,
              const std::vector<sph::RigidMotion>& motions, std::size_t first,
              const std::vector<CylinderLoads>& loads, const ChainShape& shape, double min_gap,
              long magnetic_solves);
  void flush();

private:
  std::ofstream cylinders_csv_, chain_csv_;
};

} // namespace magchain
