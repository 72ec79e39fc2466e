#include "src/cli/sweep_gather.h"

#include "src/cli/run_summary.h"
#include "src/cli/text_util.h"
#include "src/input/scene.h"
#include "src/run/rheology.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include <unistd.h>

namespace magchain {

namespace fs = std::filesystem;

namespace {

const double nan_value = std::numeric_limits<double>::quiet_NaN();

// Columns `names` of a CSV with a header line; rows that do not parse are skipped.
std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                  const std::vector<std::string>& names) {
  std::vector<std::vector<double>> columns(names.size());
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line))
    return columns;
  const auto header = split(line, ',');
  std::vector<int> index(names.size(), -1);
  for (std::size_t k = 0; k < names.size(); ++k)
    for (std::size_t h = 0; h < header.size(); ++h)
      if (header[h] == names[k])
        index[k] = static_cast<int>(h);
  if (std::find(index.begin(), index.end(), -1) != index.end())
    return columns;
  while (std::getline(in, line)) {
    const auto fields = split(line, ',');
    std::vector<double> row(names.size());
    bool ok = true;
    for (std::size_t k = 0; k < names.size() && ok; ++k) {
      if (index[k] >= static_cast<int>(fields.size())) {
        ok = false;
        break;
      }
      char* end = nullptr;
      row[k] = std::strtod(fields[index[k]].c_str(), &end);
      ok = end != fields[index[k]].c_str();
    }
    if (!ok)
      continue;
    for (std::size_t k = 0; k < names.size(); ++k)
      columns[k].push_back(row[k]);
  }
  return columns;
}

double phase_deg(const HarmonicFit& fit) {
  return std::atan2(fit.cosine[0], fit.sine[0]) * 180.0 / M_PI;
}

double wrap_deg(double angle) {
  while (angle > 180.0)
    angle -= 360.0;
  while (angle <= -180.0)
    angle += 360.0;
  return angle;
}

std::string csv_number(double value) {
  if (std::isnan(value))
    return "";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(7) << value;
  return s.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos)
    return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// CPU seconds of a case's process(es), recorded by the sweep (wall time on a shared
// machine also counts the waiting); NaN if not recorded.
double recorded_cpu_time(const SweepCase& c) {
  const std::string cpu = read_text(c.directory + "/sweep-cpu.txt");
  return cpu.empty() ? nan_value : std::strtod(cpu.c_str(), nullptr);
}

} // namespace

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> columns = {"N",
                                                   "mason",
                                                   "re_p",
                                                   "re",
                                                   "omega",
                                                   "gamma0",
                                                   "gdot0",
                                                   "G_abs",
                                                   "G_abs_norm",
                                                   "psi_deg",
                                                   "G_storage",
                                                   "G_storage_norm",
                                                   "G_loss",
                                                   "eta_dynamic",
                                                   "eta_dynamic_norm",
                                                   "third_ratio",
                                                   "fifth_ratio",
                                                   "psi_x_gamma_deg",
                                                   "psi_sigma_x_deg",
                                                   "P1_amplitude_over_a",
                                                   "tilt_amplitude_deg",
                                                   "stokes",
                                                   "particles",
                                                   "steps",
                                                   "wall_time_s",
                                                   "cpu_time_s"};
  return columns;
}

DeflectionPhases
deflection_phases(const std::vector<double>& t_stress, const std::vector<double>& strain,
                  const std::vector<double>& stress, const std::vector<double>& t_chain,
                  const std::vector<double>& deflection, double omega, double t0, double t1) {
  const HarmonicFit g = fit_harmonics(t_stress, strain, omega, t0, t1);
  const HarmonicFit s = fit_harmonics(t_stress, stress, omega, t0, t1);
  const HarmonicFit d = fit_harmonics(t_chain, deflection, omega, t0, t1);
  DeflectionPhases phases;
  phases.psi_x_gamma_deg = wrap_deg(phase_deg(d) - phase_deg(g));
  phases.psi_sigma_x_deg = wrap_deg(phase_deg(s) - phase_deg(d));
  phases.amplitude = d.amplitude(0);
  return phases;
}

CaseSummary read_case_summary(const SweepSpec& spec, const SweepCase& c) {
  CaseSummary out;
  for (const auto& column : summary_columns())
    out.values[column] = nan_value;
  const std::optional<RunSummary> read = RunSummary::read(c.directory + "/summary.json");
  if (!read) {
    out.status = fs::exists(c.directory + "/log.txt") ? "failed" : "missing";
    return out;
  }
  const RunSummary& summary = *read;
  out.status = summary.text("status").empty() ? "failed" : summary.text("status");
  const Scene scene = read_scene(spec.base_case, c.overrides);
  auto& v = out.values;
  v["N"] = static_cast<double>(scene.particles.count());
  v["mason"] = summary.number("dimensionless/Mn");
  v["re_p"] = summary.number("dimensionless/Re_p");
  v["re"] = summary.number("dimensionless/Re");
  v["omega"] = scene.flow.angular_frequency;
  v["gamma0"] = summary.number("dimensionless/gamma0");
  v["gdot0"] = scene.flow.shear_rate_amplitude;
  const double eta_w = scene.fluid.viscosity * scene.flow.angular_frequency;
  v["G_abs"] = summary.number("G_abs");
  v["G_abs_norm"] = summary.number("G_abs_norm");
  v["psi_deg"] = summary.number("psi_deg");
  v["G_storage"] = summary.number("G_storage");
  v["G_storage_norm"] = v["G_storage"] / eta_w;
  v["G_loss"] = summary.number("G_loss");
  v["eta_dynamic"] = summary.number("eta_dynamic");
  v["eta_dynamic_norm"] = v["eta_dynamic"] / scene.fluid.viscosity;
  v["third_ratio"] = summary.number("harmonics/third_ratio");
  v["fifth_ratio"] = summary.number("harmonics/fifth_ratio");
  v["stokes"] = scene.fluid.density * scene.flow.angular_frequency * scene.domain.height *
                scene.domain.height / v["G_abs"];
  v["particles"] = summary.number("particles");
  v["steps"] = summary.number("steps");
  v["wall_time_s"] = summary.number("wall_time_s");
  v["cpu_time_s"] = recorded_cpu_time(c);
  // P1 (the lowest cylinder) and the chain tilt over the analysis window.
  const std::vector<double> window = summary.numbers("analysis_window");
  if (scene.particles.count() > 0 && window.size() == 2) {
    const double t0 = window[0], t1 = window[1];
    const auto stress =
        read_csv_columns(c.directory + "/stress.csv", {"t", "strain", "sigma_bottom", "sigma_top"});
    const auto chain = read_csv_columns(c.directory + "/chain.csv", {"t", "P1_dx", "tilt_deg"});
    double lowest = scene.particles.centers.front()[1];
    for (const auto& center : scene.particles.centers)
      lowest = std::min(lowest, center[1]);
    // Affine direction: a tracer at height y moves with gamma (y - H/2).
    const double affine_sign = lowest < 0.5 * scene.domain.height ? -1.0 : 1.0;
    if (!stress[0].empty() && !chain[0].empty()) {
      std::vector<double> sigma(stress[0].size()), d(chain[0].size());
      for (std::size_t k = 0; k < sigma.size(); ++k)
        sigma[k] = 0.5 * (stress[2][k] + stress[3][k]);
      for (std::size_t k = 0; k < d.size(); ++k)
        d[k] = affine_sign * chain[1][k];
      const auto phases = deflection_phases(stress[0], stress[1], sigma, chain[0], d,
                                            scene.flow.angular_frequency, t0, t1);
      v["psi_x_gamma_deg"] = phases.psi_x_gamma_deg;
      v["psi_sigma_x_deg"] = phases.psi_sigma_x_deg;
      v["P1_amplitude_over_a"] = phases.amplitude / scene.particles.radius;
      const HarmonicFit tilt =
          fit_harmonics(chain[0], chain[2], scene.flow.angular_frequency, t0, t1);
      v["tilt_amplitude_deg"] = tilt.amplitude(0);
    }
  }
  return out;
}

const std::vector<std::string>& forces_columns() {
  static const std::vector<std::string> columns = {
      "Fx_fe", "Fy_fe", "Tz_fe", "Fx_sph",      "Fy_sph",           "Tz_sph",
      "dFx",   "dFy",   "dTz",   "force_error", "case_force_error", "cpu_time_s"};
  return columns;
}

ForcesSummary read_forces_summary(const SweepCase& c) {
  ForcesSummary out;
  std::ifstream in(c.directory + "/forces.csv");
  std::string line;
  if (!in || !std::getline(in, line) || line != "solver,cylinder,x,y,Fx,Fy,Tz") {
    out.status = fs::exists(c.directory + "/log.txt") ? "failed" : "missing";
    return out;
  }
  out.status = "completed";
  auto cylinder = [&](int number, double x, double y) -> CylinderForces& {
    for (auto& entry : out.cylinders)
      if (entry.cylinder == number)
        return entry;
    CylinderForces entry;
    entry.cylinder = number;
    entry.x = x;
    entry.y = y;
    for (const auto& column : forces_columns())
      entry.values[column] = nan_value;
    out.cylinders.push_back(entry);
    return out.cylinders.back();
  };
  while (std::getline(in, line)) {
    const auto fields = split(line, ',');
    if (fields.size() != 7 || (fields[0] != "fe" && fields[0] != "sph"))
      continue;
    CylinderForces& entry =
        cylinder(std::atoi(fields[1].c_str()), std::strtod(fields[2].c_str(), nullptr),
                 std::strtod(fields[3].c_str(), nullptr));
    entry.values["Fx_" + fields[0]] = std::strtod(fields[4].c_str(), nullptr);
    entry.values["Fy_" + fields[0]] = std::strtod(fields[5].c_str(), nullptr);
    entry.values["Tz_" + fields[0]] = std::strtod(fields[6].c_str(), nullptr);
  }
  // Differences, normalised by the largest FE force of the case (as verify sph-vs-fe).
  double scale = 0, case_error = 0;
  for (const auto& entry : out.cylinders)
    scale = std::max(scale, std::hypot(entry.values.at("Fx_fe"), entry.values.at("Fy_fe")));
  for (auto& entry : out.cylinders) {
    auto& v = entry.values;
    v["dFx"] = v["Fx_sph"] - v["Fx_fe"];
    v["dFy"] = v["Fy_sph"] - v["Fy_fe"];
    v["dTz"] = v["Tz_sph"] - v["Tz_fe"];
    v["force_error"] = std::hypot(v["dFx"], v["dFy"]) / scale;
    case_error = std::max(case_error, v["force_error"]);
  }
  const double cpu = recorded_cpu_time(c);
  for (auto& entry : out.cylinders) {
    entry.values["case_force_error"] = scale > 0 ? case_error : nan_value;
    entry.values["cpu_time_s"] = cpu;
  }
  return out;
}

namespace {

// The parameter columns: every label that some case sets, in order of appearance.
std::vector<std::string> parameter_columns(const SweepSpec& spec,
                                           const std::vector<SweepCase>& cases) {
  std::vector<std::string> columns;
  for (const auto& c : cases)
    for (const auto& a : c.parameters) {
      const std::string label = parameter_label(spec, a.first);
      if (std::find(columns.begin(), columns.end(), label) == columns.end())
        columns.push_back(label);
    }
  return columns;
}

// "case,status,PARAMETERS," (the start of every row of a case).
std::string row_start(const SweepSpec& spec, const SweepCase& c, const std::string& status,
                      const std::vector<std::string>& parameters) {
  std::string row = csv_field(c.name) + "," + status;
  for (const auto& p : parameters) {
    std::string value;
    for (const auto& a : c.parameters)
      if (parameter_label(spec, a.first) == p)
        value = a.second;
    row += "," + csv_field(value);
  }
  return row + ",";
}

// The rows of a `run` sweep; returns the number of completed cases.
int run_rows(const SweepSpec& spec, const std::vector<SweepCase>& cases,
             const std::set<std::string>& running, const std::vector<std::string>& parameters,
             std::ostream& csv) {
  int completed = 0;
  for (const auto& c : cases) {
    CaseSummary summary = read_case_summary(spec, c);
    if (running.count(c.name) && summary.status == "failed")
      summary.status = "running";
    completed += summary.status == "completed";
    csv << row_start(spec, c, summary.status, parameters);
    for (const auto& r : summary_columns())
      csv << csv_number(summary.values.at(r)) << ",";
    csv << csv_field(c.directory) << "\n";
  }
  return completed;
}

// The rows of a `forces` sweep, one per cylinder (one empty row for a case without
// results); returns the number of completed cases.
int forces_rows(const SweepSpec& spec, const std::vector<SweepCase>& cases,
                const std::set<std::string>& running, const std::vector<std::string>& parameters,
                std::ostream& csv) {
  int completed = 0;
  for (const auto& c : cases) {
    ForcesSummary summary = read_forces_summary(c);
    if (running.count(c.name) && summary.status == "failed")
      summary.status = "running";
    completed += summary.status == "completed";
    const std::string start = row_start(spec, c, summary.status, parameters);
    if (summary.cylinders.empty())
      csv << start << ",,," << std::string(forces_columns().size(), ',') << csv_field(c.directory)
          << "\n";
    for (const auto& entry : summary.cylinders) {
      csv << start << entry.cylinder << "," << csv_number(entry.x) << "," << csv_number(entry.y)
          << ",";
      for (const auto& r : forces_columns())
        csv << csv_number(entry.values.at(r)) << ",";
      csv << csv_field(c.directory) << "\n";
    }
  }
  return completed;
}

} // namespace

int gather_sweep(const SweepSpec& spec, const std::vector<SweepCase>& cases,
                 const std::set<std::string>& running) {
  const std::vector<std::string> parameters = parameter_columns(spec, cases);
  const bool forces = spec.command == SweepCommand::forces;
  std::ostringstream csv;
  csv << "case,status";
  for (const auto& p : parameters)
    csv << "," << csv_field(p);
  if (forces)
    csv << ",cylinder,x,y";
  for (const auto& r : forces ? forces_columns() : summary_columns())
    csv << "," << r;
  csv << ",directory\n";
  const int completed = forces ? forces_rows(spec, cases, running, parameters, csv)
                               : run_rows(spec, cases, running, parameters, csv);
  fs::create_directories(spec.output_directory);
  // Atomic: concurrent ranks may gather at the same time.
  const std::string path = spec.output_directory + "/sweep.csv";
  const std::string partial = path + ".partial." + std::to_string(getpid());
  {
    std::ofstream out(partial);
    out << csv.str();
  }
  fs::rename(partial, path);
  return completed;
}

} // namespace magchain
