#include "src/input/parameter_text.h"
#include "src/input/scene.h"
#include "src/input/units.h"
#include "src/run/channel_flow.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace magchain;

TEST(Units, ConvertsToSI) {
  EXPECT_DOUBLE_EQ(parse_quantity("25 mm", Dimension::length, "p"), 0.025);
  EXPECT_DOUBLE_EQ(parse_quantity("2 pi", Dimension::angular_frequency, "p"), 2 * M_PI);
  EXPECT_DOUBLE_EQ(parse_quantity("0.4/pi", Dimension::dimensionless, "p"), 0.4 / M_PI);
  EXPECT_DOUBLE_EQ(parse_quantity("1e-3 Pa s", Dimension::dynamic_viscosity, "p"), 1e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("0.8 1/s", Dimension::strain_rate, "p"), 0.8);
  EXPECT_DOUBLE_EQ(parse_quantity("4e-7 pi", Dimension::permeability, "p"), 4e-7 * M_PI);
}

TEST(Units, RejectsWrongUnitNamingTheParameter) {
  try {
    parse_quantity("1 m", Dimension::dynamic_viscosity, "Fluid/viscosity");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Fluid/viscosity"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Pa s"), std::string::npos);
  }
  EXPECT_THROW(parse_quantity("abc", Dimension::length, "Domain/height"), InputError);
}

TEST(Scene, DefaultsAndDimensionlessNumbers) {
  const Scene scene = read_scene_from_string("", {"Fluid/Reynolds number=0.5"});
  EXPECT_NEAR(scene.dimensionless().reynolds, 0.5, 1e-12);
  EXPECT_NEAR(scene.flow.strain_amplitude(), 0.4 / M_PI, 1e-14);
  EXPECT_TRUE(std::isinf(scene.dimensionless().mason));
}

TEST(Scene, MasonNumberSetsAppliedField) {
  const Scene scene = read_scene_from_string(
      "subsection Particles\n set centers = 0.005, 0.0125\n set susceptibility = 1\nend\n",
      {"Magnetics/Mason number=0.16"});
  EXPECT_NEAR(scene.dimensionless().mason, 0.16, 1e-12);
}

TEST(Scene, ParticleTransportAndTimeStepDefaultsFollowTheScene) {
  // Plain channel: particles move with v, no background pressure, dt <= 0.125 h^2/nu.
  const Scene plain = read_scene_from_string("");
  EXPECT_FALSE(plain.sph.transport_velocity);
  EXPECT_EQ(plain.sph.background_pressure, 0.0);
  EXPECT_EQ(plain.sph.viscous_time_step_factor, 0.125);
  // Cylinders: transport velocity, no background pressure; the step halves only for
  // free cylinders in a field (gaps below dp).
  const std::string cylinder =
      "subsection Particles\n set centers = 0.005, 0.0125\n set susceptibility = 1\nend\n";
  const Scene unmagnetised = read_scene_from_string(cylinder);
  EXPECT_TRUE(unmagnetised.sph.transport_velocity);
  EXPECT_EQ(unmagnetised.sph.background_pressure, 0.0);
  EXPECT_EQ(unmagnetised.sph.viscous_time_step_factor, 0.125);
  const Scene chain = read_scene_from_string(cylinder, {"Magnetics/Mason number=0.16"});
  EXPECT_EQ(chain.sph.viscous_time_step_factor, 0.0625);
  const Scene fixed =
      read_scene_from_string(cylinder, {"Magnetics/Mason number=0.16", "Particles/fixed=true"});
  EXPECT_EQ(fixed.sph.viscous_time_step_factor, 0.125);
  const Scene chosen = read_scene_from_string(
      cylinder, {"Magnetics/Mason number=0.16", "SPH/viscous time step factor=0.1"});
  EXPECT_EQ(chosen.sph.viscous_time_step_factor, 0.1);
  // The former model on request: background pressure 0.05 rho c^2 in the equation of state.
  const Scene former = read_scene_from_string(cylinder, {"SPH/transport velocity=off"});
  EXPECT_FALSE(former.sph.transport_velocity);
  EXPECT_EQ(former.sph.background_pressure, 0.05);
}

// The transport pressure p_t = rho c_flow^2 follows the flow, not the cylinders' magnetic
// loads: a load that raises c (Morris' body-force condition) leaves p_t alone.
TEST(Scene, TransportPressureFollowsTheFlowNotTheMagneticLoad) {
  const Scene scene = read_scene_from_string(
      "subsection Particles\n set centers = 0.005, 0.0125\n set susceptibility = 1\nend\n"
      "subsection SPH\n set particles per radius = 3\nend\n");
  const double light_load = 0, heavy_load = 1e3; // magnetic force per cylinder mass [m/s^2]
  const ChannelFlow light = build_channel_flow(scene, light_load);
  const ChannelFlow heavy = build_channel_flow(scene, heavy_load);
  EXPECT_GT(heavy.speed_of_sound, 3 * light.speed_of_sound);
  EXPECT_DOUBLE_EQ(heavy.transport_speed_of_sound, light.speed_of_sound);
  const double p_light = light.solver->fluid().transport_pressure;
  EXPECT_DOUBLE_EQ(heavy.solver->fluid().transport_pressure, p_light);
  EXPECT_NEAR(p_light, scene.fluid.density * std::pow(light.speed_of_sound, 2), 1e-12 * p_light);
}

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read_scene_from_string(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(Scene, BadInputNamesTheParameter) {
  EXPECT_NE(error_of("", {"Fluid/viscosity=-1"}).find("Fluid/viscosity"), std::string::npos);
  EXPECT_NE(error_of("", {"Fluid/density=0"}).find("Fluid/density"), std::string::npos);
  EXPECT_NE(error_of("", {"Fluid/viscosty=1"}).find("Fluid/viscosty"), std::string::npos);
  EXPECT_NE(error_of("subsection Fluid\n set viscosty = 1\nend\n").find("viscosty"),
            std::string::npos);
  EXPECT_NE(error_of("", {"SPH/particle spacing=-1"}).find("SPH/particle spacing"),
            std::string::npos);
  EXPECT_NE(error_of("", {"Flow/angular frequency=0"}).find("Flow/angular frequency"),
            std::string::npos);
  EXPECT_NE(error_of("", {"Particles/centers=0.005,0.0125", "Particles/susceptibility=-1"})
                .find("Particles/susceptibility"),
            std::string::npos);
  EXPECT_NE(error_of("", {"Particles/centers=0.005,0.0125; 0.005,0.0130"}).find("overlap"),
            std::string::npos);
  EXPECT_NE(error_of("", {"Particles/centers=0.005,0.0005"}).find("wall"), std::string::npos);
  EXPECT_NE(error_of("", {"Particles/centers=0.02,0.0125"}).find("outside"), std::string::npos);
  EXPECT_NE(error_of("", {"Domain/height=3 Pa"}).find("Domain/height"), std::string::npos);
  EXPECT_NE(error_of("", {"SPH/viscous step=semi"}).find("viscous step"), std::string::npos);
  // Crank-Nicolson: without free cylinders only
  EXPECT_NE(error_of("", {"Particles/centers=0.005,0.0125", "SPH/viscous step=crank-nicolson"})
                .find("SPH/viscous step"),
            std::string::npos);
  EXPECT_EQ(error_of("", {"Particles/centers=0.005,0.0125", "Particles/fixed=true",
                          "SPH/viscous step=crank-nicolson"}),
            "");
  EXPECT_EQ(error_of("", {"SPH/viscous step=crank-nicolson"}), "");
  // ... or with the bodies solved with the fluid, which needs an implicit viscous step
  EXPECT_EQ(error_of("", {"Particles/centers=0.005,0.0125", "SPH/viscous step=crank-nicolson",
                          "SPH/body coupling=monolithic"}),
            "");
  EXPECT_NE(error_of("", {"SPH/body coupling=monolithic"}).find("SPH/body coupling"),
            std::string::npos);
  EXPECT_NE(error_of("", {"SPH/body coupling=joint"}).find("body coupling"), std::string::npos);
  // the projection needs an implicit viscous step, and a sane pressure tolerance
  EXPECT_NE(error_of("", {"SPH/pressure step=projection"}).find("SPH/pressure step"),
            std::string::npos);
  EXPECT_EQ(error_of("", {"SPH/pressure step=projection", "SPH/viscous step=implicit"}), "");
  EXPECT_NE(error_of("", {"SPH/pressure step=projection", "SPH/viscous step=implicit",
                          "SPH/pressure tolerance=0"})
                .find("SPH/pressure tolerance"),
            std::string::npos);
  // the summed density belongs to the equation of state; the projection's is rho0
  EXPECT_EQ(error_of("", {"SPH/density=summation"}), "");
  EXPECT_NE(error_of("", {"SPH/pressure step=projection", "SPH/viscous step=implicit",
                          "SPH/density=summation"})
                .find("SPH/density"),
            std::string::npos);
  EXPECT_NE(error_of("", {"SPH/pressure step=projection", "SPH/viscous step=implicit",
                          "SPH/pressure density relaxation=2"})
                .find("pressure density relaxation"),
            std::string::npos);
  EXPECT_NE(error_of("", {"SPH/transport shift time=1 s"}).find("transport shift time"),
            std::string::npos);
  EXPECT_NE(
      error_of("", {"SPH/implicit viscous tolerance=0"}).find("SPH/implicit viscous tolerance"),
      std::string::npos);
  EXPECT_NE(error_of("", {"Lubrication/cutoff=-1"}).find("Lubrication/cutoff"), std::string::npos);
  EXPECT_NE(error_of("", {"Lubrication/cutoff=0.5", "Lubrication/minimum gap=0.5"})
                .find("Lubrication/minimum gap"),
            std::string::npos);
  EXPECT_NE(error_of("", {"Lubrication/cutoff=2 Pa"}).find("Lubrication/cutoff"),
            std::string::npos);
  // Every message is one line.
  EXPECT_EQ(error_of("subsection Fluid\n set viscosty = 1\nend\n").find('\n'), std::string::npos);
}

TEST(Scene, ReferenceSigmaStarIsAListOfMasonNumbersAndValues) {
  const Scene scene =
      read_scene_from_string("", {"Rheology/reference sigma star=0.16: 2.704; 0.016: 3.921",
                                  "Rheology/reference source=Kang et al. (2012)"});
  ASSERT_EQ(scene.rheology.reference_sigma_star.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.rheology.reference_sigma_star[0][0], 0.16);
  EXPECT_DOUBLE_EQ(scene.rheology.reference_sigma_star[0][1], 2.704);
  EXPECT_DOUBLE_EQ(scene.rheology.reference_sigma_star[1][0], 0.016);
  EXPECT_DOUBLE_EQ(scene.rheology.reference_sigma_star[1][1], 3.921);
  EXPECT_EQ(scene.rheology.reference_source, "Kang et al. (2012)");
  EXPECT_TRUE(read_scene_from_string("").rheology.reference_sigma_star.empty());
  EXPECT_NE(error_of("", {"Rheology/reference sigma star=0.16 2.704"})
                .find("Rheology/reference sigma star"),
            std::string::npos);
}

// The reference a run compares with is the list's value at the scene's own Mason number
// (which the scene turns into H0 and back), and none at a Mason number the list lacks.
TEST(Scene, ReferenceSigmaStarIsTheValueAtTheScenesMasonNumber) {
  auto reference_at = [](const std::string& mason) {
    return read_scene_from_string("", {"Particles/chain cylinders=2",
                                       "Rheology/reference sigma star=0.16: 2.704; 0.016: 3.921",
                                       "Magnetics/Mason number=" + mason})
        .reference_sigma_star();
  };
  EXPECT_DOUBLE_EQ(reference_at("0.016"), 3.921);
  EXPECT_DOUBLE_EQ(reference_at("0.16"), 2.704);
  EXPECT_TRUE(std::isnan(reference_at("0.14")));
  EXPECT_TRUE(std::isnan(reference_at("inf")));
}

TEST(Scene, ANonNumberForATypedEntryIsAOneLineErrorNamingIt) {
  // --set names the section and the entry; a file names the entry and its line.
  const std::string set = error_of("", {"SPH/CFL number=fast"});
  EXPECT_NE(set.find("SPH/CFL number"), std::string::npos) << set;
  EXPECT_NE(set.find("fast"), std::string::npos) << set;
  EXPECT_EQ(set.find('\n'), std::string::npos) << set;
  const std::string file = error_of("subsection SPH\n  set CFL number = fast\nend\n");
  EXPECT_NE(file.find("CFL number"), std::string::npos) << file;
  EXPECT_NE(file.find("Line <2>"), std::string::npos) << file;
  EXPECT_EQ(file.find('\n'), std::string::npos) << file;
  // Outside the pattern's bounds, or not a whole number where a count is asked for.
  for (const std::string bad :
       {"SPH/CFL number=2", "SPH/threads=1.5", "Time/max steps=-1", "Particles/chain cylinders=two",
        "Magnetics/FE/degree=7", "Contact/walls=maybe"}) {
    const std::string parameter = bad.substr(0, bad.find('='));
    EXPECT_NE(error_of("", {bad}).find(parameter), std::string::npos) << bad;
  }
}

TEST(Scene, DeclaredDefaultsAreTheSettingsDefaults) {
  // Most defaults are declared from the settings structs; this covers the ones written as
  // text ("2 pi", "4e-7 pi", "600 s", the selections) and the derived ones.
  const Scene read = read_scene_from_string("");
  const Scene built;
  EXPECT_EQ(read.domain.type, built.domain.type);
  EXPECT_EQ(read.domain.length, built.domain.length);
  EXPECT_EQ(read.domain.height, built.domain.height);
  EXPECT_EQ(read.fluid.density, built.fluid.density);
  EXPECT_EQ(read.fluid.viscosity, built.fluid.viscosity);
  EXPECT_EQ(read.flow.mode, built.flow.mode);
  EXPECT_EQ(read.flow.shear_rate_amplitude, built.flow.shear_rate_amplitude);
  EXPECT_EQ(read.flow.angular_frequency, built.flow.angular_frequency);
  EXPECT_EQ(read.flow.initial_velocity, built.flow.initial_velocity);
  EXPECT_EQ(read.flow.body_force, built.flow.body_force);
  EXPECT_EQ(read.particles.radius, built.particles.radius);
  EXPECT_EQ(read.particles.density, built.particles.density);
  EXPECT_EQ(read.contact.range_in_spacings, built.contact.range_in_spacings);
  EXPECT_EQ(read.lubrication.minimum_gap_in_spacings, built.lubrication.minimum_gap_in_spacings);
  EXPECT_EQ(read.magnetics.solver, built.magnetics.solver);
  EXPECT_EQ(read.magnetics.vacuum_permeability, built.magnetics.vacuum_permeability);
  EXPECT_EQ(read.magnetics.wall_condition, built.magnetics.wall_condition);
  EXPECT_EQ(read.magnetics.resolve_distance, built.magnetics.resolve_distance);
  EXPECT_EQ(read.magnetics.sph_formulation, built.magnetics.sph_formulation);
  const SPHSettings& s = read.sph;
  EXPECT_EQ(s.particles_per_radius, built.sph.particles_per_radius);
  EXPECT_EQ(s.kernel, built.sph.kernel);
  EXPECT_EQ(s.background_pressure, built.sph.background_pressure);
  EXPECT_EQ(s.transport_velocity, built.sph.transport_velocity);
  EXPECT_EQ(s.transport_shift_explicit_step, built.sph.transport_shift_explicit_step);
  EXPECT_EQ(s.viscous_time_step_factor, built.sph.viscous_time_step_factor);
  EXPECT_EQ(s.corrected_viscosity, built.sph.corrected_viscosity);
  EXPECT_EQ(s.viscous_step(), built.sph.viscous_step());
  EXPECT_EQ(s.implicit_viscous_two_level, built.sph.implicit_viscous_two_level);
  EXPECT_EQ(s.monolithic_body_coupling, built.sph.monolithic_body_coupling);
  EXPECT_EQ(s.projection, built.sph.projection);
  EXPECT_EQ(s.projection_preconditioner, built.sph.projection_preconditioner);
  EXPECT_EQ(s.projection_incremental, built.sph.projection_incremental);
  EXPECT_EQ(read.time.periods, built.time.periods);
  EXPECT_EQ(read.rheology.steady_tolerance, built.rheology.steady_tolerance);
  EXPECT_EQ(read.output.checkpoint_interval, built.output.checkpoint_interval);
  EXPECT_EQ(read.fe.degree, built.fe.degree);
  EXPECT_EQ(read.fe.linear_solver, built.fe.linear_solver);
  EXPECT_EQ(read.fe.free_space_boundary, built.fe.free_space_boundary);
  EXPECT_EQ(read.fe.force_formula, built.fe.force_formula);
  EXPECT_EQ(read.fe.solver_tolerance, built.fe.solver_tolerance);
}

TEST(Scene, DefaultTextIsHowACaseFileWritesTheNumber) {
  EXPECT_EQ(default_text(0.25), "0.25");
  EXPECT_EQ(default_text(18.75), "18.75");
  EXPECT_EQ(default_text(1000.0), "1000");
  EXPECT_EQ(default_text(0.0), "0");
  EXPECT_EQ(default_text(0.00125), "0.00125");
  EXPECT_EQ(default_text(0.005), "0.005");
  EXPECT_EQ(default_text(0.01), "0.01");
  EXPECT_EQ(default_text(1e-3), "1e-3");
  EXPECT_EQ(default_text(1e-10), "1e-10");
  EXPECT_EQ(default_text(true), "true");
}
