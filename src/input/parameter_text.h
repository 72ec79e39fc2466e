// What the declarations of scene.cpp and fe_settings.cpp share: a default's text written
// from the settings struct's member (so that the two cannot disagree), and named patterns
// for the entries that are not one plain number, which are checked when they are read.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>
#include <string>

namespace magchain {

/// A number as a case file writes it: powers of ten below 0.01 as 1e-N (tolerances),
/// any other number in up to 15 significant digits (0.25, 18.75, 1000).
inline std::string default_text(double value) {
  if (value > 0 && value < 0.01) {
    const std::string power =
        "1e" + std::to_string(static_cast<int>(std::round(std::log10(value))));
    if (std::stod(power) == value)
      return power;
  }
  std::ostringstream text;
  text.precision(15);
  text << value;
  return text.str();
}

inline std::string default_text(bool value) {
  return value ? "true" : "false";
}

/// A quantity with an optional unit ("1.25 mm", "2 pi"), read by src/input/units.h.
inline const dealii::Patterns::Anything quantity_with_unit;
/// A plain number of particle spacings dp, or a length with its unit ("0.0667 mm").
inline const dealii::Patterns::Anything spacings_or_length_text;
/// A plain number or a word ("inf", "auto") that the entry's documentation names.
inline const dealii::Patterns::Anything number_or_word;
/// Text read by the entry's own parser: a list, a pair of coordinates, a path.
inline const dealii::Patterns::Anything structured_text;

} // namespace magchain
