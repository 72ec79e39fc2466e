#include "src/input/scene.h"
#include "sph/periodic.h"

#include "src/input/parameter_text.h"
#include "src/input/resources.h"
#include "src/input/setting_conflicts.h"
#include "src/input/units.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace magchain {

using dealii::ParameterHandler;
using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

namespace {

// deal.II exception texts span many lines; keep the "Additional information" part
// on one line.
std::string one_line(const std::string& text) {
  std::string message = text;
  const auto info = message.find("Additional information:");
  if (info != std::string::npos)
    message = message.substr(info + std::string("Additional information:").size());
  const auto stacktrace = message.find("Stacktrace:");
  if (stacktrace != std::string::npos)
    message = message.substr(0, stacktrace);
  std::string collapsed;
  bool space = false;
  for (char c : message) {
    if (c == '\n' || c == '\t' || c == ' ' || c == '-') {
      if (c == '-' && !space && !collapsed.empty()) {
        collapsed += c;
        continue;
      }
      space = true;
      continue;
    }
    if (space && !collapsed.empty())
      collapsed += ' ';
    space = false;
    collapsed += c;
  }
  while (!collapsed.empty() && collapsed.back() == '-')
    collapsed.pop_back();
  return collapsed;
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos)
    return "";
  const auto end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

// Reads a quantity of the current subsection; `path` names it in errors.
double quantity(ParameterHandler& prm, const std::string& section, const std::string& name,
                Dimension dimension) {
  return parse_quantity(prm.get(name), dimension, section + "/" + name);
}

// A length given either in particle spacings (a plain number) or with a length unit;
// returns {value, true if in spacings}.
std::pair<double, bool> spacings_or_length(ParameterHandler& prm, const std::string& section,
                                           const std::string& name) {
  const std::string text = prm.get(name);
  try {
    return {parse_quantity(text, Dimension::dimensionless, section + "/" + name), true};
  } catch (const InputError&) {
    return {parse_quantity(text, Dimension::length, section + "/" + name), false};
  }
}

// "a S b; a S b; ..." (S: the separator) as {a, b} pairs of quantities of `dimension`.
std::vector<std::array<double, 2>> parse_pairs(const std::string& text, char separator,
                                               Dimension dimension, const std::string& parameter,
                                               const std::string& pair_form) {
  std::vector<std::array<double, 2>> pairs;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ';')) {
    item = trim(item);
    if (item.empty())
      continue;
    const auto split = item.find(separator);
    if (split == std::string::npos)
      throw InputError(parameter + ": '" + item + "' is not a pair '" + pair_form + "'");
    pairs.push_back({parse_quantity(item.substr(0, split), dimension, parameter),
                     parse_quantity(item.substr(split + 1), dimension, parameter)});
  }
  return pairs;
}

std::vector<std::array<double, 2>> parse_centers(const std::string& text) {
  return parse_pairs(text, ',', Dimension::length, "Particles/centers", "x, y");
}

std::vector<double> parse_list(const std::string& text, const std::string& parameter) {
  std::vector<double> values;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    item = trim(item);
    if (!item.empty())
      values.push_back(parse_quantity(item, Dimension::dimensionless, parameter));
  }
  return values;
}

void apply_override(ParameterHandler& prm, const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos)
    throw InputError("--set '" + assignment + "': expected \"Section/param=value\"");
  const std::string path = trim(assignment.substr(0, equals));
  const std::string value = trim(assignment.substr(equals + 1));
  std::vector<std::string> sections;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/'))
    sections.push_back(trim(part));
  if (sections.size() < 2)
    throw InputError("--set '" + assignment +
                     "': the parameter needs its section, e.g. Fluid/viscosity");
  const std::string name = sections.back();
  sections.pop_back();
  // enter_subsection() creates missing sections silently, so check names first.
  for (const auto& s : sections)
    prm.enter_subsection(s);
  try {
    prm.get(name);
  } catch (...) {
    for (std::size_t i = 0; i < sections.size(); ++i)
      prm.leave_subsection();
    throw InputError("--set: unknown parameter '" + path + "'");
  }
  try {
    prm.set(name, value);
  } catch (const std::exception& e) {
    for (std::size_t i = 0; i < sections.size(); ++i)
      prm.leave_subsection();
    throw InputError("--set: invalid value '" + value + "' for " + path + " (" +
                     one_line(e.what()) + ")");
  }
  for (std::size_t i = 0; i < sections.size(); ++i)
    prm.leave_subsection();
}

// Inputs that are resolved once every section is read: they depend on other sections.
struct GivenInputs {
  double reynolds = 0, particle_reynolds = 0; // Fluid: 0 = not given
  int chain_cylinders = 0;                    // Particles: a generated chain
  std::pair<double, bool> chain_gap{0, true}; // (value, in particle spacings)
  std::string chain_center;
  std::pair<double, bool> contact_range{0, true}, lubrication_cutoff{0, true},
      lubrication_minimum{0, true};
  bool automatic_background = false, automatic_viscous_factor = false; // SPH: auto
  std::string transport_choice;
};

// Each subsection of a scene: its parameters declared, then read, next to each other.
struct SceneSection {
  const char* name;
  void (*declare)(ParameterHandler&);
  void (*parse)(ParameterHandler&, Scene&, GivenInputs&);
};

// ---- Domain
void declare_domain(ParameterHandler& prm) {
  prm.declare_entry("type", "channel", Selection("channel|free space"),
                    "channel: periodic in x, walls at y = 0 and y = H; free space: cylinders in "
                    "an unbounded fluid (magnetics only)");
  const DomainSettings defaults;
  prm.declare_entry("length", default_text(defaults.length), quantity_with_unit,
                    "Periodic length L of the channel [m]");
  prm.declare_entry("height", default_text(defaults.height), quantity_with_unit,
                    "Channel height H (wall distance) [m]");
}

void parse_domain(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  scene.domain.type =
      prm.get("type") == "free space" ? DomainType::free_space : DomainType::channel;
  scene.domain.length = quantity(prm, "Domain", "length", Dimension::length);
  scene.domain.height = quantity(prm, "Domain", "height", Dimension::length);
}

// ---- Fluid
void declare_fluid(ParameterHandler& prm) {
  const FluidSettings defaults;
  prm.declare_entry("density", default_text(defaults.density), quantity_with_unit,
                    "Fluid density rho [kg/m^3]. While Reynolds number or particle Reynolds "
                    "number is > 0, that one decides rho, and a --set of the density is an "
                    "error: --set it to 0 as well");
  prm.declare_entry("viscosity", default_text(defaults.viscosity), quantity_with_unit,
                    "Dynamic viscosity eta0 [Pa s]");
  prm.declare_entry("particle Reynolds number", "0", Double(0),
                    "If > 0: Re_p = rho gdot0 a^2 / eta0 sets the density (not with Reynolds "
                    "number)");
  prm.declare_entry("Reynolds number", "0", Double(0),
                    "If > 0: Re = rho gdot0 H^2 / eta0 sets the density (the paper changes Re "
                    "through rho)");
}

void parse_fluid(ParameterHandler& prm, Scene& scene, GivenInputs& given) {
  scene.fluid.density = quantity(prm, "Fluid", "density", Dimension::density);
  scene.fluid.viscosity = quantity(prm, "Fluid", "viscosity", Dimension::dynamic_viscosity);
  given.reynolds = prm.get_double("Reynolds number");
  given.particle_reynolds = prm.get_double("particle Reynolds number");
}

// ---- Flow
void declare_flow(ParameterHandler& prm) {
  prm.declare_entry(
      "mode", "saos", Selection("saos|steady|rest"),
      "saos: walls at -/+ U0 cos(omega t); steady: walls at -/+ U0; rest: walls fixed");
  const FlowSettings defaults;
  prm.declare_entry("shear rate amplitude", default_text(defaults.shear_rate_amplitude),
                    quantity_with_unit,
                    "gdot0 = 2 U0 / H, the (amplitude of the) wall shear rate [1/s]");
  // The text of defaults.angular_frequency (tests/input/test_scene.cpp checks they agree).
  prm.declare_entry("angular frequency", "2 pi", quantity_with_unit,
                    "omega of the oscillation [rad/s]; strain amplitude gamma0 = gdot0/omega");
  prm.declare_entry("initial velocity", "linear shear", Selection("rest|linear shear"),
                    "Initial fluid velocity: at rest, or the linear profile between the walls");
  prm.declare_entry("body force", default_text(defaults.body_force), quantity_with_unit,
                    "Body force per unit mass g along x on the fluid [m/s^2] (a pressure "
                    "gradient -dp/dx = rho g); with mode = rest it drives plane Poiseuille "
                    "flow, centreline speed g H^2 / (8 nu)");
}

void parse_flow(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  const std::string mode = prm.get("mode");
  scene.flow.mode = mode == "saos"     ? FlowMode::saos
                    : mode == "steady" ? FlowMode::steady
                                       : FlowMode::rest;
  scene.flow.shear_rate_amplitude =
      quantity(prm, "Flow", "shear rate amplitude", Dimension::strain_rate);
  scene.flow.angular_frequency =
      quantity(prm, "Flow", "angular frequency", Dimension::angular_frequency);
  scene.flow.initial_velocity =
      prm.get("initial velocity") == "rest" ? InitialVelocity::rest : InitialVelocity::linear_shear;
  scene.flow.body_force = quantity(prm, "Flow", "body force", Dimension::acceleration);
}

// ---- Particles
void declare_particles(ParameterHandler& prm) {
  const ParticleSettings defaults;
  prm.declare_entry("radius", default_text(defaults.radius), quantity_with_unit,
                    "Cylinder radius a [m]");
  prm.declare_entry("susceptibility", "1", structured_text,
                    "Magnetic susceptibility chi = mu/mu0 - 1 (one value, or one per cylinder)");
  prm.declare_entry("centers", "", structured_text,
                    "Cylinder centres \"x1,y1; x2,y2; ...\" [m]; empty: no cylinders");
  prm.declare_entry("chain cylinders", "0", Integer(0),
                    "If > 0 and centers is empty: a vertical chain of this many cylinders, "
                    "centred at chain center, surface gaps of chain gap particle spacings");
  prm.declare_entry("chain gap", "1", spacings_or_length_text,
                    "Initial gap between chain neighbours: a plain number is in particle "
                    "spacings dp (paper: 1 at a/dp = 18.75), or a length (e.g. 0.0667 mm)");
  prm.declare_entry("chain center", "", structured_text,
                    "\"x, y\" centre of the generated chain [m]; empty = (L/2, H/2)");
  prm.declare_entry("density", default_text(defaults.density), quantity_with_unit,
                    "Cylinder density rho_s [kg/m^3]; 0 = neutrally buoyant (the fluid's)");
  prm.declare_entry("fixed", default_text(defaults.fixed), Bool(),
                    "Hold the cylinders at rest (fixed obstacles) instead of Newton-Euler");
  prm.declare_entry("hold centers", default_text(defaults.hold_centers), Bool(),
                    "Hold the cylinders' centres at rest and let them turn as their torques "
                    "make them: the torque-free flow of the Stokes references (verify "
                    "stokes-chain)");
  prm.declare_entry("angular velocity", default_text(defaults.angular_velocity), quantity_with_unit,
                    "Fixed cylinders only: turn them at this constant rate [rad/s], "
                    "counter-clockwise > 0 (e.g. to measure the rotational resistance)");
}

void parse_particles(ParameterHandler& prm, Scene& scene, GivenInputs& given) {
  scene.particles.radius = quantity(prm, "Particles", "radius", Dimension::length);
  scene.particles.centers = parse_centers(prm.get("centers"));
  scene.particles.susceptibility =
      parse_list(prm.get("susceptibility"), "Particles/susceptibility");
  scene.particles.density = quantity(prm, "Particles", "density", Dimension::density);
  given.chain_cylinders = static_cast<int>(prm.get_integer("chain cylinders"));
  given.chain_gap = spacings_or_length(prm, "Particles", "chain gap");
  given.chain_center = prm.get("chain center");
  scene.particles.fixed = prm.get_bool("fixed");
  scene.particles.hold_centers = prm.get_bool("hold centers");
  scene.particles.angular_velocity =
      quantity(prm, "Particles", "angular velocity", Dimension::angular_frequency);
  if (scene.particles.susceptibility.size() == 1 && scene.particles.count() > 1)
    scene.particles.susceptibility.assign(scene.particles.count(),
                                          scene.particles.susceptibility.front());
}

// ---- Contact
void declare_contact(ParameterHandler& prm) {
  const ContactSettings defaults;
  prm.declare_entry("range", default_text(defaults.range_in_spacings), spacings_or_length_text,
                    "Range zeta of the short-range repulsion, F = F_c (1 - gap/zeta)^2 for gap "
                    "< zeta (sph/contact_force.h): a plain number is in particle spacings dp, "
                    "or a length (e.g. 0.0667 mm)");
  prm.declare_entry("strength", default_text(defaults.strength), Double(0),
                    "F_c / (eta0 gdot0 a max(1, 1/Mn)): the repulsion at contact in units of "
                    "the largest of the viscous and magnetic force scales");
  prm.declare_entry("walls", default_text(defaults.walls), Bool(),
                    "Also repel cylinders from the channel walls");
  prm.declare_entry("implicit", default_text(defaults.implicit), Bool(),
                    "Linearise the repulsion in a backward-Euler body update "
                    "(sph/contact_force.h, add_contact_resistance): no contact limit "
                    "0.2 sqrt(m/2k) on the time step; the contact's oscillation is damped");
}

void parse_contact(ParameterHandler& prm, Scene& scene, GivenInputs& given) {
  given.contact_range = spacings_or_length(prm, "Contact", "range");
  scene.contact.strength = prm.get_double("strength");
  scene.contact.walls = prm.get_bool("walls");
  scene.contact.implicit = prm.get_bool("implicit");
}

// ---- Lubrication
void declare_lubrication(ParameterHandler& prm) {
  const LubricationSettings defaults;
  prm.declare_entry("cutoff", default_text(defaults.cutoff_in_spacings), spacings_or_length_text,
                    "Cut-off gap h_c of the sub-grid lubrication film (sph/lubrication_force.h): "
                    "below h_c the Reynolds film resistance c(h) - c(h_c) is added between "
                    "cylinders (squeeze, sliding, rolling), a gap the SPH cannot resolve since "
                    "no fluid particle fits in it. A plain number is in particle spacings dp "
                    "(1: the film starts where the gap holds less than one particle), or a "
                    "length; 0 switches the film off");
  prm.declare_entry("minimum gap", default_text(defaults.minimum_gap_in_spacings),
                    spacings_or_length_text,
                    "Gap h_min below which the film coefficients stop growing (surface "
                    "roughness): a plain number in particle spacings dp, or a length");
  prm.declare_entry("walls", default_text(defaults.walls), Bool(),
                    "Also a film between cylinders and the channel walls");
}

void parse_lubrication(ParameterHandler& prm, Scene& scene, GivenInputs& given) {
  given.lubrication_cutoff = spacings_or_length(prm, "Lubrication", "cutoff");
  given.lubrication_minimum = spacings_or_length(prm, "Lubrication", "minimum gap");
  scene.lubrication.walls = prm.get_bool("walls");
}

// ---- Magnetics
void declare_magnetics(ParameterHandler& prm) {
  prm.declare_entry(
      "solver", "none", Selection("fe|sph|none"),
      "fe: deal.II finite elements (default for magnetic cases); sph: SPH magnetostatics "
      "(see SPH formulation); none: no magnetic forces");
  const MagneticSettings defaults;
  prm.declare_entry("applied field", default_text(defaults.applied_field), quantity_with_unit,
                    "Uniform applied field H0 along y [A/m]. While Mason number is not 0, "
                    "Mn decides H0, and a --set of the field is an error: --set "
                    "\"Magnetics/Mason number=0\" as well");
  // The text of defaults.vacuum_permeability (tests/input/test_scene.cpp checks they agree).
  prm.declare_entry("vacuum permeability", "4e-7 pi", quantity_with_unit, "mu0 [H/m]");
  prm.declare_entry("Mason number", default_text(defaults.mason_number), number_or_word,
                    "If > 0: Mn = gdot0 eta0 / (mu0 bhat^2 H0^2) sets H0 (eq. 8); inf: no field");
  prm.declare_entry("wall condition", defaults.wall_condition, Selection("dirichlet"),
                    "Channel walls: phi = 0 at y = 0 and phi = H0 H at y = H");
  prm.declare_entry("re-solve distance", default_text(defaults.resolve_distance), Double(0),
                    "Coupled runs: re-solve the field when a cylinder centre has moved this "
                    "fraction of the radius since the last solve; the forces are held between");
  prm.declare_entry("SPH formulation", "interface", Selection("paper|interface"),
                    "SPH magnetics (sph/magnetostatics.h): interface: the flux through the "
                    "exact circles r = a, made consistent across them by the potential of each "
                    "side continued from the fits, and the loads from a harmonic fit of each "
                    "cylinder's interior potential and the interface conditions (M6-M8), for "
                    "gaps down to one particle spacing; paper: the paper's harmonic-mean "
                    "Laplacian on the lattice staircase, Maxwell stress on a fluid circle or "
                    "from the interior particle field (M1-M5)");
  prm.enter_subsection("FE");
  declare_fe_parameters(prm);
  prm.leave_subsection();
}

void parse_magnetics(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  const std::string solver = prm.get("solver");
  scene.magnetics.solver = solver == "fe"    ? MagneticSolverKind::fe
                           : solver == "sph" ? MagneticSolverKind::sph
                                             : MagneticSolverKind::none;
  scene.magnetics.applied_field =
      quantity(prm, "Magnetics", "applied field", Dimension::magnetic_field);
  scene.magnetics.vacuum_permeability =
      quantity(prm, "Magnetics", "vacuum permeability", Dimension::permeability);
  // "inf": no field (Mn -> infinity), so that a sweep over Mn may include the H0 = 0 case.
  const bool infinite_mason = prm.get("Mason number") == "inf";
  scene.magnetics.mason_number =
      infinite_mason ? std::numeric_limits<double>::infinity()
                     : quantity(prm, "Magnetics", "Mason number", Dimension::dimensionless);
  scene.magnetics.wall_condition = prm.get("wall condition");
  scene.magnetics.resolve_distance = prm.get_double("re-solve distance");
  scene.magnetics.sph_formulation =
      prm.get("SPH formulation") == "interface" ? SPHMagneticFormulation::interface : SPHMagneticFormulation::paper;
  prm.enter_subsection("FE");
  scene.fe = parse_fe_parameters(prm);
  prm.leave_subsection();
}

// ---- SPH
void declare_sph(ParameterHandler& prm) {
  const SPHSettings defaults;
  prm.declare_entry("particles per radius", default_text(defaults.particles_per_radius), Double(0),
                    "Resolution a/dp (the paper's converged value is 18.75). While particle "
                    "spacing is > 0, it decides dp, and a --set of this is an error: --set "
                    "\"SPH/particle spacing=0\" as well");
  prm.declare_entry("particle spacing", default_text(defaults.particle_spacing), quantity_with_unit,
                    "Particle spacing dp [m]; 0 = radius / particles per radius");
  prm.declare_entry("smoothing length factor", default_text(defaults.smoothing_length_factor),
                    Double(1, 2), "h / dp");
  prm.declare_entry("kernel", "wendland c2", Selection("wendland c2|quintic spline"),
                    "Smoothing kernel (support 2h for Wendland C2, 3h for the quintic spline)");
  prm.declare_entry("density variation", default_text(defaults.density_variation), Double(0, 0.1),
                    "Target relative density variation delta; sets the speed of sound. While "
                    "speed of sound is > 0, a --set of this is an error (it would be ignored)");
  prm.declare_entry("speed of sound", default_text(defaults.speed_of_sound), quantity_with_unit,
                    "Artificial speed of sound c [m/s]; 0 = from Mach <= sqrt(delta) and the "
                    "viscous condition of Morris et al. (1997)");
  prm.declare_entry("magnetic loads in speed of sound",
                    default_text(defaults.magnetic_loads_in_speed_of_sound), Bool(),
                    "Automatic c: also Morris' body-force condition c^2 >= F a / delta with the "
                    "cylinders' largest initial magnetic force per mass. Off: those loads act "
                    "on the bodies, not the fluid, and in a chain the contact force balances "
                    "them; including them raised c 3.3 times at Mn = 0.016 and sigma* of the "
                    "held chain by 4 % (README, Table 1). summary.json reports the density "
                    "variation reached (density_variation_max)");
  prm.declare_entry("background pressure", "auto", number_or_word,
                    "Background pressure as a fraction of rho0 c^2 (against tensile "
                    "instability), in the equation of state; auto = 0.05 with cylinders and "
                    "no transport velocity, else 0");
  prm.declare_entry("transport velocity", "auto", Selection("auto|on|off"),
                    "Transport-velocity formulation (Adami, Hu & Adams 2013): particles move "
                    "with v + tau/2 b (tau: transport shift time), b the acceleration of a "
                    "background pressure that acts on "
                    "positions only; auto = on with cylinders");
  prm.declare_entry("transport pressure", default_text(defaults.transport_pressure), Double(0, 10),
                    "Background pressure p_t of the transport velocity as a fraction of "
                    "rho0 c_flow^2, c_flow the speed of sound of the flow alone (without the "
                    "cylinders' magnetic loads; Adami et al. 2013 use p_t = rho0 c^2)");
  prm.declare_entry("transport shift time", "step", Selection("step|explicit"),
                    "tau in the transport velocity's shift dv~ = tau/2 b (sph/fluid_forces.h): "
                    "step = the run's dt (Adami et al. 2013), so that a longer step orders the "
                    "particles harder; explicit = the dt of the explicit viscous step (acoustic, "
                    "viscous and contact limits), so that a run with an implicit step keeps the "
                    "explicit run's particle ordering and steady state");
  prm.declare_entry("CFL number", default_text(defaults.cfl_number), Double(0, 1),
                    "dt <= CFL h / (c + |v|max)");
  prm.declare_entry("viscous time step factor", "auto", number_or_word,
                    "dt <= factor h^2 / nu; auto = 0.125, 0.0625 for free cylinders in a "
                    "magnetic field (gaps below dp stiffen the viscous coupling)");
  prm.declare_entry("viscous operator", "corrected morris", Selection("corrected morris|morris"),
                    "morris: Morris et al. (1997); corrected morris: scaled by the discrete "
                    "second moment of the kernel (exact flux for linear velocity fields)");
  prm.declare_entry("viscous step", "explicit", Selection("explicit|implicit|crank-nicolson"),
                    "explicit: the viscous term at t_n, dt <= viscous time step factor h^2/nu; "
                    "implicit: backward Euler at the new velocity (first order in time); "
                    "crank-nicolson: at the mean of the old and new velocities (second order; "
                    "with free cylinders only with body coupling = monolithic: with the "
                    "partitioned update their gap fluid rings); "
                    "both solve a linear system each step (BiCGSTAB) and take dt from the "
                    "acoustic CFL and contact limits only (sph/implicit_viscosity.h)");
  prm.declare_entry("implicit viscous tolerance", default_text(defaults.implicit_viscous_tolerance),
                    Double(0, 0.01),
                    "Relative residual |r|/|b| at which the implicit viscous solve stops");
  prm.declare_entry("implicit viscous preconditioner", "jacobi", Selection("jacobi|two-level"),
                    "Preconditioner of the implicit viscous BiCGSTAB: jacobi; two-level: Jacobi "
                    "with a coarse correction on aggregates of the fluid "
                    "(sph/coarse_correction.h)");
  prm.declare_entry("body coupling", "partitioned", Selection("partitioned|monolithic"),
                    "How the free cylinders' velocities follow the implicit viscous step: "
                    "partitioned: Newton-Euler after the fluid, under its loads at t_n (stable "
                    "for dt 2 K a^2 / I < 2, BodyLoad::viscous_coupling K); monolithic: solved "
                    "with the fluid's in the same linear system, with the same theta, the "
                    "film and the implicit contact (sph/implicit_viscosity.h). Needs viscous "
                    "step = implicit or crank-nicolson");
  prm.declare_entry(
      "pressure step", "equation of state", Selection("equation of state|projection"),
      "equation of state: weakly compressible, p = c^2 (rho - rho0) + p_b, dt "
      "from the acoustic CFL; projection: incompressible, the pressure solved "
      "each step from a Poisson equation (sph/projection_step.h), dt <= CFL h / "
      "U from the flow's velocity scale U, the force and contact limits, not from "
      "sound. Needs viscous step = implicit or crank-nicolson. The transport "
      "velocity's shift time tau is then the weakly compressible run's dt, capped for the "
      "stability of the shift (src/run/channel_flow.cpp)");
  prm.declare_entry("density", "continuity", Selection("continuity|summation"),
                    "Density of the equation of state: continuity: integrated from the "
                    "continuity equation (paper eq. 2); summation: the kernel sum over the "
                    "particles, rho_i = m_i sum_j W_ij / S, S that of the initial lattice "
                    "(Adami, Hu & Adams 2013, with the transport velocity), so it cannot drift "
                    "from the particles' arrangement. Only with pressure step = equation of "
                    "state");
  prm.declare_entry("pressure projection", "incremental", Selection("incremental|non-incremental"),
                    "incremental: the last step's pressure in the predictor, its increment "
                    "solved (Cummins & Rudman 1999); non-incremental: no pressure in the "
                    "predictor, the whole pressure solved each step (first order in time)");
  prm.declare_entry("pressure density relaxation",
                    default_text(defaults.projection_density_relaxation), Double(0, 1),
                    "Relaxation alpha of the projection's density-invariance term, the "
                    "divergence alpha (n_i / n_0 - 1) / dt that the number density n_i = sum_j "
                    "V_j W_ij (fluid and boundary particles) asks for against its lattice value "
                    "n_0 (Asai et al. 2012; sph/projection_step.h); 0 = the divergence "
                    "condition alone");
  prm.declare_entry("pressure tolerance", default_text(defaults.projection_tolerance),
                    Double(0, 0.01),
                    "Relative residual |r|/|b| at which the projection's pressure solve stops");
  prm.declare_entry("pressure preconditioner", defaults.projection_preconditioner,
                    Selection("jacobi|incomplete cholesky|two-level"),
                    "Preconditioner of the projection's conjugate gradients: jacobi; incomplete "
                    "cholesky (Eigen's factor of the Laplacian); two-level: Jacobi with a coarse "
                    "correction on aggregates of the fluid (sph/coarse_correction.h)");
  prm.declare_entry("threads", std::to_string(defaults.threads), Integer(0),
                    "Threads of the SPH loops (OpenMP) and of the FE solver's assembly and force "
                    "integrals (deal.II tasks); 0 = all cores");
}

void parse_sph(ParameterHandler& prm, Scene& scene, GivenInputs& given) {
  scene.sph.particles_per_radius = prm.get_double("particles per radius");
  scene.sph.particle_spacing = quantity(prm, "SPH", "particle spacing", Dimension::length);
  scene.sph.smoothing_length_factor = prm.get_double("smoothing length factor");
  scene.sph.kernel = prm.get("kernel") == "quintic spline" ? sph::Kernel::quintic_spline
                                                           : sph::Kernel::wendland_c2;
  scene.sph.density_variation = prm.get_double("density variation");
  scene.sph.speed_of_sound = quantity(prm, "SPH", "speed of sound", Dimension::velocity);
  scene.sph.magnetic_loads_in_speed_of_sound = prm.get_bool("magnetic loads in speed of sound");
  // auto: none for the plain channel (its lattice shears exactly); 0.05 rho c^2 with
  // cylinders, where the flow around them would otherwise open voids at p <= 0 (tensile
  // instability; Morris et al. 1997 use a background pressure for flow past cylinders).
  given.automatic_background = prm.get("background pressure") == "auto";
  given.transport_choice = prm.get("transport velocity");
  scene.sph.transport_pressure = prm.get_double("transport pressure");
  scene.sph.transport_shift_explicit_step = prm.get("transport shift time") == "explicit";
  scene.sph.background_pressure =
      given.automatic_background
          ? -1.0
          : quantity(prm, "SPH", "background pressure", Dimension::dimensionless);
  scene.sph.cfl_number = prm.get_double("CFL number");
  given.automatic_viscous_factor = prm.get("viscous time step factor") == "auto";
  scene.sph.viscous_time_step_factor =
      given.automatic_viscous_factor
          ? 0.125
          : quantity(prm, "SPH", "viscous time step factor", Dimension::dimensionless);
  scene.sph.corrected_viscosity = prm.get("viscous operator") == "corrected morris";
  const std::string viscous_step = prm.get("viscous step");
  scene.sph.implicit_viscosity = viscous_step != "explicit";
  scene.sph.implicit_viscous_theta = viscous_step == "crank-nicolson" ? 0.5 : 1.0;
  scene.sph.implicit_viscous_tolerance = prm.get_double("implicit viscous tolerance");
  scene.sph.implicit_viscous_two_level = prm.get("implicit viscous preconditioner") == "two-level";
  scene.sph.monolithic_body_coupling = prm.get("body coupling") == "monolithic";
  scene.sph.projection = prm.get("pressure step") == "projection";
  scene.sph.summation_density = prm.get("density") == "summation";
  scene.sph.projection_tolerance = prm.get_double("pressure tolerance");
  scene.sph.projection_density_relaxation = prm.get_double("pressure density relaxation");
  scene.sph.projection_preconditioner = prm.get("pressure preconditioner");
  scene.sph.projection_incremental = prm.get("pressure projection") == "incremental";
  scene.sph.threads = static_cast<int>(prm.get_integer("threads"));
}

// ---- Time
void declare_time(ParameterHandler& prm) {
  const TimeSettings defaults;
  prm.declare_entry("periods", default_text(defaults.periods), Double(0),
                    "SAOS: number of oscillation periods simulated. While end time is > 0, "
                    "a --set of this is an error (it would be ignored)");
  prm.declare_entry("end strain", default_text(defaults.end_strain), Double(0),
                    "Steady shear: simulated strain gdot0 t. While end time is > 0, a --set "
                    "of this is an error (it would be ignored)");
  prm.declare_entry("end time", default_text(defaults.end_time), quantity_with_unit,
                    "End time [s]; overrides periods/end strain if > 0");
  prm.declare_entry("max steps", std::to_string(defaults.max_steps), Integer(0),
                    "Stop after this many steps; 0 = no limit");
  prm.declare_entry("divide steps", default_text(defaults.divide_steps), Bool(),
                    "Projection: divide a step into sub-steps where the last rates' force "
                    "condition or the advection CFL on the measured speed asks for a shorter "
                    "one; the output grid keeps the scene's dt (docs/method.md). false: one step "
                    "each, and a run that needs shorter ones stops. The weakly compressible "
                    "steps never divide");
}

void parse_time(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  scene.time.periods = prm.get_double("periods");
  scene.time.end_strain = prm.get_double("end strain");
  scene.time.end_time = quantity(prm, "Time", "end time", Dimension::time);
  scene.time.max_steps = prm.get_integer("max steps");
  scene.time.divide_steps = prm.get_bool("divide steps");
}

// ---- Rheology
void declare_rheology(ParameterHandler& prm) {
  const RheologySettings defaults;
  prm.declare_entry(
      "analysis periods", default_text(defaults.analysis_periods), Double(0),
      "SAOS: harmonic analysis over the last K periods (K whole: exact orthogonality)");
  prm.declare_entry("steady window strain", default_text(defaults.steady_window_strain), Double(0),
                    "Steady: sigma* is averaged over windows of this strain");
  prm.declare_entry("steady tolerance", default_text(defaults.steady_tolerance), Double(0),
                    "Steady: stop when two successive window averages differ by less than this");
  prm.declare_entry("reference sigma star", "", Anything(),
                    "Steady: published sigma* to print beside the run's, as \"Mn: sigma*; ...\" "
                    "(printed when the scene's Mason number is one of them); empty: none");
  prm.declare_entry("reference source", "", Anything(),
                    "Who published reference sigma star, e.g. Kang et al. (2012)");
}

void parse_rheology(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  scene.rheology.analysis_periods = prm.get_double("analysis periods");
  scene.rheology.steady_window_strain = prm.get_double("steady window strain");
  scene.rheology.steady_tolerance = prm.get_double("steady tolerance");
  scene.rheology.reference_sigma_star =
      parse_pairs(prm.get("reference sigma star"), ':', Dimension::dimensionless,
                  "Rheology/reference sigma star", "Mn: sigma*");
  scene.rheology.reference_source = prm.get("reference source");
}

// ---- Output
void declare_output(ParameterHandler& prm) {
  const OutputSettings defaults;
  prm.declare_entry("directory", defaults.directory, structured_text,
                    "Output directory; empty = output/<case name>");
  prm.declare_entry("snapshot interval", default_text(defaults.snapshot_interval),
                    quantity_with_unit,
                    "Time between particle snapshots (HDF5 + XDMF) [s]; 0 = first and last only");
  prm.declare_entry("stress samples per period", std::to_string(defaults.stress_samples_per_period),
                    Integer(8),
                    "Rows of stress.csv per oscillation period (steady: per unit strain)");
  // The text of defaults.checkpoint_interval (tests/input/test_scene.cpp checks they agree).
  prm.declare_entry("checkpoint interval", "600 s", quantity_with_unit,
                    "Wall time between checkpoints (DIR/checkpoint.h5, for --resume DIR); 0 = "
                    "none");
  prm.declare_entry("progress interval", default_text(defaults.progress_interval),
                    quantity_with_unit,
                    "Wall seconds between progress lines; 0 = 1 s on a terminal, 30 s otherwise");
}

void parse_output(ParameterHandler& prm, Scene& scene, GivenInputs& /*given*/) {
  scene.output.directory = prm.get("directory");
  scene.output.snapshot_interval = quantity(prm, "Output", "snapshot interval", Dimension::time);
  scene.output.stress_samples_per_period =
      static_cast<int>(prm.get_integer("stress samples per period"));
  scene.output.progress_interval = quantity(prm, "Output", "progress interval", Dimension::time);
  scene.output.checkpoint_interval =
      quantity(prm, "Output", "checkpoint interval", Dimension::time);
}

const SceneSection scene_sections[] = {
    {"Domain", declare_domain, parse_domain},
    {"Fluid", declare_fluid, parse_fluid},
    {"Flow", declare_flow, parse_flow},
    {"Particles", declare_particles, parse_particles},
    {"Contact", declare_contact, parse_contact},
    {"Lubrication", declare_lubrication, parse_lubrication},
    {"Magnetics", declare_magnetics, parse_magnetics},
    {"SPH", declare_sph, parse_sph},
    {"Time", declare_time, parse_time},
    {"Rheology", declare_rheology, parse_rheology},
    {"Output", declare_output, parse_output},
};

// A case may be given by its dimensionless numbers: Re fixes the density (the paper changes
// Re through rho).
void resolve_density(Scene& scene, const GivenInputs& given) {
  if (given.reynolds > 0 && scene.fluid.viscosity <= 0)
    throw InputError("Fluid/viscosity must be > 0 Pa s");
  if (given.reynolds > 0 && scene.flow.shear_rate_amplitude <= 0)
    throw InputError("Flow/shear rate amplitude must be > 0 1/s");
  if (given.particle_reynolds > 0 && given.reynolds > 0)
    throw InputError("Fluid/particle Reynolds number: give either it or Fluid/Reynolds number");
  if (given.particle_reynolds > 0)
    scene.fluid.density =
        given.particle_reynolds * scene.fluid.viscosity /
        (scene.flow.shear_rate_amplitude * scene.particles.radius * scene.particles.radius);
  if (given.reynolds > 0)
    scene.fluid.density =
        given.reynolds * scene.fluid.viscosity /
        (scene.flow.shear_rate_amplitude * scene.domain.height * scene.domain.height);
}

// Lengths given in particle spacings or in metres, as spacings.
void resolve_spacings(Scene& scene, const GivenInputs& given) {
  auto in_spacings = [&](const std::pair<double, bool>& value) {
    return value.second ? value.first : value.first / scene.particle_spacing();
  };
  scene.contact.range_in_spacings = in_spacings(given.contact_range);
  scene.lubrication.cutoff_in_spacings = in_spacings(given.lubrication_cutoff);
  scene.lubrication.minimum_gap_in_spacings = in_spacings(given.lubrication_minimum);
}

// A generated vertical chain (the paper's initial state): gaps of chain gap x dp.
void generate_chain(Scene& scene, const GivenInputs& given) {
  if (given.chain_cylinders == 0)
    return;
  if (!scene.particles.centers.empty())
    throw InputError("Particles/chain cylinders: give either centers or a chain, not both");
  if (given.chain_gap.first < 0)
    throw InputError("Particles/chain gap must be >= 0 particle spacings");
  double cx = 0.5 * scene.domain.length, cy = 0.5 * scene.domain.height;
  if (!given.chain_center.empty()) {
    const auto c = parse_centers(given.chain_center);
    if (c.size() != 1)
      throw InputError("Particles/chain center: expected one pair \"x, y\"");
    cx = c[0][0];
    cy = c[0][1];
  }
  const int n = given.chain_cylinders;
  const double gap = given.chain_gap.second ? given.chain_gap.first * scene.particle_spacing()
                                            : given.chain_gap.first;
  const double pitch = 2.0 * scene.particles.radius + gap;
  for (int k = 0; k < n; ++k)
    scene.particles.centers.push_back({{cx, cy + (k - 0.5 * (n - 1)) * pitch}});
  if (scene.particles.susceptibility.size() == 1 && n > 1)
    scene.particles.susceptibility.assign(n, scene.particles.susceptibility.front());
}

// The SPH choices left to auto, which depend on the cylinders and the field.
void resolve_automatic_sph(Scene& scene, const GivenInputs& given) {
  // Transport velocity: on with cylinders, where the flow around them disorders the
  // particles (the plain channel's lattice shears exactly and needs no correction).
  scene.sph.transport_velocity = given.transport_choice == "on" ||
                                 (given.transport_choice == "auto" && scene.particles.count() > 0);
  // Viscous time step: 0.125 h^2/nu, halved for free cylinders in a field. Magnetic
  // attraction closes gaps below dp, and a fluid particle next to them has mostly body
  // neighbours, whose no-slip ghost velocity moves against its own: that doubles their share
  // of the viscous operator's diagonal (docs/verification/table1.md).
  if (given.automatic_viscous_factor && scene.particles.count() > 0 && !scene.particles.fixed &&
      (scene.magnetics.mason_number > 0 || scene.magnetics.applied_field > 0))
    scene.sph.viscous_time_step_factor = 0.0625;
  // Background pressure: none with the transport velocity (p_t keeps the particles ordered
  // instead) and in the plain channel; 0.05 rho c^2 with cylinders and no transport
  // velocity, five times the pressure fluctuation c is chosen for (|p - p0| <= delta rho c^2).
  if (given.automatic_background)
    scene.sph.background_pressure =
        scene.particles.count() > 0 && !scene.sph.transport_velocity ? 0.05 : 0.0;
}

// Mn fixes the applied field (the paper changes Mn through H0); inf means no field.
void resolve_field(Scene& scene) {
  if (scene.magnetics.mason_number < 0)
    throw InputError("Magnetics/Mason number must be >= 0 (0 = use Magnetics/applied field)");
  if (std::isinf(scene.magnetics.mason_number)) {
    scene.magnetics.applied_field = 0;
  } else if (scene.magnetics.mason_number > 0) {
    if (scene.particles.susceptibility.empty() || scene.particles.susceptibility[0] == 0)
      throw InputError(
          "Magnetics/Mason number needs cylinders with a non-zero Particles/susceptibility");
    scene.magnetics.applied_field = scene.applied_field_for_mason(scene.magnetics.mason_number);
  }
}

Scene parse_scene(ParameterHandler& prm) {
  Scene scene;
  GivenInputs given;
  for (const SceneSection& section : scene_sections) {
    prm.enter_subsection(section.name);
    section.parse(prm, scene, given);
    prm.leave_subsection();
  }
  resolve_density(scene, given);
  resolve_spacings(scene, given);
  generate_chain(scene, given);
  resolve_automatic_sph(scene, given);
  resolve_field(scene);
  return scene;
}

std::string file_stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

Scene read_scene_impl(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides) {
  ParameterHandler prm;
  declare_scene_parameters(prm);
  try {
    std::istringstream in(text);
    prm.parse_input(in, origin, "", /*skip_undefined=*/false);
  } catch (const std::exception& e) {
    throw InputError(origin + ": " + one_line(e.what()));
  }
  for (const auto& assignment : overrides)
    apply_override(prm, assignment);
  check_setting_conflicts(prm, overrides);
  Scene scene = parse_scene(prm);
  validate_scene(scene);
  return scene;
}

} // namespace

double Scene::effective_polarization() const {
  if (particles.susceptibility.empty())
    return 0;
  const double chi = particles.susceptibility.front();
  return chi / (3.0 + chi);
}

double Scene::contact_force_scale() const {
  const double viscous = fluid.viscosity * flow.shear_rate_amplitude * particles.radius;
  const double mason = dimensionless().mason;
  return contact.strength * viscous * std::max(1.0, std::isfinite(mason) ? 1.0 / mason : 1.0);
}

double Scene::applied_field_for_mason(double mason) const {
  const double bhat = effective_polarization();
  return std::sqrt(flow.shear_rate_amplitude * fluid.viscosity /
                   (magnetics.vacuum_permeability * bhat * bhat * mason));
}

DimensionlessNumbers Scene::dimensionless() const {
  DimensionlessNumbers numbers;
  const double gdot0 = flow.shear_rate_amplitude;
  numbers.reynolds = fluid.density * gdot0 * domain.height * domain.height / fluid.viscosity;
  numbers.particle_reynolds =
      fluid.density * gdot0 * particles.radius * particles.radius / fluid.viscosity;
  const double bhat = effective_polarization();
  const double magnetic = magnetics.vacuum_permeability * bhat * bhat * magnetics.applied_field *
                          magnetics.applied_field;
  const double inf = std::numeric_limits<double>::infinity();
  const bool field = magnetic > 0 && particles.count() > 0;
  numbers.mason = field ? gdot0 * fluid.viscosity / magnetic : inf;
  numbers.mason_frequency = field ? flow.angular_frequency * fluid.viscosity / magnetic : inf;
  numbers.strain_amplitude = flow.strain_amplitude();
  numbers.blockage = particles.count() * 2.0 * particles.radius / domain.height;
  return numbers;
}

double Scene::reference_sigma_star() const {
  const double mason = dimensionless().mason;
  for (const auto& [reference_mason, reference] : rheology.reference_sigma_star)
    if (std::abs(reference_mason - mason) <= 1e-9 * std::abs(reference_mason))
      return reference;
  return std::numeric_limits<double>::quiet_NaN();
}

double Scene::end_time() const {
  if (time.end_time > 0)
    return time.end_time;
  if (flow.mode == FlowMode::saos)
    return time.periods * 2.0 * M_PI / flow.angular_frequency;
  return time.end_strain / flow.shear_rate_amplitude;
}

void declare_scene_parameters(ParameterHandler& prm) {
  for (const SceneSection& section : scene_sections) {
    prm.enter_subsection(section.name);
    section.declare(prm);
    prm.leave_subsection();
  }
}

Scene read_scene(const std::string& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in)
    throw InputError("cannot open scene file '" + file + "'");
  std::stringstream text;
  text << in.rdbuf();
  Scene scene = read_scene_impl(text.str(), file, overrides);
  scene.name = file_stem(file);
  scene.source_file = file;
  scene.source_text = text.str();
  scene.overrides = overrides;
  return scene;
}

Scene read_scene_from_string(const std::string& prm_text, const std::vector<std::string>& overrides,
                             const std::string& name) {
  Scene scene = read_scene_impl(prm_text, name, overrides);
  scene.name = name;
  scene.source_text = prm_text;
  scene.overrides = overrides;
  return scene;
}

void validate_scene(const Scene& scene) {
  auto require = [](bool ok, const std::string& message) {
    if (!ok)
      throw InputError(message);
  };
  const auto& d = scene.domain;
  require(d.length > 0, "Domain/length must be > 0 m");
  require(d.height > 0, "Domain/height must be > 0 m");
  require(scene.fluid.density > 0, "Fluid/density must be > 0 kg/m^3");
  require(scene.fluid.viscosity > 0, "Fluid/viscosity must be > 0 Pa s");
  require(scene.flow.shear_rate_amplitude > 0, "Flow/shear rate amplitude must be > 0 1/s");
  require(scene.flow.angular_frequency > 0, "Flow/angular frequency must be > 0 rad/s");
  require(std::isfinite(scene.flow.body_force), "Flow/body force must be a finite m/s^2");
  if (scene.flow.mode == FlowMode::saos)
    require(scene.flow.strain_amplitude() <= 10.0,
            "Flow/shear rate amplitude / Flow/angular frequency = strain amplitude " +
                std::to_string(scene.flow.strain_amplitude()) + " is out of range (0, 10]");

  const auto& p = scene.particles;
  require(p.radius > 0, "Particles/radius must be > 0 m");
  require(p.susceptibility.size() == 1 || p.susceptibility.size() == p.count(),
          "Particles/susceptibility: give one value or one per cylinder (" +
              std::to_string(p.count()) + ")");
  for (double chi : p.susceptibility)
    require(chi > -1.0, "Particles/susceptibility must be > -1 (mu = (1 + chi) mu0 > 0), got " +
                            std::to_string(chi));
  for (std::size_t i = 0; i < p.count(); ++i) {
    const auto& c = p.centers[i];
    const std::string which = "Particles/centers: cylinder " + std::to_string(i + 1);
    if (d.type == DomainType::channel) {
      require(c[1] - p.radius > 0 && c[1] + p.radius < d.height,
              which + " crosses a channel wall (y - a <= 0 or y + a >= H)");
      require(c[0] >= 0 && c[0] < d.length, which + " lies outside 0 <= x < Domain/length");
    }
    for (std::size_t j = 0; j < i; ++j) {
      double dx = c[0] - p.centers[j][0];
      if (d.type == DomainType::channel)
        dx = sph::nearest_image(dx, d.length);
      const double dy = c[1] - p.centers[j][1];
      require(std::hypot(dx, dy) > 2.0 * p.radius,
              "Particles/centers: cylinders " + std::to_string(j + 1) + " and " +
                  std::to_string(i + 1) + " overlap (centre distance <= 2 a)");
    }
  }

  require(p.density >= 0, "Particles/density must be >= 0 kg/m^3 (0 = neutrally buoyant)");
  require(std::isfinite(p.angular_velocity), "Particles/angular velocity must be finite");
  require(!(p.fixed && p.hold_centers),
          "Particles/hold centers: the cylinders are already fixed (Particles/fixed = true)");
  require(p.angular_velocity == 0 || p.fixed,
          "Particles/angular velocity needs Particles/fixed = true (a free cylinder turns as "
          "its torque makes it)");
  require(scene.contact.range_in_spacings > 0, "Contact/range must be > 0 particle spacings");
  require(scene.contact.strength >= 0, "Contact/strength must be >= 0");
  require(scene.lubrication.cutoff_in_spacings >= 0,
          "Lubrication/cutoff must be >= 0 particle spacings (0: no film)");
  require(scene.lubrication.minimum_gap_in_spacings > 0,
          "Lubrication/minimum gap must be > 0 particle spacings");
  require(scene.lubrication.cutoff_in_spacings == 0 ||
              scene.lubrication.minimum_gap_in_spacings < scene.lubrication.cutoff_in_spacings,
          "Lubrication/minimum gap must be below Lubrication/cutoff");

  const auto& m = scene.magnetics;
  require(m.resolve_distance > 0, "Magnetics/re-solve distance must be > 0 (fraction of a)");
  require(m.applied_field >= 0, "Magnetics/applied field must be >= 0 A/m");
  require(m.vacuum_permeability > 0, "Magnetics/vacuum permeability must be > 0 H/m");

  const auto& s = scene.sph;
  require(s.particles_per_radius > 0, "SPH/particles per radius must be > 0");
  require(s.particle_spacing >= 0,
          "SPH/particle spacing must be >= 0 m (0 = from particles per radius)");
  require(s.smoothing_length_factor >= 1.0 && s.smoothing_length_factor <= 2.0,
          "SPH/smoothing length factor must lie in [1, 2]");
  require(s.density_variation > 0 && s.density_variation <= 0.1,
          "SPH/density variation must lie in (0, 0.1]");
  require(s.speed_of_sound >= 0, "SPH/speed of sound must be >= 0 m/s (0 = automatic)");
  require(s.background_pressure >= 0, "SPH/background pressure must be >= 0");
  require(s.transport_pressure > 0 && s.transport_pressure <= 10,
          "SPH/transport pressure must lie in (0, 10]");
  require(s.cfl_number > 0 && s.cfl_number <= 1, "SPH/CFL number must lie in (0, 1]");
  require(s.viscous_time_step_factor > 0 && s.viscous_time_step_factor <= 0.5,
          "SPH/viscous time step factor must lie in (0, 0.5]");
  require(s.threads >= 0, "SPH/threads must be >= 0");
  require(s.implicit_viscous_tolerance > 0 && s.implicit_viscous_tolerance < 1e-2,
          "SPH/implicit viscous tolerance must lie in (0, 0.01)");
  // Crank-Nicolson leaves the stiffest viscous modes undamped (amplification -> -1): the
  // fluid in a gap beside a free body then rings, and the explicit body update feeds on it
  // (measured: sigma* of the Table 1 chain without field -12 % at gdot t = 0.3, README).
  // With the monolithic coupling the bodies share the fluid's theta method and nothing rings.
  require(!(s.implicit_viscosity && s.implicit_viscous_theta < 1.0 && scene.particles.count() > 0 &&
            !scene.particles.fixed && !s.monolithic_body_coupling),
          "SPH/viscous step = crank-nicolson needs fixed cylinders (Particles/fixed = true), "
          "none, or SPH/body coupling = monolithic: with free cylinders and the partitioned "
          "update use implicit");
  require(!s.monolithic_body_coupling || s.implicit_viscosity,
          "SPH/body coupling = monolithic needs SPH/viscous step = implicit or crank-nicolson");
  require(!s.projection || s.implicit_viscosity,
          "SPH/pressure step = projection needs SPH/viscous step = implicit or crank-nicolson");
  require(!(s.projection && s.summation_density),
          "SPH/density = summation needs SPH/pressure step = equation of state (the "
          "projection's density is rho0)");
  require(s.projection_tolerance > 0 && s.projection_tolerance < 1e-2,
          "SPH/pressure tolerance must lie in (0, 0.01)");
  const double dp = scene.particle_spacing();
  if (d.type == DomainType::channel) {
    require(d.height / dp >= 8,
            "SPH/particle spacing: the channel needs at least 8 particles across "
            "its height (H/dp = " +
                std::to_string(d.height / dp) + ")");
    const double support = sph::support_factor(s.kernel) * s.smoothing_length_factor * dp;
    require(d.length >= 3.0 * support, "Domain/length must be at least three kernel supports (" +
                                           std::to_string(3 * support) +
                                           " m) for the periodic neighbour search");
  }

  require(scene.time.periods > 0, "Time/periods must be > 0");
  require(scene.time.end_strain > 0, "Time/end strain must be > 0");
  require(scene.time.end_time >= 0, "Time/end time must be >= 0 s");
  require(scene.time.max_steps >= 0, "Time/max steps must be >= 0");
  require(scene.rheology.analysis_periods > 0, "Rheology/analysis periods must be > 0");
  if (scene.flow.mode == FlowMode::saos && scene.time.end_time == 0)
    require(scene.rheology.analysis_periods <= scene.time.periods,
            "Rheology/analysis periods must not exceed Time/periods");
  require(scene.rheology.steady_window_strain > 0, "Rheology/steady window strain must be > 0");
  require(scene.rheology.steady_tolerance > 0, "Rheology/steady tolerance must be > 0");
  require(scene.output.snapshot_interval >= 0, "Output/snapshot interval must be >= 0 s");
  require(scene.output.stress_samples_per_period >= 8,
          "Output/stress samples per period must be >= 8");
  require(scene.output.progress_interval >= 0, "Output/progress interval must be >= 0 s");
  require(scene.output.checkpoint_interval >= 0, "Output/checkpoint interval must be >= 0 s");
  check_resources(scene); // last: the estimate needs a valid scene
}

} // namespace magchain
