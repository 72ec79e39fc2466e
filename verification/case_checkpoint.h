// The checkpoint a long case of a study continues from (table1, time-to-solution).
#pragma once

#include "src/input/scene.h"
#include "src/run/checkpoint.h"

#include <optional>
#include <string>

namespace magchain::verification {

/// A long case's run directory: the checkpoint to continue from, if `directory` holds one
/// written for this very scene (text and overrides) by a run that did not finish (no
/// summary.json); otherwise the directory is cleared and the case starts afresh. `study` and
/// `label` name the case in the message.
std::optional<Checkpoint> checkpoint_to_continue(const std::string& directory, const Scene& scene,
                                                 const std::string& study,
                                                 const std::string& label);

} // namespace magchain::verification
