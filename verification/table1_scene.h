// cases/table1_chain8.prm as the studies run it. The scene's own defaults are the README's
// first run: the fastest step within 1 % of Kang et al. at a/dp = 6 (Crank-Nicolson,
// monolithic bodies, the field re-solved after 0.03 a). The studies start instead from the
// settings their tables were measured with, and name every setting they vary on top.
#pragma once

#include "src/input/scene.h"

#include <array>
#include <sstream>
#include <string>
#include <vector>

namespace magchain::verification {

inline constexpr const char* table1_scene_file = "cases/table1_chain8.prm";

/// The studies' baseline: the explicit viscous step, partitioned bodies, the transport shift
/// over the run's step and the field re-solved after 0.01 a.
inline const std::vector<std::string>& table1_study_baseline() {
  static const std::vector<std::string> settings = {
      "SPH/viscous step=explicit", "SPH/body coupling=partitioned", "SPH/transport shift time=step",
      "Magnetics/re-solve distance=0.01"};
  return settings;
}

/// The Table 1 scene under the studies' baseline, then `overrides` (the last setting wins).
inline Scene read_table1_scene(const std::vector<std::string>& overrides) {
  std::vector<std::string> settings = table1_study_baseline();
  settings.insert(settings.end(), overrides.begin(), overrides.end());
  return read_scene(table1_scene_file, settings);
}

/// The `Particles/centers` setting that places cylinders at `centers` [m].
inline std::string centers_setting(const std::vector<std::array<double, 2>>& centers) {
  std::ostringstream s;
  s.precision(12);
  for (std::size_t k = 0; k < centers.size(); ++k)
    s << (k ? "; " : "") << centers[k][0] << "," << centers[k][1];
  return s.str();
}

} // namespace magchain::verification
