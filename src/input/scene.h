// A scene: everything one run needs, read from a deal.II ParameterHandler .prm file
// (plus --set overrides), validated, in SI units. Dimensionless numbers are derived
// here (Re, Re_p, Mn, ...) so that every command prints the same values. The settings'
// member initialisers are the defaults: scene.cpp declares its entries from them.
#pragma once

#include "fem/physical_constants.h"
#include "sph/kernel.h"
#include "src/input/fe_settings.h"
#include "src/input/input_error.h"

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace magchain {

enum class DomainType { channel, free_space };
enum class FlowMode { saos, steady, rest };
enum class InitialVelocity { rest, linear_shear };
enum class MagneticSolverKind { fe, sph, none };

struct DomainSettings {
  DomainType type = DomainType::channel;
  double length = 0.01;  // L [m], periodic direction x
  double height = 0.025; // H [m], walls at y = 0 and y = H
};

struct FluidSettings {
  double density = 1000.0; // rho [kg/m^3]
  double viscosity = 1.0;  // eta0 [Pa s]
};

struct FlowSettings {
  FlowMode mode = FlowMode::saos;
  double shear_rate_amplitude = 0.8;                       // gdot0 = 2 U0 / H [1/s]
  double angular_frequency = 2.0 * 3.14159265358979323846; // omega [rad/s]
  InitialVelocity initial_velocity = InitialVelocity::linear_shear;
  // g along x [m/s^2]: a body force per unit mass on the fluid, i.e. a uniform pressure
  // gradient -dp/dx = rho g with a periodic pressure; with the walls at rest it drives plane
  // Poiseuille flow u(y) = g y (H - y) / (2 nu) (a test case of Morris, Fox & Zhu 1997).
  double body_force = 0.0;

  double wall_speed(double height) const { return 0.5 * shear_rate_amplitude * height; }
  /// Centerline speed of the body-force-driven Poiseuille flow, |g| H^2 / (8 nu).
  double poiseuille_speed(double height, double kinematic_viscosity) const {
    return std::abs(body_force) * height * height / (8.0 * kinematic_viscosity);
  }
  double strain_amplitude() const { return shear_rate_amplitude / angular_frequency; }
};

struct ParticleSettings {
  double radius = 0.00125;                    // a [m]
  std::vector<double> susceptibility;         // chi per cylinder (one value broadcast)
  std::vector<std::array<double, 2>> centers; // cylinder centers [m]
  double density = 0.0;                       // rho_s [kg/m^3]; 0 = neutrally buoyant
  bool fixed = false;                         // held in place (fixed obstacles)
  bool hold_centers = false;                  // centers held, rotation free (torque-free)
  double angular_velocity = 0.0; // fixed cylinders: prescribed rotation rate [1/s], ccw > 0
  std::size_t count() const { return centers.size(); }
};

/// Short-range repulsion between cylinders and walls (sph/contact_force.h).
struct ContactSettings {
  double range_in_spacings = 1.0; // zeta / dp
  double strength = 100.0;        // F_c / (eta0 gdot0 a max(1, 1/Mn))
  bool walls = true;              // also between cylinders and the walls
  bool implicit = false;          // linearised in the body update (add_contact_resistance)
};

/// Sub-grid lubrication film in gaps the SPH does not resolve (sph/lubrication_force.h).
struct LubricationSettings {
  double cutoff_in_spacings = 0.0;       // h_c / dp; 0: no film force
  double minimum_gap_in_spacings = 0.01; // h_min / dp (roughness)
  bool walls = true;                     // also between cylinders and the walls
};

enum class SPHMagneticFormulation { paper, interface }; // sph/magnetostatics.h (M1-M5), (M6-M8)

struct MagneticSettings {
  MagneticSolverKind solver = MagneticSolverKind::none;
  double applied_field = 0.0;                                 // H0 [A/m], along y
  double vacuum_permeability = magchain::vacuum_permeability; // mu0 [H/m]
  double mason_number = 0.0;                // if > 0, H0 is derived from it (eq. 8)
  std::string wall_condition = "dirichlet"; // phi = 0 at y = 0, H0 H at y = H
  double resolve_distance = 0.005;          // re-solve when a center moved this fraction of a
  SPHMagneticFormulation sph_formulation = SPHMagneticFormulation::interface;
};

struct SPHSettings {
  double particles_per_radius = 18.75;  // a/dp, used when particle spacing = 0
  double particle_spacing = 0.0;        // dp [m]; 0 = radius / particles per radius
  double smoothing_length_factor = 1.3; // h/dp
  sph::Kernel kernel = sph::Kernel::wendland_c2;
  double density_variation = 0.01; // delta: speed of sound chosen so |drho/rho| ~ delta
  bool magnetic_loads_in_speed_of_sound = false; // Morris' body-force condition on them
  double speed_of_sound = 0.0;      // c [m/s]; 0 = chosen from the flow (Morris et al. 1997)
  double background_pressure = 0.0; // p_b as a fraction of rho c^2 (equation of state)
  bool transport_velocity = false;  // Adami et al. (2013) transport velocity
  double transport_pressure = 1.0;  // its background pressure p_t as a fraction of rho c^2
  // tau of its shift dv~ = tau/2 b: false, the run's dt; true, the explicit step's dt
  bool transport_shift_explicit_step = false;
  double cfl_number = 0.25;
  double viscous_time_step_factor = 0.125;  // dt <= factor h^2 / nu
  bool corrected_viscosity = true;          // second-moment corrected Morris operator
  bool implicit_viscosity = false;          // implicit viscous step (implicit_viscosity.h)
  double implicit_viscous_theta = 1.0;      // 1: backward Euler, 1/2: Crank-Nicolson
  double implicit_viscous_tolerance = 1e-8; // BiCGSTAB: |r| <= tolerance |b|
  bool implicit_viscous_two_level = false;  // its preconditioner: two-level (else Jacobi)
  bool monolithic_body_coupling = false;    // free cylinders' velocities solved with the fluid's
  bool projection = false;                  // SPH/pressure step = projection (projection_step.h)
  bool summation_density = false;           // SPH/density = summation (wcsph_solver.h)
  double projection_tolerance = 1e-6;       // its conjugate gradients: |r| <= tolerance |b|
  std::string projection_preconditioner = "jacobi"; // jacobi|incomplete cholesky|two-level
  bool projection_incremental = true;               // SPH/pressure projection
  double projection_density_relaxation = 0.05;      // alpha of the density-invariance term
  int threads = 0;                                  // 0 = all cores
  /// SPH/viscous step as written in the case file: explicit | implicit | crank-nicolson
  std::string viscous_step() const {
    return !implicit_viscosity ? "explicit"
                               : (implicit_viscous_theta < 1.0 ? "crank-nicolson" : "implicit");
  }
};

struct TimeSettings {
  double periods = 3.0;     // SAOS: simulated oscillation periods
  double end_strain = 5.0;  // steady: simulated strain gdot0 t
  double end_time = 0.0;    // [s]; overrides periods / end strain when > 0
  long max_steps = 0;       // 0 = unlimited
  bool divide_steps = true; // projection: sub-steps where the force or advection CFL asks
};

struct RheologySettings {
  double analysis_periods = 1.0;     // SAOS: fit the last K periods
  double steady_window_strain = 0.5; // steady: sigma* averaged over this strain window
  double steady_tolerance = 1e-3;    // relative change of sigma* between windows
  // a published sigma* per Mason number, printed beside the run's (empty: none)
  std::vector<std::array<double, 2>> reference_sigma_star; // {Mn, sigma*}
  std::string reference_source;                            // who published it
};

struct OutputSettings {
  std::string directory;               // empty = output/<case name>
  double snapshot_interval = 0.0;      // [s]; 0 = first and last state only
  int stress_samples_per_period = 400; // SAOS sampling of stress.csv
  double progress_interval = 0.0;      // [s] wall time between progress lines; 0 = auto
  double checkpoint_interval = 600.0;  // [s] wall time between checkpoints; 0 = none
};

/// Dimensionless groups of the scene (section 2.3 of the paper).
struct DimensionlessNumbers {
  double reynolds = 0;          // Re   = rho gdot0 H^2 / eta0
  double particle_reynolds = 0; // Re_p = rho gdot0 a^2 / eta0
  double mason = 0;             // Mn   = gdot0 eta0 / (mu0 bhat^2 H0^2); inf without field
  double mason_frequency = 0;   // Mn*  = omega eta0 / (mu0 bhat^2 H0^2)
  double strain_amplitude = 0;  // gamma0 = gdot0 / omega
  double blockage = 0;          // N 2a / H
};

struct Scene {
  std::string name;        // case file stem
  std::string source_file; // the .prm it came from
  std::string source_text; // its text, and the --set overrides applied (for checkpoints)
  std::vector<std::string> overrides;
  DomainSettings domain;
  FluidSettings fluid;
  FlowSettings flow;
  ParticleSettings particles;
  ContactSettings contact;
  LubricationSettings lubrication;
  MagneticSettings magnetics;
  FESettings fe; // Magnetics/FE
  SPHSettings sph;
  TimeSettings time;
  RheologySettings rheology;
  OutputSettings output;

  double particle_spacing() const {
    return sph.particle_spacing > 0 ? sph.particle_spacing
                                    : particles.radius / sph.particles_per_radius;
  }
  double kinematic_viscosity() const { return fluid.viscosity / fluid.density; }
  double cylinder_density() const {
    return particles.density > 0 ? particles.density : fluid.density;
  }
  /// zeta of the contact model [m].
  double contact_range() const { return contact.range_in_spacings * particle_spacing(); }
  /// F_c of the contact model [N/m]: strength x the largest physical force scale,
  /// eta0 gdot0 a (viscous) or mu0 bhat^2 H0^2 a = eta0 gdot0 a / Mn (magnetic).
  double contact_force_scale() const;
  DimensionlessNumbers dimensionless() const;
  /// Effective polarisation bhat = chi/(3 + chi) of the paper (eq. 8), first cylinder.
  double effective_polarization() const;
  /// H0 [A/m] for the requested Mason number (eq. 8 solved for H0).
  double applied_field_for_mason(double mason) const;
  double end_time() const;
  /// The published sigma* at the scene's Mason number (Rheology/reference sigma star), NaN
  /// if the list has none for it.
  double reference_sigma_star() const;
};

/// Declares every scene parameter with its default and documentation.
void declare_scene_parameters(dealii::ParameterHandler& prm);

/// Reads `file`, applies `overrides` ("Section/param=value"), validates and returns the
/// scene. Any problem throws InputError with a one-line message naming the parameter.
Scene read_scene(const std::string& file, const std::vector<std::string>& overrides = {});

/// Same, from the text of a .prm file (tests and generated cases).
Scene read_scene_from_string(const std::string& prm_text,
                             const std::vector<std::string>& overrides = {},
                             const std::string& name = "scene");

/// Throws InputError unless the scene is physically and numerically sensible.
void validate_scene(const Scene& scene);

} // namespace magchain
