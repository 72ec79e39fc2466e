// The coupled run: SPH fluid in the sheared channel (+ cylinders and magnetics as the
// scene asks), observers, rheology, outputs. One call of run_simulation() is one
// `magchain run`.
#pragma once

#include "scene.h"

namespace magchain {

/// Runs the scene, writes summary.json, stress.csv and snapshots into the scene's
/// output directory; returns the process exit code (0, or 3 if the run went unstable).
int run_simulation(const Scene& scene);

} // namespace magchain
