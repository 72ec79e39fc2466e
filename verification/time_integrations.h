// The time integrations that the studies compare (time-to-solution, chain-loads): each
// variant's name and the scene settings that make it (docs/method.md).
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace magchain::verification {

struct Integration {
  std::string name;                   // the tables' variant column
  std::vector<std::string> overrides; // its settings on top of the scene's
};

// `base` followed by `extra`: a variant that adds settings to another.
inline std::vector<std::string> extended(std::vector<std::string> base,
                                         std::initializer_list<std::string> extra) {
  base.insert(base.end(), extra);
  return base;
}

inline const std::vector<Integration>& time_integrations() {
  static const std::vector<std::string> projection_backward_euler = {
      "SPH/viscous step=implicit",
      "SPH/pressure step=projection",
      "SPH/body coupling=monolithic",
      "Contact/implicit=true",
      "SPH/implicit viscous preconditioner=two-level",
      "SPH/pressure preconditioner=two-level"};
  static const std::vector<Integration> list = {
      {"explicit", {"SPH/viscous step=explicit"}},
      {"implicit", {"SPH/viscous step=implicit"}},
      {"implicit-summation", {"SPH/viscous step=implicit", "SPH/density=summation"}},
      {"crank-nicolson",
       {"SPH/viscous step=crank-nicolson", "SPH/body coupling=monolithic",
        "SPH/transport shift time=explicit"}},
      {"projection",
       {"SPH/viscous step=crank-nicolson", "SPH/pressure step=projection",
        "SPH/body coupling=monolithic", "Contact/implicit=true"}},
      {"projection-backward-euler", projection_backward_euler},
      {"projection-two-level",
       {"SPH/viscous step=crank-nicolson", "SPH/pressure step=projection",
        "SPH/body coupling=monolithic", "Contact/implicit=true",
        "SPH/implicit viscous preconditioner=two-level", "SPH/pressure preconditioner=two-level"}},
      // projection-backward-euler without the density-invariance term, whose number density
      // counts the turning cylinders' staircase particles, and with the sub-grid film below
      // one spacing, the gaps that hold no fluid particle
      {"projection-film", extended(projection_backward_euler,
                                   {"SPH/pressure density relaxation=0", "Lubrication/cutoff=1"})},
      // projection-film with the film below two spacings, where the gap holds at most one
      // layer of fluid particles, so that at a/dp = 18.75 (gap: one spacing) it still acts
      {"projection-wide-film",
       extended(projection_backward_euler,
                {"SPH/pressure density relaxation=0", "Lubrication/cutoff=2"})}};
  return list;
}

/// The variant of that name (std::invalid_argument if there is none).
inline const Integration& time_integration(const std::string& name) {
  for (const auto& i : time_integrations())
    if (i.name == name)
      return i;
  throw std::invalid_argument("no time integration named " + name);
}

} // namespace magchain::verification
