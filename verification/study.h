// Registry of verification studies: each file in verification/studies/ registers one
// `./magchain verify NAME` with a static StudyRegistration.
#pragma once

#include <functional>
#include <map>
#include <string>

namespace magchain::verification {

struct StudyOptions {
  bool quick = false; // the coarse variant that finishes in minutes
  std::string results_directory = "verification/results";
};

using StudyFunction = std::function<int(const StudyOptions&)>;

struct Study {
  std::string description;
  StudyFunction run;
};

std::map<std::string, Study>& study_registry();

struct StudyRegistration {
  StudyRegistration(const std::string& name, const std::string& description, StudyFunction run) {
    study_registry()[name] = Study{description, std::move(run)};
  }
};

} // namespace magchain::verification
