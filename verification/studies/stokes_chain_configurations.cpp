// ./magchain verify stokes-chain-configurations: the Stokes-flow sigma* of the Table 1 chain
// in the configurations a free chain takes, to tell the hydrodynamic part of the Table 1
// error from the chain's configuration. Every row holds the centres fixed
// (verification/reference/stokes_chain.h) and gives sigma* with the cylinders not turning,
// turning freely (torque-free), and, for the SPH configurations, turning at the rates SPH
// measured. In steady state a free chain's centres are at rest and the magnetic forces only
// hold them there, so the wall stress of the free chain is the Stokes stress of its
// configuration with torque-free cylinders (Re_p = 0.00625).
//   tilt rows: a straight chain of N = 8 through the channel centre, surface gaps a/18.75,
//              turned by the tilt angle from the vertical (top end towards +x, the top
//              wall's direction, as the flow tilts it);
//   sph rows:  the mean centres and rotation rates of the last 0.5 strain of the Table 1
//              quick runs (cylinders.csv of ./magchain verify table1 --quick --only
//              fe_mn0.016_a6,fe_mn0.16_a6 at commit 1344bdf), constants below;
//   fe_ rows:  the same for the current Table 1 runs of that label (table1.csv), whose
//              gaps (0.039-0.044 a) are set by the contact model at every a/dp.
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

constexpr double a = 0.00125, H = 0.025, L = 0.0125, gap = a / 18.75, eta = 1;
constexpr double sph_shear_rate = 0.8; // gdot0 of cases/table1_chain8.prm [1/s]

struct MeasuredChain {
  const char* name;
  double sph_sigma_star;                        // the run's sigma* (table1.csv)
  std::vector<std::array<double, 3>> cylinders; // x [m], y [m], Omega [1/s] at gdot0
};
// Means over gdot t in [2.5, 3] of cylinders.csv (200 samples), bottom cylinder first.
const std::vector<MeasuredChain> measured = {
    {"sph_mn0.016_a6",
     4.3008,
     {{5.5323139e-03, 3.6034895e-03, -0.54772},
      {5.7404559e-03, 6.1449195e-03, -0.02097},
      {5.9397054e-03, 8.6867083e-03, 0.00592},
      {6.1323278e-03, 1.1228651e-02, 0.00452},
      {6.3167845e-03, 1.3770268e-02, 0.00383},
      {6.5091840e-03, 1.6312231e-02, 0.00547},
      {6.7086601e-03, 1.8854008e-02, -0.01867},
      {6.9176506e-03, 2.1395372e-02, -0.55173}}},
    {"sph_mn0.16_a6",
     2.7399,
     {{1.4553449e-03, 4.9404394e-03, -0.36012},
      {2.9114052e-03, 7.0466155e-03, -0.01304},
      {4.2471654e-03, 9.2274922e-03, -0.00227},
      {5.5838040e-03, 1.1406721e-02, -0.01814},
      {6.9045451e-03, 1.3593175e-02, -0.01819},
      {8.2409944e-03, 1.5772515e-02, -0.00258},
      {9.5766938e-03, 1.7953423e-02, -0.01401},
      {1.1035191e-02, 2.0058010e-02, -0.36384}}},
    // the current Table 1 runs (rows of verification/results/table1.csv with the same
    // label; cylinders.csv of build/verification/table1/LABEL[_quick]): the configuration
    // that each run's contact, magnetic and flow solutions settled to
    {"fe_mn0.016_a18.75_implicit_contact",
     4.0055,
     {{5.59685968e-03, 3.59958687e-03, -0.35964},
      {5.81270554e-03, 6.14152659e-03, 0.06898},
      {5.98587816e-03, 8.68535559e-03, 0.01032},
      {6.16296988e-03, 1.12285999e-02, 0.01069},
      {6.33922815e-03, 1.37718049e-02, 0.01091},
      {6.51630636e-03, 1.63150497e-02, 0.01082},
      {6.68939257e-03, 1.88588841e-02, 0.06924},
      {6.90528674e-03, 2.14008224e-02, -0.36003}}},
    {"fe_mn0.016_a9_cn_monolithic_explicit_shift",
     4.0195,
     {{5.59716589e-03, 3.59936181e-03, -0.45142},
      {5.81211406e-03, 6.14136716e-03, 0.07718},
      {5.98712902e-03, 8.68504994e-03, 0.02960},
      {6.16278277e-03, 1.12283858e-02, 0.00874},
      {6.33730309e-03, 1.37716745e-02, 0.00876},
      {6.51295489e-03, 1.63150105e-02, 0.02962},
      {6.68796735e-03, 1.88586935e-02, 0.07720},
      {6.90291532e-03, 2.14006988e-02, -0.45138}}},
    {"fe_mn0.016_a6_cn_monolithic_explicit_shift",
     4.0173,
     {{5.59795252e-03, 3.59928402e-03, -0.47271},
      {5.80860977e-03, 6.14161636e-03, 0.04571},
      {5.98693392e-03, 8.68510155e-03, 0.02892},
      {6.16252277e-03, 1.12284374e-02, 0.01562},
      {6.33783227e-03, 1.37716446e-02, 0.01559},
      {6.51342226e-03, 1.63149804e-02, 0.02893},
      {6.69174615e-03, 1.88584656e-02, 0.04569},
      {6.90241001e-03, 2.14007975e-02, -0.47278}}},
    {"fe_mn0.16_a12.5_cn_monolithic_explicit_shift",
     2.6822,
     {{1.22325875e-03, 5.09273028e-03, -0.28465},
      {2.75325803e-03, 7.14682129e-03, 0.00434},
      {4.12699630e-03, 9.30372970e-03, 0.00528},
      {5.55200254e-03, 1.14264981e-02, -0.00396},
      {6.93789671e-03, 1.35722427e-02, -0.00403},
      {8.36326464e-03, 1.56947732e-02, 0.00494},
      {9.73749671e-03, 1.78513648e-02, 0.00450},
      {1.12661354e-02, 1.99064119e-02, -0.28323}}},
    {"fe_mn0.16_a12.5_implicit",
     2.7351,
     {{1.29082024e-03, 5.05312457e-03, -0.26134},
      {2.81807753e-03, 7.10957860e-03, -0.00390},
      {4.18324374e-03, 9.27227378e-03, 0.00350},
      {5.56411909e-03, 1.14238484e-02, -0.00970},
      {6.93003621e-03, 1.35825873e-02, -0.00931},
      {8.31264946e-03, 1.57330497e-02, 0.00424},
      {9.68007415e-03, 1.78942832e-02, -0.00329},
      {1.12095813e-02, 1.99487902e-02, -0.26198}}},
    {"fe_mn0.16_a9_cn_monolithic_explicit_shift",
     2.6915,
     {{1.27588518e-03, 5.06425150e-03, -0.31229},
      {2.82293637e-03, 7.10948921e-03, 0.00243},
      {4.15804013e-03, 9.28826886e-03, -0.00388},
      {5.56769009e-03, 1.14211025e-02, -0.00698},
      {6.93254894e-03, 1.35802977e-02, -0.00686},
      {8.34203263e-03, 1.57132459e-02, -0.00323},
      {9.67664284e-03, 1.78923360e-02, 0.00407},
      {1.12228581e-02, 1.99382596e-02, -0.30817}}},
    {"fe_mn0.16_a6_cn_monolithic_explicit_shift",
     2.7044,
     {{1.29130250e-03, 5.05158964e-03, -0.33981},
      {2.76401090e-03, 7.14097919e-03, -0.00368},
      {4.14439688e-03, 9.29353798e-03, 0.00523},
      {5.56125432e-03, 1.14217386e-02, -0.00811},
      {6.93218353e-03, 1.35753770e-02, -0.00840},
      {8.34852732e-03, 1.57039024e-02, 0.00490},
      {9.72780741e-03, 1.78571557e-02, -0.00701},
      {1.12013565e-02, 1.99459393e-02, -0.35761}}},
    {"fe_mn0.16_a6_cn_monolithic",
     2.7413,
     {{1.32564573e-03, 5.03373357e-03, -0.38940},
      {2.80462269e-03, 7.12124539e-03, -0.01458},
      {4.17940721e-03, 9.27779305e-03, 0.00879},
      {5.57162106e-03, 1.14221466e-02, -0.01429},
      {6.93637705e-03, 1.35801371e-02, -0.01237},
      {8.32895410e-03, 1.57242902e-02, 0.01558},
      {9.70023482e-03, 1.78829470e-02, -0.00934},
      {1.11760623e-02, 1.99726484e-02, -0.37986}}},
};

// SPH runs with the cylinders HELD in the sph_mn0.016_a6 configuration (no field; all
// turning at one prescribed rate or not at all): sigma* of summary.json, measured once
// (built at commit d09b096, whose SPH code is that of this study; one thread), not rerun by the
// study. Command:
//   ./magchain run cases/table1_chain8.prm --set "Particles/fixed=true" --set "Magnetics/Mason
//   number=inf" --set "Time/end strain=2" --set "SPH/threads=1" --set "Particles/chain
//   cylinders=0" --set "Particles/centers=<the 8 centres above>" --set "SPH/viscous
//   step=explicit" --set "SPH/transport shift time=step"
//   [--set "Particles/angular velocity=-0.55 1/s"]
struct HeldRun {
  const char* name;
  double omega; // [1/s] at gdot0, every cylinder
  double sph_sigma_star;
};
const std::vector<HeldRun> held_runs = {
    {"sph_mn0.016_a6 held still", 0.0, 4.09457},
    {"sph_mn0.016_a6 held turning at -0.55 1/s", -0.55, 4.01348}};

// SPH runs of the vertical chain (gaps a/18.75) with the centres HELD and the cylinders
// turning freely (Particles/hold centers = true, no field): the torque-free flow of the
// Stokes rows, measured once (built at the commit that added Particles/hold centers, one
// thread), not rerun by the study; rates = means over the last 0.5 of gdot t = 2 of
// cylinders.csv [1/s at gdot0], bottom cylinder first. Command:
//   ./magchain run cases/table1_chain8.prm --set "Particles/hold centers=true" --set
//   "Magnetics/Mason number=inf" --set "Time/end strain=2" --set "SPH/threads=1" --set
//   "SPH/viscous step=explicit" --set "SPH/body coupling=partitioned" --set "SPH/transport
//   shift time=step"
struct TorqueFreeRun {
  const char* name;
  double sph_sigma_star;
  std::vector<double> rates;
};
const std::vector<TorqueFreeRun> torque_free_runs = {
    {"vertical a/18.75 centres held turning freely (sph a/dp=6)",
     4.12752,
     {-0.48683, 0.05007, 0.03489, 0.01140, 0.01140, 0.03489, 0.05007, -0.48683}},
};

std::string rates_list(const std::vector<double>& rates) {
  std::ostringstream s; // Omega_i / (-gdot/2), gdot = 1
  for (std::size_t i = 0; i < rates.size(); ++i)
    s << (i ? ";" : "") << ResultsTable::number(rates[i] / -0.5, 4);
  return s.str();
}

int run_stokes_chain_configurations(const StudyOptions& options) {
  // Q2, one refinement: within 2e-5 of the converged sigma* for the vertical chain
  // (verify stokes-chain: 4.206367 against 4.2062832).
  reference::StokesChainOptions solver_options;
  solver_options.stokes.degree = 2;
  solver_options.stokes.refinements = options.quick ? 0 : 1;
  const std::vector<double> tilts =
      options.quick ? std::vector<double>{0, 10} : std::vector<double>{0, 2.5, 5, 10, 20, 30};

  ResultsTable table("stokes-chain-configurations",
                     {"configuration", "tilt_deg", "dofs", "sigma_star_fixed",
                      "sigma_star_torque_free", "sigma_star_sph_rates", "sph_sigma_star",
                      "torque_free_rates_over_minus_half_gdot", "sph_rates_over_minus_half_gdot",
                      "wall_time_s", "quick"});
  const std::string command = std::string("./magchain verify stokes-chain-configurations") +
                              (options.quick ? " --quick" : "");
  const std::string notes =
      "Table 1 geometry (H = 25 mm, L = 12.5 mm, a = 1.25 mm, N = 8), Stokes flow, centres "
      "held fixed, deal.II Taylor-Hood Q2/Q1 on the fitted gmsh mesh with " +
      std::to_string(solver_options.stokes.refinements) +
      " global refinement(s) (verification/reference/stokes_chain.h; the vertical chain is "
      "within 2e-5 of its converged sigma*, verify stokes-chain). tilt rows: straight chain, "
      "surface gaps a/18.75, through the channel centre, tilted from the vertical with its "
      "top end towards +x. sph rows: the mean centres and rates of the last 0.5 strain of the "
      "Table 1 quick runs (./magchain verify table1 --quick --only fe_mn0.016_a6,fe_mn0.16_a6; "
      "constants in verification/studies/stokes_chain_configurations.cpp); "
      "fe_ rows: the same for the Table 1 runs of that label whose rows are in "
      "verification/results/table1.csv (mean centres and rates over the last 0.5 strain of "
      "their cylinders.csv), tilt_deg = that of the least-squares line. sigma_star_fixed: "
      "cylinders not turning; "
      "sigma_star_torque_free: turning freely (the steady free chain's value for that "
      "configuration); sigma_star_sph_rates: turning at SPH's measured rates (scaled to "
      "gdot = 1); sph_sigma_star: the SPH run's own sigma*. held rows: SPH runs with the "
      "cylinders held in the sph_mn0.016_a6 configuration, no field, not turning or all "
      "turning at -0.55 1/s (the free chain's end cylinders), 'SPH rates' = those rates "
      "(commands in the source). centres-held row: SPH with the vertical chain's centres "
      "held and the cylinders turning freely (Particles/hold centers = true, no field; "
      "command in the source), to compare with sigma_star_torque_free. Rates as "
      "Omega_i / (-gdot/2), bottom cylinder first.";

  auto solve = [&](const std::string& name, const std::vector<std::array<double, 2>>& centers,
                   const std::vector<double>& sph_rates, double sph_sigma) {
    reference::ChainChannel channel;
    channel.radius = a;
    channel.height = H;
    channel.length = L;
    channel.viscosity = eta;
    channel.centers = centers;
    channel.prescribed_rotation_rates = sph_rates;
    const auto r = reference::solve_channel_chain(channel, solver_options);
    const bool with_sph = !sph_rates.empty();
    table.add_row({name, ResultsTable::number(reference::chain_tilt_deg(centers), 4),
                   std::to_string(r.dofs), ResultsTable::number(r.fixed.sigma_star.volume, 7),
                   ResultsTable::number(r.torque_free.sigma_star.volume, 7),
                   with_sph ? ResultsTable::number(r.prescribed.sigma_star.volume, 7) : "nan",
                   with_sph ? ResultsTable::number(sph_sigma, 5) : "nan",
                   rates_list(r.torque_free.rotation_rates),
                   with_sph ? rates_list(sph_rates) : "nan", ResultsTable::number(r.wall_time_s, 3),
                   options.quick ? "1" : "0"});
    std::cerr << "stokes-chain-configurations: " << name << ": sigma* fixed "
              << r.fixed.sigma_star.volume << ", torque-free " << r.torque_free.sigma_star.volume
              << (with_sph ? ", SPH rates " + std::to_string(r.prescribed.sigma_star.volume) : "")
              << ", " << r.wall_time_s << " s\n";
    table.write(options.results_directory,
                "Stokes sigma* of the Table 1 chain in the configurations of a free chain", command,
                notes);
  };
  for (const auto& m : measured) {
    std::vector<std::array<double, 2>> centers;
    std::vector<double> rates;
    for (const auto& c : m.cylinders) {
      centers.push_back({{c[0], c[1]}});
      rates.push_back(c[2] / sph_shear_rate);
    }
    solve(m.name, centers, rates, m.sph_sigma_star);
  }
  for (const auto& held : held_runs) {
    std::vector<std::array<double, 2>> centers;
    for (const auto& c : measured.front().cylinders)
      centers.push_back({{c[0], c[1]}});
    solve(held.name, centers, std::vector<double>(centers.size(), held.omega / sph_shear_rate),
          held.sph_sigma_star);
  }
  for (const auto& run : torque_free_runs) {
    std::vector<double> rates;
    for (double omega : run.rates)
      rates.push_back(omega / sph_shear_rate);
    solve(run.name, reference::vertical_chain_centers(8, a, gap, L, H, 0), rates,
          run.sph_sigma_star);
  }
  for (const double tilt : tilts)
    solve("straight tilt " + ResultsTable::number(tilt) + " deg",
          reference::vertical_chain_centers(8, a, gap, L, H, tilt * M_PI / 180), {}, 0);
  std::cerr << "wrote " << options.results_directory << "/stokes-chain-configurations.{csv,md}\n";
  return 0;
}

const StudyRegistration registration(
    "stokes-chain-configurations",
    "Stokes sigma* of the Table 1 chain in free-chain configurations (tilted straight chains, "
    "SPH's steady positions and rotation rates), centres held",
    run_stokes_chain_configurations);

} // namespace
} // namespace magchain::verification
