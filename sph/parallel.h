// OpenMP parallel loops are worth their fork/join cost only above this many particles;
// below, every loop runs on one thread (small verification cases, busy machines).
#pragma once

#include <cstddef>

namespace magchain::sph {
constexpr std::size_t parallel_threshold = 4096;
}
