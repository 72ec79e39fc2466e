// `magchain verify sph-vs-fe [--quick]`: the SPH magnetic forces (sph/magnetostatics.h, the
// paper's method, through src/magnetics/sph_magnetic_solver.h) against the FE forces of the same
// domain (src/magnetics/fe_magnetic_solver.h, fine Q3: cylinder mesh size a/10, 6 cells per gap).
//   chain9 : the paper's N = 9 chain (cases/forces_chain9.prm: L = 10 mm, H = 25 mm, gap dp
//            at a/dp = 18.75, i.e. a fixed gap of a/18.75 at every SPH resolution);
//   chainN gap g [tilt 20]: straight chains of N = 8 (L = 12.5 mm) and 9 (L = 10 mm) through
//            the channel centre at surface gaps a/18.75 and a/4, vertical or turned 20 deg
//            from the vertical (H = 25 mm; 30 mm for N = 9 at a/4, which spans 25 mm);
//   pair gap a : two cylinders along H0 at gap a (centre distance 3 a), centred in that channel;
//   free-space pairs in a box: two cylinders at gap a, a/4 or a/18.75, line of centres
//            parallel or perpendicular to H0, centred in a square channel cell of side
//            B = 20 a (periodic in x, phi = 0 and H0 B on the walls y = 0, B), against the FE
//            of the same box and against the free-space multipole reference
//            (verification/reference/multipole.h). The box truncation (periodic images and
//            wall images, whose dipole fields fall like (a/R)^2) is measured by the FE alone
//            in boxes of 10 a, 20 a and 40 a and in free space (disc of 200 a, dipole Robin
//            condition): table sph-vs-fe-fe, test "box truncation".
// chi in {0.1, 1, 10, 100, 1000}; a/dp in {6, 9, 12.5, 18.75} and 25 (chi <= 10) in the
// channel, {6, 9, 12.5, 18.75, 25} in the box, and the pairs at gap a at chi 1 and 100 in a box
// of 40 a at a/dp {6, 9, 12.5} (full); --quick: a subset (below).
// Every SPH row is solved with both formulations (Magnetics/SPH formulation = paper, the
// paper's (M1-M5), and interface, (M6-M8), sph/magnetostatics.h). Table sph-vs-fe-chains: the
// chain rows at a/dp = 12.5, 18.75, 25 side by side with the observed order of convergence.
// An SPH solve whose CG does not converge gives a row that says so ("SPH failed: ...").
// Relative error: max_i |F_i - F_i^ref| / max_i |F_i^ref| over the cylinders; the quantity
// column names the larger force component of the cylinder with the largest reference force.
// Table sph-vs-fe-fe also holds FE at coarser levels (Q1-Q3, mesh a/2.5 .. a/10) against the
// fine FE of the same domain with their wall times: the FE side of the speed-error plot.
#include "src/input/scene.h"
#include "src/magnetics/fe_magnetic_solver.h"
#include "src/magnetics/sph_magnetic_solver.h"
#include "verification/reference/multipole.h"
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace magchain;
using namespace magchain::verification;
using Centers = std::vector<std::array<double, 2>>;

const std::string case_file = "cases/forces_chain9.prm";
constexpr double a = 0.00125, channel_length = 0.01, channel_height = 0.025;
constexpr double box_side_over_a = 20; // the box of the SPH free-space rows

std::string number(double value, int precision = 12) {
  return ResultsTable::number(value, precision);
}

struct Configuration {
  std::string name;                   // e.g. "pair gap a/4 perpendicular"
  std::string domain;                 // "channel 8a x 20a", "box 20a", "free space"
  std::vector<std::string> overrides; // domain and centres on top of case_file
  Centers centers;                    // free-space pairs: for the multipole (origin-free)
  bool free_space_pair = false;
};

std::string centers_text(const Centers& c) {
  std::string text;
  for (const auto& x : c)
    text += (text.empty() ? "" : "; ") + number(x[0]) + "," + number(x[1]);
  return text;
}

// Two cylinders at surface gap `gap` about (cx, cy), line of centres along H0 (e_y, parallel)
// or across it (e_x, perpendicular).
Centers pair_centers(double gap, bool parallel, double cx, double cy) {
  const double d = a + 0.5 * gap;
  return parallel ? Centers{{{cx, cy - d}}, {{cx, cy + d}}}
                  : Centers{{{cx - d, cy}}, {{cx + d, cy}}};
}

std::string gap_name(double gap_over_a) {
  return gap_over_a == 1 ? "a" : gap_over_a == 0.25 ? "a/4" : "a/" + number(1 / gap_over_a, 4);
}

Configuration free_pair(double gap_over_a, bool parallel, double box_over_a) {
  Configuration c;
  c.name = "pair gap " + gap_name(gap_over_a) + (parallel ? " parallel" : " perpendicular");
  c.free_space_pair = true;
  c.centers = pair_centers(gap_over_a * a, parallel, 0, 0);
  if (box_over_a > 0) {
    const double side = box_over_a * a;
    c.domain = "box " + number(box_over_a, 4) + "a";
    c.overrides = {"Domain/type=channel", "Domain/length=" + number(side),
                   "Domain/height=" + number(side),
                   "Particles/centers=" + centers_text(pair_centers(gap_over_a * a, parallel,
                                                                    0.5 * side, 0.5 * side))};
  } else {
    c.domain = "free space";
    c.overrides = {"Domain/type=free space", "Particles/centers=" + centers_text(c.centers)};
  }
  return c;
}

// A straight chain of n cylinders at surface gap g a through the channel centre, turned by
// `tilt_deg` from the vertical.
Configuration chain(unsigned int n, double gap_over_a, double tilt_deg) {
  const double length = n == 9 ? channel_length : 1.25 * channel_length;
  const double height = n == 9 && gap_over_a > 0.1 ? 1.2 * channel_height : channel_height;
  Configuration c;
  c.name = "chain" + std::to_string(n) + " gap " + gap_name(gap_over_a) +
           (tilt_deg != 0 ? " tilt " + number(tilt_deg, 3) : "");
  c.domain = "channel " + number(length / a, 3) + "a x " + number(height / a, 3) + "a";
  c.overrides = {"Domain/length=" + number(length), "Domain/height=" + number(height),
                 "Particles/centers=" +
                     centers_text(reference::vertical_chain_centers(
                         n, a, gap_over_a * a, length, height, tilt_deg * M_PI / 180))};
  return c;
}

std::vector<std::string> fe_settings(int degree, double mesh_size_over_a, double gap_cells) {
  return {"Magnetics/FE/degree=" + std::to_string(degree),
          "Magnetics/FE/cylinder mesh size=" + number(mesh_size_over_a, 6),
          "Magnetics/FE/gap cells=" + number(gap_cells, 6)};
}
const std::vector<std::string> fe_reference_settings = fe_settings(3, 0.1, 6);

std::vector<std::string> with_chi(std::vector<std::string> overrides, double chi) {
  overrides.push_back("Particles/susceptibility=" + number(chi, 6));
  return overrides;
}

std::vector<std::string> joined(std::vector<std::string> a_list,
                                const std::vector<std::string>& b) {
  a_list.insert(a_list.end(), b.begin(), b.end());
  return a_list;
}

MagneticForceReport fe_solve(const std::vector<std::string>& overrides) {
  const Scene scene = read_scene(case_file, overrides);
  FEMagneticSolver fe(scene);
  return fe.compute(scene.particles.centers);
}

std::vector<sph::Load> multipole_loads(const Configuration& c, double chi) {
  const Scene scene = read_scene(case_file, c.overrides);
  std::vector<reference::MultipoleCylinder> cylinders;
  for (const auto& x : c.centers)
    cylinders.push_back({x[0], x[1], chi});
  std::vector<sph::Load> loads;
  for (const auto& l : reference::free_space_loads(cylinders, a, scene.magnetics.applied_field,
                                                   scene.magnetics.vacuum_permeability))
    loads.push_back({l.force_x, l.force_y, l.torque_z});
  return loads;
}

// max_i |F_i - R_i| / max_i |R_i| (vector norms of the forces)
double relative_force_error(const std::vector<sph::Load>& f, const std::vector<sph::Load>& r) {
  double error = 0, scale = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    error = std::max(error, std::hypot(f[i].force_x - r[i].force_x, f[i].force_y - r[i].force_y));
    scale = std::max(scale, std::hypot(r[i].force_x, r[i].force_y));
  }
  return error / scale;
}

// The larger component of the cylinder with the largest reference force: its name and value.
struct Quantity {
  std::size_t cylinder = 0;
  bool x_component = false;
  std::string name() const {
    return std::string(x_component ? "Fx" : "Fy") + " of cylinder " + std::to_string(cylinder + 1) +
           " [N/m]";
  }
  double of(const std::vector<sph::Load>& loads) const {
    return x_component ? loads[cylinder].force_x : loads[cylinder].force_y;
  }
};
Quantity largest_component(const std::vector<sph::Load>& r) {
  Quantity q;
  double scale = -1;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::hypot(r[i].force_x, r[i].force_y) > scale * (1 + 1e-9)) {
      scale = std::hypot(r[i].force_x, r[i].force_y);
      q.cylinder = i;
    }
  q.x_component = std::abs(r[q.cylinder].force_x) > std::abs(r[q.cylinder].force_y);
  return q;
}

const char* sph_notes =
    "formulation paper (the paper's, M1-M5 of sph/magnetostatics.h): Morris/Cleary-Monaghan "
    "Laplacian with harmonic-mean permeability, CG (diagonal, rel. "
    "tol. 1e-10), renormalised gradient; Maxwell stress on a circle of radius a + min(2 kernel "
    "supports, half the gap) from a linear MLS fit of the fluid-particle field where half the "
    "gap exceeds one kernel support, else on the surface r = a from the MLS fit of the "
    "cylinder's own particle field and the interface conditions (sph/magnetostatics.h, M3-M5; "
    "force_method: sph-ring, sph-surface, or sph-ring+surface when the cylinders differ). "
    "formulation interface (M6-M8, force_method sph-interface): the same Laplacian with the "
    "pair permeability the series mean of mu along the pair's segment through the exact "
    "circles r = a, and for the pairs that cross a circle the consistent flux of M8 (the "
    "potential of each side continued across r = a from the fits, by defect correction with "
    "Anderson mixing to a relative change of 1e-8); forces from a least-squares harmonic fit "
    "(a/dp modes) of each cylinder's interior potential, H on r = a from the interface "
    "conditions with the exact normal, Maxwell stress on r = a; "
    "Wendland C2, h = 1.3 dp. Reference (reference, relative_error): deal.II FE of the same "
    "domain, Q3, cylinder mesh size a/10, 6 cells per gap, volume force formula. Relative "
    "error: max_i |F_i - F_i^ref| / max_i |F_i^ref|. Domains: channel 8a x 20a (L = 10 mm, "
    "H = 25 mm); box 20a: a square cell of side 20 a = 25 mm, periodic in x, phi = 0 and H0 B "
    "on the walls, the pair at its centre (free-space cases); box 40a: the same, side 40 a. "
    "multipole: the free-space "
    "Rayleigh multipole force (verification/reference/multipole.h); error_vs_multipole: SPH "
    "against it (SPH error plus box truncation); fe_error_vs_multipole: the Q3 FE of the box "
    "against it (the box truncation; the FE error itself, free space against the multipole, is "
    "4e-8 to 1.2e-5 at chi >= 1 and 4e-6 to 8e-5 at chi = 0.1: table sph-vs-fe-fe). In the chain "
    "the gap is a/18.75 at every a/dp (dp/3 at a/dp = 6: no fluid particle in it). "
    "H0 = 1000 A/m, a = 1.25 mm. Wall times on a shared 2-core machine (SPH: lattice + "
    "assembly + CG + forces; FE: mesh + solve + forces). Plots: ./magchain plot error-chi and "
    "./magchain plot speed-error (verification/results/sph-vs-fe-*.png).";

const char* fe_notes =
    "deal.II FE forces (volume formula) of the domains of verify sph-vs-fe. box truncation: "
    "the fine Q3 FE (cylinder mesh size a/10, 6 cells per gap) of a free-space pair in square "
    "boxes of side 10a, 20a, 40a (periodic in x, phi = 0 and H0 B on the walls, pair at the "
    "centre) and in free space (disc of radius 200 a, dipole Robin condition) against the "
    "Rayleigh multipole reference: the box rows measure the truncation of the SPH box, the "
    "free-space row the FE error itself. cost: FE at coarser levels (degree, cylinder mesh "
    "size in radii, 3 cells per gap) against the fine Q3 FE of the same domain, with the wall "
    "time of a solve on a fresh mesh (mesh + solve + forces; shared 2-core machine): the FE "
    "side of ./magchain plot speed-error.";

// The chain rows side by side: errors at a/dp = 12.5, 18.75, 25 and the observed order
// p = ln(e_12.5 / e_25) / ln 2.
void write_chain_table(
    const std::map<std::tuple<std::string, double, std::string>, std::map<double, double>>& errors,
    const std::string& directory, const std::string& command, const std::string& quick_flag) {
  ResultsTable table("sph-vs-fe-chains",
                     {"configuration", "chi", "formulation", "error_a12.5", "error_a18.75",
                      "error_a25", "order_12.5_to_25", "within_5_percent_at_a18.75", "quick"});
  for (const auto& [key, by_resolution] : errors) {
    const auto& [name, chi, formulation] = key;
    auto at = [&](double resolution) {
      const auto found = by_resolution.find(resolution);
      return found == by_resolution.end() ? std::string("-") : number(found->second, 3);
    };
    std::string order = "-", within = "-";
    if (by_resolution.count(12.5) && by_resolution.count(25))
      order = number(std::log(by_resolution.at(12.5) / by_resolution.at(25)) / std::log(2.0), 2);
    if (by_resolution.count(18.75))
      within = by_resolution.at(18.75) <= 0.05 ? "yes" : "no";
    table.add_row({name, number(chi, 3), formulation, at(12.5), at(18.75), at(25), order, within,
                   quick_flag});
  }
  table.write(directory,
              "SPH chain forces against fine FE: the formulations side by side, by resolution",
              command,
              "Rows of sph-vs-fe for the chains (chain9: the paper's N = 9 chain at gap a/18.75; "
              "chainN gap g [tilt 20]: N = 8, 9, gaps a/18.75 and a/4, vertical or turned 20 deg). "
              "error_aR: max_i |F_i - F_i^FE| / max_i |F_i^FE| at a/dp = R against the Q3 FE; "
              "order: ln(error_a12.5 / error_a25) / ln 2. Target (issue 29): at most 0.05 at "
              "a/dp = 18.75 for chi = 0.1 and 1, falling with a/dp.");
}

} // namespace

namespace {

int run_study(const StudyOptions& options) {
  if (!std::filesystem::exists(case_file))
    throw InputError("sph-vs-fe: run from the repository root (needs " + case_file + ")");
  const bool quick = options.quick;
  const std::string quick_flag = quick ? "1" : "0";
  const std::string command =
      std::string("./magchain verify sph-vs-fe") + (quick ? " --quick" : "");
  const std::vector<double> all_chi = {0.1, 1.0, 10.0, 100.0, 1000.0};

  // ---- configurations of the SPH rows ----
  struct SPHCase {
    Configuration configuration;
    std::vector<double> chis;
    std::vector<double> resolutions;         // a/dp
    std::vector<double> low_chi_resolutions; // extra a/dp at chi <= 10 (full: 25)
  };
  std::vector<SPHCase> cases;
  const std::string pair_centers_channel =
      centers_text(pair_centers(a, true, 0.5 * channel_length, 0.5 * channel_height));
  const std::vector<double> channel_resolutions =
      quick ? std::vector<double>{6, 9, 12.5} : std::vector<double>{6, 9, 12.5, 18.75};
  const std::vector<double> channel_extra = quick ? std::vector<double>{} : std::vector<double>{25};
  cases.push_back(
      {{"chain9", "channel 8a x 20a", {}, {}, false}, all_chi, channel_resolutions, channel_extra});
  cases.push_back(
      {{"pair gap a", "channel 8a x 20a", {"Particles/centers=" + pair_centers_channel}, {}, false},
       all_chi,
       channel_resolutions,
       channel_extra});
  // chains of N = 8 and 9, straight and tilted, gaps a/18.75 and a/4 (the chain9 row above is
  // the vertical N = 9 at a/18.75)
  const std::size_t first_chain = cases.size();
  for (const unsigned int n : {9u, 8u})
    for (const double gap : {1 / 18.75, 0.25})
      for (const double tilt : {0.0, 20.0}) {
        if (n == 9 && gap < 0.1 && tilt == 0)
          continue;
        if (quick && !(n == 9 && gap < 0.1))
          continue;
        cases.push_back({chain(n, gap, tilt), quick ? std::vector<double>{0.1, 1} : all_chi,
                         quick ? std::vector<double>{12.5} : std::vector<double>{12.5, 18.75},
                         quick ? std::vector<double>{} : std::vector<double>{25}});
      }
  const std::size_t end_chain = cases.size();
  const std::vector<double> box_gaps =
      quick ? std::vector<double>{1, 0.25} : std::vector<double>{1, 0.25, 1 / 18.75};
  const std::vector<double> box_chi = quick ? std::vector<double>{1, 100} : all_chi;
  const std::vector<double> box_resolutions =
      quick ? std::vector<double>{6, 12.5} : std::vector<double>{6, 9, 12.5, 18.75, 25};
  for (const bool parallel : {true, false})
    for (const double gap : box_gaps)
      cases.push_back({free_pair(gap, parallel, box_side_over_a), box_chi, box_resolutions, {}});
  // A box of 40 a (truncation about 4 times smaller) at the coarser resolutions: SPH against
  // the multipole with less of the box in it (253k particles at a/dp = 12.5).
  if (!quick)
    for (const bool parallel : {true, false})
      cases.push_back({free_pair(1, parallel, 2 * box_side_over_a), {1, 100}, {6, 9, 12.5}, {}});

  // ---- FE table: box truncation and cost; fills the cache of fine FE references ----
  ResultsTable fe_table("sph-vs-fe-fe",
                        {"test", "configuration", "domain", "chi", "degree", "mesh_size_over_a",
                         "gap_cells", "quantity", "computed", "reference", "reference_kind",
                         "relative_error", "wall_time_s", "quick"});
  std::map<std::string, MagneticForceReport> fine_fe; // key: domain | name | chi
  auto key = [](const Configuration& c, double chi) {
    return c.domain + " | " + c.name + " | " + number(chi, 6);
  };
  auto fine_reference = [&](const Configuration& c, double chi) -> const MagneticForceReport& {
    const std::string k = key(c, chi);
    if (!fine_fe.count(k))
      fine_fe[k] = fe_solve(joined(with_chi(c.overrides, chi), fe_reference_settings));
    return fine_fe[k];
  };
  auto write_fe_table = [&] {
    fe_table.write(options.results_directory,
                   "FE in the SPH comparison's domains: box truncation, cost against error",
                   command, fe_notes);
  };

  // box truncation: FE in boxes of 10a, 20a, 40a and in free space against the multipole
  const std::vector<double> truncation_boxes = {10, 20, 40, 0};
  for (const bool parallel : {true, false})
    for (const double gap : box_gaps)
      for (const double chi : box_chi) {
        if (quick && (gap != 1 || chi != 1))
          continue;
        const std::vector<sph::Load> reference = multipole_loads(free_pair(gap, parallel, 0), chi);
        const Quantity q = largest_component(reference);
        for (const double box : truncation_boxes) {
          const Configuration c = free_pair(gap, parallel, box);
          const MagneticForceReport& fe = fine_reference(c, chi);
          const double error = relative_force_error(fe.loads, reference);
          fe_table.add_row({"box truncation", c.name, c.domain, number(chi, 3), "3", "0.1", "6",
                            q.name(), number(q.of(fe.loads), 8), number(q.of(reference), 8),
                            "multipole", number(error, 3), number(fe.wall_time_s, 3), quick_flag});
          std::cerr << "sph-vs-fe: FE " << c.name << " in " << c.domain << ", chi " << chi
                    << ": against the multipole " << error << "\n";
          write_fe_table();
        }
      }

  // cost: FE levels against the fine FE of the same domain
  struct Level {
    int degree;
    double mesh_size_over_a;
  };
  const std::vector<Level> levels =
      quick ? std::vector<Level>{{1, 0.4}, {2, 0.4}, {2, 0.2}, {3, 0.2}}
            : std::vector<Level>{{1, 0.4}, {1, 0.2}, {1, 0.1}, {2, 0.4},
                                 {2, 0.2}, {2, 0.1}, {3, 0.4}, {3, 0.2}};
  std::vector<Configuration> cost_configurations = {cases[end_chain].configuration};
  if (!quick)
    cost_configurations = {cases[0].configuration, cases[1].configuration,
                           cases[end_chain].configuration, cases[end_chain + 1].configuration};
  for (const auto& c : cost_configurations)
    for (const double chi : quick ? std::vector<double>{1} : std::vector<double>{1, 100}) {
      const MagneticForceReport& reference = fine_reference(c, chi);
      const Quantity q = largest_component(reference.loads);
      for (const Level& level : levels) {
        const MagneticForceReport r = fe_solve(joined(
            with_chi(c.overrides, chi), fe_settings(level.degree, level.mesh_size_over_a, 3)));
        const double error = relative_force_error(r.loads, reference.loads);
        fe_table.add_row({"cost", c.name, c.domain, number(chi, 3), std::to_string(level.degree),
                          number(level.mesh_size_over_a, 3), "3", q.name(),
                          number(q.of(r.loads), 8), number(q.of(reference.loads), 8), "FE Q3 a/10",
                          number(error, 3), number(r.wall_time_s, 3), quick_flag});
        std::cerr << "sph-vs-fe: FE Q" << level.degree << " h " << level.mesh_size_over_a << " a, "
                  << c.name << " in " << c.domain << ", chi " << chi << ": relative error " << error
                  << ", " << r.wall_time_s << " s\n";
        write_fe_table();
      }
    }

  // ---- SPH rows ----
  ResultsTable table("sph-vs-fe",
                     {"configuration", "domain", "chi", "a_over_dp", "formulation", "particles",
                      "cg_iterations", "force_method", "quantity", "computed", "reference",
                      "relative_error", "multipole", "error_vs_multipole", "fe_error_vs_multipole",
                      "wall_time_s", "fe_reference", "fe_wall_time_s", "quick"});
  // chain rows: (configuration, chi, formulation) -> a/dp -> relative error
  std::map<std::tuple<std::string, double, std::string>, std::map<double, double>> chain_errors;
  for (const auto& sph_case : cases) {
    const Configuration& c = sph_case.configuration;
    for (const double chi : sph_case.chis) {
      const MagneticForceReport& reference = fine_reference(c, chi);
      const Quantity q = largest_component(reference.loads);
      std::vector<sph::Load> multipole;
      std::string multipole_value = "-", fe_vs_multipole = "-";
      if (c.free_space_pair) {
        multipole = multipole_loads(c, chi);
        multipole_value = number(q.of(multipole), 8);
        fe_vs_multipole = number(relative_force_error(reference.loads, multipole), 3);
      }
      std::vector<double> resolutions = sph_case.resolutions;
      if (chi <= 10)
        resolutions.insert(resolutions.end(), sph_case.low_chi_resolutions.begin(),
                           sph_case.low_chi_resolutions.end());
      for (const double resolution : resolutions)
        for (const std::string formulation : {"paper", "interface"}) {
          std::vector<std::string> sph_overrides = with_chi(c.overrides, chi);
          sph_overrides.push_back("SPH/particles per radius=" + number(resolution, 6));
          sph_overrides.push_back("Magnetics/SPH formulation=" + formulation);
          const Scene scene = read_scene(case_file, sph_overrides);
          SPHMagneticSolver sph(scene);
          sph.set_report(false);
          std::vector<std::string> row = {c.name, c.domain, number(chi, 3), number(resolution, 4),
                                          formulation};
          try {
            const MagneticForceReport r = sph.compute(scene.particles.centers);
            const double error = relative_force_error(r.loads, reference.loads);
            const std::string vs_multipole =
                c.free_space_pair ? number(relative_force_error(r.loads, multipole), 3) : "-";
            row.insert(row.end(), {std::to_string(sph.last_field().x.size()),
                                   std::to_string(sph.last_iterations()), r.method, q.name(),
                                   number(q.of(r.loads), 8), number(q.of(reference.loads), 8),
                                   number(error, 3), multipole_value, vs_multipole, fe_vs_multipole,
                                   number(r.wall_time_s, 3)});
            if (&sph_case - cases.data() >= static_cast<std::ptrdiff_t>(first_chain) &&
                &sph_case - cases.data() < static_cast<std::ptrdiff_t>(end_chain))
              chain_errors[{c.name, chi, formulation}][resolution] = error;
            if (c.name == "chain9")
              chain_errors[{c.name, chi, formulation}][resolution] = error;
            std::cerr << "sph-vs-fe: " << c.name << " (" << c.domain << ") chi " << chi << " a/dp "
                      << resolution << " " << formulation << ": relative error " << error
                      << " (against the multipole " << vs_multipole << "), SPH " << r.wall_time_s
                      << " s, FE " << reference.wall_time_s << " s\n";
          } catch (const std::runtime_error& e) { // e.g. CG did not converge
            std::cerr << "sph-vs-fe: " << c.name << " chi " << chi << " a/dp " << resolution
                      << ": SPH failed: " << e.what() << "\n";
            row.insert(row.end(), {"", "", "", q.name(), std::string("SPH failed: ") + e.what(),
                                   number(q.of(reference.loads), 8), "", multipole_value, "",
                                   fe_vs_multipole, ""});
          }
          row.insert(row.end(), {"Q3", number(reference.wall_time_s, 3), quick_flag});
          table.add_row(row);
          table.write(options.results_directory,
                      "SPH magnetic forces against fine FE (N = 9 chain, pairs in the channel and "
                      "free-space pairs in a box)",
                      command, sph_notes);
        }
    }
  }
  write_chain_table(chain_errors, options.results_directory, command, quick_flag);
  return 0;
}

const StudyRegistration
    registration("sph-vs-fe",
                 "SPH magnetic forces (paper's and interface formulations) against fine FE and the "
                 "multipole: chains of 8 and 9, pairs",
                 run_study);

} // namespace
