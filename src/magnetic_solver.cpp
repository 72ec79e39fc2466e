#include "magnetic_solver.h"

#include "fe_magnetic_solver.h"

namespace magchain {

std::unique_ptr<MagneticSolver> create_magnetic_solver(MagneticSolverKind kind,
                                                       const Scene& scene) {
  switch (kind) {
  case MagneticSolverKind::fe:
    return std::make_unique<FEMagneticSolver>(scene);
  case MagneticSolverKind::sph:
    throw InputError(
        "Magnetics/solver = sph: the SPH magnetostatic solver is not available in this build yet");
  case MagneticSolverKind::none:
    break;
  }
  return nullptr;
}

} // namespace magchain
