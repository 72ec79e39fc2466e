// `magchain windows RUN_DIR [--window STRAIN] [--viscosity ETA0]`: the history of sigma* of a
// steady-shear run, window by window from zero strain (rheology.h, strain_windows), read
// from RUN_DIR/stress.csv, as CSV on stdout: strain_begin,strain_end,sigma_star,change,samples
// (change: relative to the window before). It works on a run still in progress, and shows
// how far sigma* still drifts when the steady criterion stops a run.
#pragma once

#include <ostream>
#include <string>

namespace magchain {

/// window_strain <= 0: the run's Rheology/steady window strain is not known from the
/// files, so 0.5 (the default) is used; viscosity <= 0: eta0 from RUN_DIR/summary.json.
int windows_command(const std::string& run_directory, double window_strain, double viscosity,
                    std::ostream& csv);

} // namespace magchain
