#include "magnetic_solver.h"

namespace magchain {

std::unique_ptr<MagneticSolver> create_magnetic_solver(MagneticSolverKind kind, const Scene&) {
  switch (kind) {
  case MagneticSolverKind::fe:
    throw InputError("Magnetics/solver = fe: the finite-element solver is not available in this build yet");
  case MagneticSolverKind::sph:
    throw InputError("Magnetics/solver = sph: the SPH magnetostatic solver is not available in this build yet");
  case MagneticSolverKind::none:
    break;
  }
  return nullptr;
}

} // namespace magchain
