// The user surface: conflicting settings refused naming both, a non-number for a typed entry,
// every case and sweep in cases/ read, the resource guard before allocation, an unwritable
// --output, and the progress lines of the verification runner.
#include "src/cli/sweep_spec.h"
#include "src/input/resources.h"
#include "src/input/scene.h"
#include "src/input/setting_conflicts.h"
#include "src/run/channel_flow.h"
#include "tests/command_line.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

using namespace magchain;

namespace {

const std::string cases_dir = std::string(MAGCHAIN_SOURCE_DIR) + "/cases/";
const std::string newtonian = cases_dir + "newtonian_saos.prm"; // sets Re and dp
const std::string chain = cases_dir + "saos_chain9.prm";        // sets Re_p, Mn and a/dp

// The InputError message of reading `file` with `overrides`; "" if it reads.
std::string error_of(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    read_scene(file, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using magchain::test::Outcome;
using magchain::test::run;

} // namespace

TEST(SettingConflicts, ASetOfADecidedSettingIsRefusedNamingBothWhileItsDeciderIsActive) {
  struct Conflict {
    std::string file;
    std::vector<std::string> overrides;
    std::string decided, deciding;
  };
  const std::vector<Conflict> conflicts = {
      {newtonian, {"Fluid/density=4000"}, "Fluid/density", "Fluid/Reynolds number"},
      {chain, {"Fluid/density=4000"}, "Fluid/density", "Fluid/particle Reynolds number"},
      {chain,
       {"Magnetics/applied field=1000"},
       "Magnetics/applied field",
       "Magnetics/Mason number"},
      {chain,
       {"Magnetics/Mason number=inf", "Magnetics/applied field=1000"},
       "Magnetics/applied field",
       "Magnetics/Mason number"},
      {newtonian,
       {"SPH/particles per radius=4"},
       "SPH/particles per radius",
       "SPH/particle spacing"},
      {newtonian,
       {"SPH/speed of sound=1", "SPH/density variation=0.02"},
       "SPH/density variation",
       "SPH/speed of sound"},
      {newtonian, {"Time/end time=1 s", "Time/periods=2"}, "Time/periods", "Time/end time"},
      {newtonian, {"Time/end strain=2", "Time/end time=1"}, "Time/end strain", "Time/end time"},
      // the deciding one from another --set, in either order; spaces around '/' and '='
      {newtonian,
       {"Fluid / density = 4000", "Fluid/Reynolds number=0", "Fluid/Reynolds number=2"},
       "Fluid/density",
       "Fluid/Reynolds number"},
  };
  for (const auto& c : conflicts) {
    const std::string message = error_of(c.file, c.overrides);
    EXPECT_NE(message.find("--set " + c.decided), std::string::npos) << message;
    EXPECT_NE(message.find(c.deciding + " = "), std::string::npos) << message;
    EXPECT_NE(message.find("--set \"" + c.deciding + "=0\""), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // Every pair of the table is exercised above.
  for (const auto& pair : deciding_settings()) {
    bool tested = false;
    for (const auto& c : conflicts)
      tested |= c.decided == pair.decided && c.deciding == pair.deciding;
    EXPECT_TRUE(tested) << pair.decided << " / " << pair.deciding;
  }
}

TEST(SettingConflicts, TheDecidedSettingIsUsedOnceItsDeciderIsTurnedOff) {
  const Scene rho = read_scene(newtonian, {"Fluid/density=4000", "Fluid/Reynolds number=0"});
  EXPECT_DOUBLE_EQ(rho.fluid.density, 4000);
  // Re = rho gdot0 H^2 / eta0 with the user's density.
  EXPECT_NEAR(rho.dimensionless().reynolds,
              4000 * rho.flow.shear_rate_amplitude * std::pow(rho.domain.height, 2) /
                  rho.fluid.viscosity,
              1e-9);
  const Scene field =
      read_scene(chain, {"Magnetics/Mason number=0", "Magnetics/applied field=1000"});
  EXPECT_DOUBLE_EQ(field.magnetics.applied_field, 1000);
  const Scene resolution =
      read_scene(newtonian, {"SPH/particle spacing=0", "SPH/particles per radius=4"});
  EXPECT_DOUBLE_EQ(resolution.particle_spacing(), resolution.particles.radius / 4);
  // The deciding setting itself may always be given: Re sets the file's density aside.
  const Scene reynolds = read_scene(newtonian, {"Fluid/Reynolds number=5"});
  EXPECT_NEAR(reynolds.dimensionless().reynolds, 5.0, 1e-12);
}

TEST(SettingConflicts, CommandLineExitsWith2AndOneLine) {
  const Outcome outcome = run("run " + newtonian + " --set \"Fluid/density=4000\"");
  EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("Fluid/density"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("Fluid/Reynolds number"), std::string::npos) << outcome.output;
  EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
}

TEST(TypedParameters, ANonNumberOnTheCommandLineExitsWith2AndOneLine) {
  const Outcome outcome = run("run " + newtonian + " --set \"SPH/CFL number=fast\"");
  EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("SPH/CFL number"), std::string::npos) << outcome.output;
  EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
}

TEST(TypedParameters, EveryCaseFileAndSweepCaseReads) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cases_dir)) {
    const std::string path = entry.path().string();
    if (entry.path().extension() == ".prm") {
      EXPECT_EQ(error_of(path, {}), "") << path;
      ++files;
    } else if (entry.path().extension() == ".sweep") {
      EXPECT_NO_THROW({
        const SweepSpec spec = read_sweep(path);
        validate_sweep(spec, expand_sweep(spec));
      }) << path;
      ++files;
    }
  }
  EXPECT_GT(files, 10);
}

TEST(ResourceGuard, TheEstimatedParticleCountIsTheLatticeBuilt) {
  // The estimate is made before allocation; the lattice itself is the check.
  for (const auto& [file, overrides] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {newtonian, {"SPH/particle spacing=0.00025"}},
           {chain, {"SPH/particles per radius=4"}},
           {chain, {"SPH/particles per radius=8", "SPH/kernel=quintic spline"}}}) {
    const Scene scene = read_scene(file, overrides);
    const ResourceEstimate estimate = estimate_resources(scene);
    const double built = static_cast<double>(build_channel_flow(scene).solver->particles().size());
    EXPECT_NEAR(estimate.particles, built, 0.03 * built) << file;
    EXPECT_GT(estimate.bytes, 0.0);
  }
}

TEST(ResourceGuard, AScenePastTheMemoryIsAnInputErrorWithTheCountAndTheEstimate) {
  const Scene scene = read_scene(newtonian, {"SPH/particle spacing=0.00025"});
  EXPECT_NO_THROW(check_resources(scene, 1e12));
  try {
    check_resources(scene, 1e6);
    ADD_FAILURE() << "1 MB accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("SPH/particle spacing", 0), 0u) << message;
    EXPECT_NE(message.find("SPH particles"), std::string::npos) << message;
    EXPECT_NE(message.find("GiB"), std::string::npos) << message;
  }
  EXPECT_GT(physical_memory_bytes(), 1e8);
  // Past the 32-bit particle indices, whatever the memory.
  Scene huge = scene; // read_scene itself refuses it on this machine's memory
  huge.sph.particle_spacing = 1e-7;
  try {
    check_resources(huge, 1e30);
    ADD_FAILURE() << "6e9 particles accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2^32"), std::string::npos) << e.what();
  }
  const Outcome outcome = run("run " + newtonian + " --set \"SPH/particle spacing=1e-9\"");
  EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("1.25e+14 SPH particles"), std::string::npos) << outcome.output;
  EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
}

TEST(OutputOption, AnUnwritableOutputIsExit2NamingTheOption) {
  const auto file = std::filesystem::temp_directory_path() / "magchain_output_is_a_file";
  std::ofstream(file) << "x";
  const Outcome outcome = run("run " + newtonian + " --output " + (file / "run").string() +
                              " --set \"Time/periods=1\"");
  EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
  EXPECT_NE(outcome.output.find("--output " + (file / "run").string()), std::string::npos)
      << outcome.output;
  EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
  const Outcome fields = run("fields " + newtonian + " --output " + (file / "fields").string());
  EXPECT_EQ(fields.exit_code, 2) << fields.output;
  EXPECT_NE(fields.output.find("--output"), std::string::npos) << fields.output;
  std::filesystem::remove(file);
}
