// ./magchain verify saos [--quick]: the paper's SAOS study (section 4.2, Tables 2-3) on
// cases/saos_chain9.prm, with the Newtonian limit (no cylinders) and the non-magnetic
// suspension (H0 = 0, Mn = inf) as baselines. The cases run as `magchain sweep` children
// (one process per case: the FE magnetics is not re-entrant), their summaries are
// gathered into saos.csv, and the paper's qualitative findings are checked against them.
#include "src/cli/sweep.h"
#include "src/input/scene.h"
#include "verification/reference/newtonian_shear.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

namespace magchain::verification {
namespace {

namespace fs = std::filesystem;

// H0 of Mn/omega = 0.0062 s at gamma0 = 0.4/pi (Mn = 0.039 at omega = 2 pi), paper Fig. 20.
const char* field_0062 = "125319";

struct SaosCase {
  std::string id;                   // how the findings refer to it
  std::string role;                 // newtonian | no field | field
  std::vector<Assignment> settings; // on top of the base case and the study's fixed settings
};

std::vector<Assignment> suspension(const std::string& mason, const std::string& re_p) {
  if (mason == "0.039") // via H0, so that it is also the omega = 2 pi point of Fig. 20
    return {{"Magnetics/Mason number", "0"},
            {"Magnetics/applied field", field_0062},
            {"Fluid/particle Reynolds number", re_p}};
  return {{"Magnetics/Mason number", mason}, {"Fluid/particle Reynolds number", re_p}};
}

std::vector<SaosCase> study_cases(bool quick) {
  std::vector<SaosCase> cases;
  auto newtonian = [&](const std::string& re_p) {
    cases.push_back({"newtonian@" + re_p,
                     "newtonian",
                     {{"Particles/chain cylinders", "0"},
                      {"Magnetics/Mason number", "inf"},
                      {"Magnetics/solver", "none"},
                      {"Fluid/particle Reynolds number", re_p}}});
  };
  auto add = [&](const std::string& mason, const std::string& re_p) {
    cases.push_back(
        {mason + "@" + re_p, mason == "inf" ? "no field" : "field", suspension(mason, re_p)});
  };
  auto blockage = [&](const std::string& n, const std::string& mason) {
    auto settings = suspension(mason, "0.003125");
    settings.insert(settings.begin(), {"Particles/chain cylinders", n});
    cases.push_back({"N" + n + "/" + mason, mason == "inf" ? "no field" : "field", settings});
  };
  // Constant gamma0 = 0.4/pi and H0 (Mn/omega = 0.0062 s), fixed density 2500 kg/m^3.
  auto frequency = [&](const std::string& omega, const std::string& gdot0) {
    cases.push_back({"omega=" + omega,
                     "field",
                     {{"Magnetics/Mason number", "0"},
                      {"Magnetics/applied field", field_0062},
                      {"Fluid/particle Reynolds number", "0"},
                      {"Fluid/density", "2500 kg/m^3"},
                      {"Flow/angular frequency", omega},
                      {"Flow/shear rate amplitude", gdot0}}});
  };
  if (quick) {
    for (const char* re_p : {"0.003125", "0.0125"})
      newtonian(re_p);
    for (const char* mason : {"inf", "0.16", "0.039", "0.016"})
      add(mason, "0.003125");
    for (const char* mason : {"inf", "0.039", "0.016"})
      add(mason, "0.0125");
    blockage("5", "0.039");
    frequency("pi", "0.4");
    frequency("4 pi", "1.6");
    return cases;
  }
  for (const char* re_p : {"0.00125", "0.003125", "0.00625", "0.0125"}) {
    newtonian(re_p);
    for (const char* mason : {"inf", "0.16", "0.08", "0.053", "0.039", "0.028", "0.016"})
      add(mason, re_p);
  }
  for (const char* n : {"5", "7"})
    for (const char* mason : {"inf", "0.16", "0.039", "0.016"})
      blockage(n, mason);
  frequency("pi/2", "0.2");
  frequency("pi", "0.4");
  frequency("4 pi", "1.6");
  return cases;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Identity of the executable that runs the cases: its size and a hash of its bytes.
std::string binary_stamp(const std::string& path) {
  const std::string bytes = read_text(path);
  std::ostringstream s;
  s << path << " " << bytes.size() << " " << std::hash<std::string>{}(bytes) << "\n";
  return s.str();
}

struct Finding {
  std::string finding, paper;
  // Returns the magchain observation and whether it agrees; empty text = rows missing.
  std::function<std::pair<std::string, bool>()> check;
};

// The variant's resolution and length: --quick is coarser and shorter.
struct Variant {
  bool quick;
  int a_over_dp;
  int periods;
};

Variant variant_of(const StudyOptions& options) {
  return {options.quick, options.quick ? 4 : 6, options.quick ? 2 : 3};
}

// The two particle Reynolds numbers of the Mn scan, and the paper's reference case (N = 9,
// Mn = 0.039) that several findings compare against.
const std::string re_low = "0.003125", re_high = "0.0125";
const std::string chain9_mn0039 = "0.039@" + re_low;

// The study as one sweep of explicit cases on top of the base case and the fixed settings.
SweepSpec saos_sweep_spec(const Variant& variant, const std::vector<SaosCase>& cases) {
  SweepSpec spec;
  spec.source_file = "verify saos";
  spec.base_case = "cases/saos_chain9.prm";
  spec.output_directory = variant.quick ? "output/verify-saos-quick" : "output/verify-saos";
  spec.threads_per_case = 1;
  spec.fixed = {{"SPH/particles per radius", std::to_string(variant.a_over_dp)},
                {"Time/periods", std::to_string(variant.periods)},
                {"Rheology/analysis periods", "1"}};
  // The FE solve (0.37 s for the chain of 9) dominates at a/dp = 4 when re-solved every
  // 0.01 a of motion (P1 travels about 4 a per period): --quick holds the forces for 0.05 a.
  if (variant.quick)
    spec.fixed.push_back({"Magnetics/re-solve distance", "0.05"});
  spec.labels = {
      {"Particles/chain cylinders", "N"},         {"Magnetics/Mason number", "Mn"},
      {"Magnetics/applied field", "H0"},          {"Magnetics/solver", "solver"},
      {"Fluid/particle Reynolds number", "Re_p"}, {"Fluid/density", "rho"},
      {"Flow/angular frequency", "omega"},        {"Flow/shear rate amplitude", "gdot0"}};
  for (const auto& c : cases)
    spec.explicit_cases.push_back(c.settings);
  return spec;
}

// Runs the cases as `magchain run` children, as many at a time as there are cores. Cases
// finished by this very magchain binary are kept (the study resumes); a rebuilt binary
// starts from scratch, so that the results come from the code as it is now.
int run_cases(const SweepSpec& spec) {
  const std::string stamp_path = spec.output_directory + "/magchain-binary.txt";
  const std::string stamp = binary_stamp(MAGCHAIN_BINARY);
  if (read_text(stamp_path) != stamp) {
    fs::remove_all(spec.output_directory);
    fs::create_directories(spec.output_directory);
    std::ofstream(stamp_path) << stamp;
  }
  SweepOptions sweep_options;
  sweep_options.executable = MAGCHAIN_BINARY;
  sweep_options.jobs = std::max(1u, std::thread::hardware_concurrency());
  return run_sweep(spec, sweep_options);
}

// A table cell: `precision` significant digits, "-" for a missing number.
std::string cell(double v, int precision = 4) {
  if (std::isnan(v))
    return "-";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  return ResultsTable::number(v, precision);
}

ResultsTable saos_table() {
  return ResultsTable("saos", {"case",
                               "role",
                               "N",
                               "mason",
                               "re_p",
                               "omega",
                               "gamma0",
                               "G_abs_norm",
                               "psi_deg",
                               "G_storage",
                               "eta_dynamic",
                               "G_storage_norm",
                               "eta_dynamic_norm",
                               "G_abs",
                               "G_loss",
                               "third_ratio",
                               "fifth_ratio",
                               "psi_x_gamma_deg",
                               "psi_sigma_x_deg",
                               "P1_amplitude_over_a",
                               "tilt_amplitude_deg",
                               "stokes",
                               "G_abs_norm_exact",
                               "psi_exact_deg",
                               "a_over_dp",
                               "periods",
                               "particles",
                               "steps",
                               "status",
                               "wall_time_s",
                               "cpu_time_s",
                               "quick"});
}

// The exact |G*|/(eta0 w) and Psi [deg] of the Newtonian fluid of a case (Appendix A).
std::pair<std::string, std::string> newtonian_exact_cells(const SweepSpec& spec,
                                                          const SweepCase& sweep_case) {
  const Scene scene = read_scene(spec.base_case, sweep_case.overrides);
  const reference::NewtonianOscillatoryShear exact(
      scene.fluid.density, scene.fluid.viscosity, scene.domain.height,
      scene.flow.wall_speed(scene.domain.height), scene.flow.angular_frequency);
  return {cell(exact.modulus() / (scene.fluid.viscosity * scene.flow.angular_frequency)),
          cell(exact.phase_angle() * 180 / M_PI)};
}

// The cases' summaries by case id, and the time they took.
struct GatheredCases {
  std::map<std::string, CaseSummary> by_id;
  double wall_total = 0, cpu_total = 0;
  std::map<std::string, double> cpu_by_role; // the most CPU time of one case per role
};

// Reads each case's summary and adds its row to `table`.
GatheredCases gather_rows(const std::vector<SaosCase>& cases, const SweepSpec& spec,
                          const std::vector<SweepCase>& sweep_cases, const Variant& variant,
                          ResultsTable& table) {
  GatheredCases gathered;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseSummary s = read_case_summary(spec, sweep_cases[k]);
    gathered.by_id[cases[k].id] = s;
    const auto& v = s.values;
    std::pair<std::string, std::string> exact{"-", "-"};
    if (cases[k].role == "newtonian")
      exact = newtonian_exact_cells(spec, sweep_cases[k]);
    const double wall = v.at("wall_time_s"), cpu = v.at("cpu_time_s");
    if (std::isfinite(wall))
      gathered.wall_total += wall;
    if (std::isfinite(cpu)) {
      gathered.cpu_total += cpu;
      double& most = gathered.cpu_by_role[cases[k].role];
      most = std::max(most, cpu);
    }
    std::vector<std::string> row = {cases[k].id, cases[k].role};
    for (const char* column :
         {"N", "mason", "re_p", "omega", "gamma0", "G_abs_norm", "psi_deg", "G_storage",
          "eta_dynamic", "G_storage_norm", "eta_dynamic_norm", "G_abs", "G_loss"})
      row.push_back(cell(v.at(column)));
    row.insert(row.end(),
               {cell(v.at("third_ratio"), 2), cell(v.at("fifth_ratio"), 2),
                cell(v.at("psi_x_gamma_deg")), cell(v.at("psi_sigma_x_deg")),
                cell(v.at("P1_amplitude_over_a"), 3), cell(v.at("tilt_amplitude_deg"), 3),
                cell(v.at("stokes"), 3), exact.first, exact.second,
                std::to_string(variant.a_over_dp), std::to_string(variant.periods),
                cell(v.at("particles"), 6), cell(v.at("steps"), 7), s.status, cell(wall, 4),
                cell(v.at("cpu_time_s"), 4), variant.quick ? "1" : "0"});
    table.add_row(row);
  }
  return gathered;
}

// A result column of a completed case; NaN where the case is missing or did not complete.
class CaseValues {
public:
  explicit CaseValues(const std::map<std::string, CaseSummary>& by_id) : by_id_(by_id) {}
  double operator()(const std::string& id, const std::string& column) const {
    const auto it = by_id_.find(id);
    if (it == by_id_.end() || it->second.status != "completed")
      return std::nan("");
    return it->second.values.at(column);
  }
  double modulus(const std::string& id) const { return (*this)(id, "G_abs_norm"); }
  double phase(const std::string& id) const { return (*this)(id, "psi_deg"); }

private:
  const std::map<std::string, CaseSummary>& by_id_;
};

// A number in the findings' table.
std::string finding_number(double x) {
  return cell(x, 3);
}

bool all_finite(std::initializer_list<double> xs) {
  for (double x : xs)
    if (!std::isfinite(x))
      return false;
  return true;
}

// One row per arrow of the paper's Tables 2 and 3 (and Fig. 18): the change of one
// quantity from case `from` to case `to`; +1 up, -1 down.
struct Arrow {
  std::string source, change, from, to;
  std::vector<std::pair<std::string, int>> quantities; // column, expected direction
};

std::vector<Arrow> paper_arrows() {
  return {
      {"Table 2",
       "presence of particles (Newtonian fluid -> no-field suspension)",
       "newtonian@" + re_low,
       "inf@" + re_low,
       {{"G_abs_norm", +1}, {"psi_deg", +1}, {"G_storage_norm", -1}, {"eta_dynamic_norm", +1}}},
      {"Table 2",
       "increasing inertia, no field",
       "inf@" + re_low,
       "inf@" + re_high,
       {{"G_abs_norm", +1},
        {"psi_deg", +1},
        {"G_storage_norm", -1},
        {"eta_dynamic_norm", +1},
        {"tilt_amplitude_deg", -1}}},
      {"Table 2",
       "strengthening the field with inertia (Mn = inf -> 0.039)",
       "inf@" + re_high,
       "0.039@" + re_high,
       {{"G_abs_norm", -1},
        {"psi_deg", -1},
        {"G_storage_norm", +1},
        {"eta_dynamic_norm", -1},
        {"tilt_amplitude_deg", -1}}},
      {"Table 2, Figs 20, 22",
       "increasing frequency above 2 pi (constant gamma0 and H0)",
       chain9_mn0039,
       "omega=4 pi",
       {{"G_abs", -1},
        {"psi_deg", +1},
        {"G_storage", -1},
        {"eta_dynamic", -1},
        {"tilt_amplitude_deg", +1}}},
      {"Table 3",
       "increasing inertia, strong field (Mn = 0.016)",
       "0.016@" + re_low,
       "0.016@" + re_high,
       {{"G_abs_norm", -1},
        {"psi_deg", +1},
        {"G_storage_norm", -1},
        {"eta_dynamic_norm", -1},
        {"tilt_amplitude_deg", +1}}},
      {"Table 3, Fig. 12",
       "strengthening a strong field (Mn = 0.039 -> 0.016)",
       chain9_mn0039,
       "0.016@" + re_low,
       {{"G_abs_norm", +1},
        {"psi_deg", -1},
        {"G_storage_norm", +1},
        {"eta_dynamic_norm", +1},
        {"tilt_amplitude_deg", -1}}},
      {"Table 3, Figs 20, 22",
       "increasing frequency up to 2 pi (constant gamma0 and H0)",
       "omega=pi",
       chain9_mn0039,
       {{"G_abs", +1},
        {"psi_deg", -1},
        {"G_storage", +1},
        {"eta_dynamic", -1},
        {"tilt_amplitude_deg", +1}}},
      {"Fig. 18",
       "blockage N = 5 -> 9 (Mn = 0.039)",
       "N5/0.039",
       chain9_mn0039,
       {{"G_abs_norm", +1}, {"psi_deg", -1}}},
  };
}

// One finding per quantity of each arrow: did it change in the paper's direction?
std::vector<Finding> arrow_findings(const CaseValues& value) {
  const std::map<std::string, std::string> quantity_name = {
      {"G_abs_norm", "|G*|/(eta0 w)"},
      {"psi_deg", "Psi [deg]"},
      {"G_storage_norm", "G'/(eta0 w) (elasticity)"},
      {"eta_dynamic_norm", "eta'/eta0 (viscous dissipation)"},
      {"tilt_amplitude_deg", "chain tilt amplitude [deg]"},
      // Across frequencies the moduli themselves (Figs 20, 22 plot |G*|, G', eta'), not
      // their ratios to eta0 w.
      {"G_abs", "|G*| [Pa]"},
      {"G_storage", "G' [Pa] (elasticity)"},
      {"eta_dynamic", "eta' [Pa s] (viscous dissipation)"}};
  std::vector<Finding> findings;
  for (const auto& arrow : paper_arrows())
    for (const auto& [column, direction] : arrow.quantities) {
      const std::string from = arrow.from, to = arrow.to, col = column;
      const int expected = direction;
      findings.push_back({arrow.source + ": " + arrow.change + " (" + from + " -> " + to +
                              "): " + quantity_name.at(column),
                          expected > 0 ? "up" : "down", [&value, from, to, col, expected] {
                            const double a = value(from, col), b = value(to, col);
                            if (!all_finite({a, b}))
                              return std::make_pair(std::string(), false);
                            return std::make_pair(finding_number(a) + " -> " + finding_number(b) +
                                                      " (" + (b > a ? "up" : "down") + ")",
                                                  (b - a) * expected > 0);
                          }});
    }
  return findings;
}

// The paper's findings on Psi and |G*| against Mn and Re_p (Figs 9-10).
std::vector<Finding> phase_angle_findings(const CaseValues& value) {
  const auto f = finding_number;
  return {
      {"no field (Mn = inf): Psi > 90 deg", "Psi > 90 deg at all Re_p shown (Fig. 10b)",
       [&value, f] {
         const double a = value.phase("inf@" + re_low), b = value.phase("inf@" + re_high);
         return std::make_pair(all_finite({a, b}) ? "Psi = " + f(a) + " (Re_p " + re_low + "), " +
                                                        f(b) + " (Re_p " + re_high + ")"
                                                  : std::string(),
                               all_finite({a, b}) && a > 90 && b > 90);
       }},
      {"strong field, Re_p = 0.003125: 0 < Psi < 90 deg", "acute at Mn = 0.028 (Figs 9b, 10b)",
       [&value, f] {
         const double a = value.phase("0.016@" + re_low), b = value.phase(chain9_mn0039);
         return std::make_pair(all_finite({a, b})
                                   ? "Psi = " + f(a) + " (Mn 0.016), " + f(b) + " (Mn 0.039)"
                                   : std::string(),
                               a > 0 && a < 90 && b > 0 && b < 90);
       }},
      {"|G*| decreases with Mn (Re_p = 0.003125, Mn 0.016 -> 0.039 -> 0.16)",
       "decreasing where Psi < 90 deg (Fig. 10a)",
       [&value, f] {
         const double a = value.modulus("0.016@" + re_low), b = value.modulus(chain9_mn0039),
                      c = value.modulus("0.16@" + re_low);
         return std::make_pair(all_finite({a, b, c})
                                   ? "|G*|/(eta0 w) = " + f(a) + ", " + f(b) + ", " + f(c)
                                   : std::string(),
                               a > b && b > c);
       }},
      {"Psi against Mn at Re_p = 0.003125 (Mn 0.016, 0.039, 0.16): a minimum near Mn = 0.04",
       "Psi falls with Mn below Mn ~ 0.04 and rises above (Fig. 10b; conclusions)",
       [&value, f] {
         const double a = value.phase("0.016@" + re_low), b = value.phase(chain9_mn0039),
                      c = value.phase("0.16@" + re_low);
         return std::make_pair(all_finite({a, b, c})
                                   ? "Psi = " + f(a) + ", " + f(b) + ", " + f(c) + " deg"
                                   : std::string(),
                               a > b && c > b);
       }},
      {"Psi turns obtuse near Mn = 0.04 at Re_p = 0.0125",
       "Psi ~ 90 deg at Mn ~ 0.04 (0.08 at Re_p = 0.00625), Fig. 10b",
       [&value, f] {
         const double a = value.phase("0.016@" + re_high), b = value.phase("0.039@" + re_high),
                      c = value.phase("inf@" + re_high);
         return std::make_pair(all_finite({a, b, c}) ? "Psi = " + f(a) + " (Mn 0.016), " + f(b) +
                                                           " (0.039), " + f(c) + " (inf)"
                                                     : std::string(),
                               a < 90 && std::abs(b - 90) < 10 && c > 90);
       }},
  };
}

// The paper's findings on the chain's deflection phase, the range of Psi over all
// suspensions and the linearity of the response.
std::vector<Finding> response_findings(const CaseValues& value,
                                       const std::vector<SaosCase>& cases) {
  const auto f = finding_number;
  return {
      {"P1 deflection phase Psi^{x-gamma} (Re_p = 0.003125): no field vs Mn = 0.039",
       "no field: small lag (< 0); Mn = 0.039: lead (> 0) (Figs 14, 15a)",
       [&value, f] {
         const double a = value("inf@" + re_low, "psi_x_gamma_deg"),
                      b = value(chain9_mn0039, "psi_x_gamma_deg");
         return std::make_pair(all_finite({a, b})
                                   ? "Psi^{x-gamma} = " + f(a) + " (inf), " + f(b) + " (0.039) deg"
                                   : std::string(),
                               a < 0 && a > -45 && b > 0);
       }},
      {"viscous response dominates: 45 <= Psi <= 135 deg (all suspensions)",
       "pi/4 <= Psi <= 3 pi/4 in all cases (Fig. 10b)",
       [&value, &cases, f] {
         double lo_psi = 1e9, hi_psi = -1e9;
         int n = 0;
         for (const auto& c : cases)
           if (c.role != "newtonian" && std::isfinite(value.phase(c.id))) {
             lo_psi = std::min(lo_psi, value.phase(c.id));
             hi_psi = std::max(hi_psi, value.phase(c.id));
             ++n;
           }
         return std::make_pair(n == 0 ? std::string()
                                      : "Psi in [" + f(lo_psi) + ", " + f(hi_psi) + "] deg",
                               n > 0 && lo_psi >= 45 && hi_psi <= 135);
       }},
      {"linearity at gamma0 = 0.127: 3rd and 5th harmonics small (< 5 % of the first)",
       "almost linear for gamma0 <= 0.13 (section 4.2)",
       [&value, &cases, f] {
         double third = 0, fifth = 0;
         int n = 0;
         for (const auto& c : cases) {
           const double t = value(c.id, "third_ratio"), v = value(c.id, "fifth_ratio");
           if (std::isfinite(t) && std::abs(value(c.id, "gamma0") - 0.4 / M_PI) < 1e-3) {
             third = std::max(third, t);
             fifth = std::max(fifth, v);
             ++n;
           }
         }
         return std::make_pair(n == 0 ? std::string()
                                      : "max |s3|/|s1| = " + f(third) +
                                            ", max |s5|/|s1| = " + f(fifth),
                               n > 0 && third < 0.05 && fifth < 0.05);
       }},
  };
}

// The findings' table in Markdown, and how many were checked and agree.
struct FindingsTally {
  std::string markdown;
  int agreeing = 0, checked = 0;
};

FindingsTally check_findings(const std::vector<Finding>& findings) {
  FindingsTally tally;
  std::ostringstream md;
  md << "\n\n## Findings\n\n| finding | paper | magchain | agrees? |\n|---|---|---|---|\n";
  for (const auto& finding : findings) {
    const auto [observed, agrees] = finding.check();
    const bool missing = observed.empty();
    md << "| " << finding.finding << " | " << finding.paper << " | "
       << (observed.empty() ? "(cases missing)" : observed) << " | "
       << (missing  ? "not run"
           : agrees ? "yes"
                    : "no")
       << " |\n";
    if (!missing) {
      ++tally.checked;
      tally.agreeing += agrees;
    }
  }
  tally.markdown = md.str();
  return tally;
}

// The notes of saos.md: what the cases and columns are, the time taken, the findings.
std::string study_notes(const Variant& variant, const GatheredCases& gathered,
                        const FindingsTally& tally) {
  std::ostringstream notes;
  notes << "Cases: cases/saos_chain9.prm (N = 9, chi = 0.1, L = 0.01 m, H = 0.025 m, a = 1.25 mm, "
           "gamma0 = 0.4/pi, omega = 2 pi, FE magnetics re-solved after "
        << (variant.quick ? "0.05" : "0.01")
        << " a of motion, "
           "contact range a/18.75) at a/dp = "
        << variant.a_over_dp << " (the paper: 18.75), " << variant.periods
        << " periods from the vertical chain in the linear shear profile, harmonic fit over the "
           "last period. Rows: newtonian = no cylinders (the same fluid, exact Appendix A value "
           "in G_abs_norm_exact); no field = H0 = 0 (mason = inf); N5/x = a chain of 5; omega=x = "
           "constant gamma0 and H0 = "
        << field_0062
        << " A/m (Mn/omega = 0.0062 s) with rho = 2500 kg/m^3, so gdot0 = omega gamma0 and Re_p "
           "grow with omega; its omega = 2 pi point is 0.039@0.003125. G_abs_norm = |G*|/(eta0 "
           "w), G_storage_norm = G'/(eta0 w), eta_dynamic_norm = eta'/eta0. P1 = the bottom "
           "cylinder; its deflection is taken along the affine direction (-x for a cylinder below "
           "mid-height) so that a tracer is in phase with the strain: psi_x_gamma_deg > 0 = P1 "
           "leads the strain, psi_sigma_x_deg = Psi - psi_x_gamma_deg; tilt_amplitude_deg = first "
           "harmonic of the chain's tilt. stokes = rho w H^2 / |G*|. Each case runs as a "
           "`magchain run` child process on one thread, two at a time; wall_time_s is per case "
           "(on a machine shared with other work it includes waiting for a core), cpu_time_s "
           "the CPU time of its process ("
        << cell(gathered.wall_total, 4) << " s wall and " << cell(gathered.cpu_total, 4)
        << " s CPU in all; the most CPU per role:";
  for (const auto& [role, cpu] : gathered.cpu_by_role)
    notes << " " << role << " " << cell(cpu, 4) << " s;";
  notes << "). Findings agreeing: " << tally.agreeing << " of " << tally.checked << " checked."
        << tally.markdown;
  return notes.str();
}

int run_saos(const StudyOptions& options) {
  const Variant variant = variant_of(options);
  const auto cases = study_cases(options.quick);
  const SweepSpec spec = saos_sweep_spec(variant, cases);
  const auto sweep_cases = expand_sweep(spec);
  const int sweep_status = run_cases(spec);

  ResultsTable table = saos_table();
  const GatheredCases gathered = gather_rows(cases, spec, sweep_cases, variant, table);

  // The paper's qualitative findings (values.md, Tables 2-3, Figs 10, 12, 14-15, 18, 20).
  const CaseValues values(gathered.by_id);
  std::vector<Finding> findings = phase_angle_findings(values);
  const std::vector<Finding> response = response_findings(values, cases);
  const std::vector<Finding> arrows = arrow_findings(values);
  findings.insert(findings.end(), response.begin(), response.end());
  findings.insert(findings.end(), arrows.begin(), arrows.end());
  const FindingsTally tally = check_findings(findings);

  const std::string command =
      std::string("./magchain verify saos") + (options.quick ? " --quick" : "");
  table.write(options.results_directory, "SAOS of a magnetic chain (paper, section 4.2)", command,
              study_notes(variant, gathered, tally));
  std::cerr << "wrote " << options.results_directory << "/saos.{csv,md}: " << tally.agreeing
            << " of " << tally.checked << " findings agree\n";
  return sweep_status;
}

const StudyRegistration registration(
    "saos",
    "the paper's SAOS study (N = 9, chi = 0.1) with Newtonian and H0 = 0 baselines and its "
    "qualitative findings",
    run_saos);

} // namespace
} // namespace magchain::verification
