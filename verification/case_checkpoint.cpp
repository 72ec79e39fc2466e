#include "case_checkpoint.h"

#include "src/input/input_error.h"

#include <filesystem>
#include <iostream>

namespace magchain::verification {

std::optional<Checkpoint> checkpoint_to_continue(const std::string& directory, const Scene& scene,
                                                 const std::string& study,
                                                 const std::string& label) {
  namespace fs = std::filesystem;
  std::optional<Checkpoint> checkpoint;
  if (fs::exists(checkpoint_path(directory)) && !fs::exists(directory + "/summary.json")) {
    try {
      checkpoint = read_checkpoint(directory);
    } catch (const InputError& error) { // another format, or corrupt: start afresh
      std::cerr << study << ": " << label << ": " << error.what() << "; starting afresh\n";
      checkpoint.reset();
    }
    if (checkpoint && checkpoint->scene_text == scene.source_text &&
        checkpoint->overrides == scene.overrides) {
      std::cerr << study << ": " << label << ": continuing from the checkpoint at step "
                << checkpoint->loop.step << "\n";
      return checkpoint;
    }
  }
  fs::remove_all(directory);
  return std::nullopt;
}

} // namespace magchain::verification
