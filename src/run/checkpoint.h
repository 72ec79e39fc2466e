// Checkpoint and restart of a run: everything the step loop carries from one step to the
// next (particles, solver and cylinder state, stress bins, magnetic coupling, output file
// lengths) in DIR/checkpoint.h5 (HDF5 with checksums), written atomically (to a temporary file,
// then renamed). `magchain run --resume DIR` reads the scene named in it (file + --set overrides),
// restores the state, truncates the CSV outputs to what they held at the checkpoint and continues;
// with solver none or sph the result equals the uninterrupted run bit for bit. With fe the
// next field solve starts from a fresh mesh (differences at the FE mesh error, ~1e-4).
#pragma once

#include "sph/particle_system.h"
#include "sph/rigid_cylinders.h"
#include "src/run/run_state.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace magchain {

struct MagneticCouplingState {
  std::vector<std::array<double, 2>> solved_at;
  std::vector<double> loads; // Fx, Fy, Tz per cylinder
  long solves = 0, requests = 0, mesh_regenerations = 0;
  long amg_rebuilds = 0; // fe: CG stalled on a moved mesh with the old AMG hierarchy
  double solve_time = 0, error_indicator = 0;
  std::string method;
  std::vector<std::array<double, 2>> mesh_origin; // fe: centres the mesh was generated for
};

/// Lengths of the output files at a checkpoint: a resumed run cuts them back to these.
struct OutputLengths {
  std::vector<double> snapshot_times;
  std::vector<std::uint64_t> snapshot_sizes;
  std::uint64_t stress_csv_bytes = 0, cylinders_csv_bytes = 0, chain_csv_bytes = 0;
  std::uint64_t magnetic_solves_csv_bytes = 0;
};

struct Checkpoint {
  std::string scene_name, scene_text; // the scene as read (file text) and its overrides
  std::vector<std::string> overrides;
  double elapsed_wall_time_s = 0; // wall time of the run up to the checkpoint, all parts
  LoopState loop;
  sph::ParticleArrays particles;
  bool solver_first_step = true;
  double solver_last_dt = 0;
  std::vector<double> projection_pressure, projection_increment; // p^n and dp (projection)
  std::vector<sph::RigidCylinder> cylinders;
  bool cylinders_started = false;
  double cylinders_last_dt = 0;
  MagneticCouplingState magnetic;
  OutputLengths outputs;
};

/// DIR/checkpoint.h5: HDF5, every dataset with its Fletcher-32 checksum.
std::string checkpoint_path(const std::string& directory);
void write_checkpoint(const std::string& directory, const Checkpoint& checkpoint);
/// Throws InputError if the checkpoint is missing, not a magchain checkpoint, of another
/// format, truncated or corrupt (a failed checksum).
Checkpoint read_checkpoint(const std::string& directory);

} // namespace magchain
