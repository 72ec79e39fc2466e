#include "simulation.h"

#include <stdexcept>

namespace magchain {
int run_simulation(const Scene&) { throw std::runtime_error("run: not implemented yet"); }
} // namespace magchain
