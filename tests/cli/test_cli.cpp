// The command-line contract: exit codes, one-line errors, and the files of a run.
#include "tests/command_line.h"
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

using magchain::test::Outcome;
using magchain::test::run;

const std::string newtonian_case = std::string(MAGCHAIN_SOURCE_DIR) + "/cases/newtonian_saos.prm";
// A coarse, short version of the case: H/dp = 10, L = 10 dp.
const std::string coarse = " --set \"SPH/particle spacing=0.0025\" --set \"Domain/length=0.025\"";

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST(CommandLine, BadInputGivesOneLineNamingTheParameterAndExitCode2) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set \"Fluid/viscosity=-1\"", "Fluid/viscosity"},
      {"--set \"Fluid/viscosity=1 m\"", "Fluid/viscosity"},
      {"--set \"Fluid/viscosty=1\"", "Fluid/viscosty"},
      {"--set \"SPH/particle spacing=0 m\" --set \"SPH/particles per radius=0\"",
       "SPH/particles per radius"},
      {"--set \"Particles/centers=0.001,0.0125; 0.002,0.0125\"", "overlap"},
      {"--set \"Particles/centers=0.001,0.0001\"", "wall"},
      {"--set \"Particles/centers=0.001,0.0125\" --set \"Particles/susceptibility=-1\"",
       "Particles/susceptibility"},
  };
  for (const auto& [arguments, expected] : cases) {
    const Outcome outcome = run("run " + newtonian_case + " " + arguments);
    EXPECT_EQ(outcome.exit_code, 2) << arguments << "\n" << outcome.output;
    EXPECT_NE(outcome.output.find(expected), std::string::npos) << outcome.output;
    EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
  }
  EXPECT_EQ(run("run /nonexistent.prm").exit_code, 2);
  EXPECT_EQ(run("run " + newtonian_case + " --bogus").exit_code, 2);
}

TEST(CommandLine, RunWritesSummaryStressAndSnapshots) {
  const auto directory = std::filesystem::temp_directory_path() / "magchain_cli_run";
  std::filesystem::remove_all(directory);
  const Outcome outcome = run("run " + newtonian_case + coarse +
                              " --set \"Time/periods=1\" --output " + directory.string());
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  const std::string summary = read_file(directory / "summary.json");
  for (const char* key :
       {"\"G_abs\"", "\"psi_deg\"", "\"G_storage\"", "\"G_loss\"", "\"eta_dynamic\"",
        "\"harmonics\"", "\"wall_time_s\"", "\"steps\"", "\"particles\"", "\"Re\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  const std::string stress = read_file(directory / "stress.csv");
  EXPECT_EQ(stress.rfind("t,strain,strain_rate,sigma_bottom,sigma_top\n", 0), 0u);
  EXPECT_GT(std::count(stress.begin(), stress.end(), '\n'), 300);
  EXPECT_TRUE(std::filesystem::exists(directory / "particles.h5"));
  EXPECT_NE(read_file(directory / "particles.xmf").find("Polyvertex"), std::string::npos);
}

TEST(CommandLine, UnstableRunStopsWithWhereAndWhenAndKeepsOutputs) {
  // An explicit viscous step four times the stable limit blows up within tens of steps.
  const auto directory = std::filesystem::temp_directory_path() / "magchain_cli_unstable";
  std::filesystem::remove_all(directory);
  const Outcome outcome =
      run("run " + newtonian_case + coarse +
          " --set \"SPH/viscous time step factor=0.5\" --output " + directory.string());
  EXPECT_EQ(outcome.exit_code, 3) << outcome.output;
  EXPECT_NE(outcome.output.find("unstable at t = "), std::string::npos) << outcome.output;
  const std::string summary = read_file(directory / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"unstable\""), std::string::npos) << summary;
  EXPECT_TRUE(std::filesystem::exists(directory / "stress.csv"));
  EXPECT_TRUE(std::filesystem::exists(directory / "particles.xmf"));
}

TEST(CommandLine, WindowsCommandGivesTheSteadyRunsSigmaStarHistory) {
  // A Newtonian fluid in steady shear from the linear profile: sigma* = 1 in every window
  // (to the coarse resolution's error), the same windows as summary.json's.
  const auto directory = std::filesystem::temp_directory_path() / "magchain_cli_windows";
  std::filesystem::remove_all(directory);
  const Outcome outcome =
      run("run " + newtonian_case + coarse +
          " --set Flow/mode=steady --set \"Time/end strain=1\" --output " + directory.string());
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  const Outcome windows = run("windows " + directory.string());
  ASSERT_EQ(windows.exit_code, 0) << windows.output;
  std::istringstream csv(windows.output);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("windows: 2 complete windows of 0.5 strain", 0), 0u) << line; // stderr
  std::getline(csv, line);
  EXPECT_EQ(line, "strain_begin,strain_end,sigma_star,change,samples");
  std::vector<double> sigma_star;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    double begin, end, value;
    char comma;
    row >> begin >> comma >> end >> comma >> value;
    EXPECT_NEAR(begin, 0.5 * sigma_star.size(), 1e-12) << line;
    sigma_star.push_back(value);
  }
  ASSERT_EQ(sigma_star.size(), 2u) << windows.output;
  for (double value : sigma_star)
    EXPECT_NEAR(value, 1.0, 0.05);
  const std::string summary = read_file(directory / "summary.json");
  const auto key = summary.find("\"sigma_star_windows\"");
  ASSERT_NE(key, std::string::npos) << summary;
  std::istringstream list(summary.substr(summary.find('[', key) + 1));
  for (double value : sigma_star) {
    double from_summary;
    char separator;
    list >> from_summary >> separator;
    EXPECT_NEAR(from_summary, value, 1e-5 * value);
  }
  // Quarter-strain windows: twice as many, also when the run's own window strain says so.
  const Outcome quarters = run("windows " + directory.string() + " --window 0.25");
  EXPECT_EQ(std::count(quarters.output.begin(), quarters.output.end(), '\n'), 6) << quarters.output;
  const std::string window_key = "\"sigma_star_window_strain\": 0.5";
  const auto window_entry = summary.find(window_key);
  ASSERT_NE(window_entry, std::string::npos) << summary;
  std::ofstream(directory / "summary.json")
      << summary.substr(0, window_entry) << "\"sigma_star_window_strain\": 0.25"
      << summary.substr(window_entry + window_key.size());
  const Outcome own = run("windows " + directory.string());
  EXPECT_EQ(std::count(own.output.begin(), own.output.end(), '\n'), 6) << own.output;
  // Bad input: one line, exit code 2, naming what is wrong.
  for (const auto& [arguments, expected] : std::vector<std::pair<std::string, std::string>>{
           {"windows " + directory.string() + " --window -1", "--window"},
           {"windows /nonexistent", "stress.csv"},
           {"windows " + directory.string() + " --viscosity x", "--viscosity"}}) {
    const Outcome bad = run(arguments);
    EXPECT_EQ(bad.exit_code, 2) << arguments << "\n" << bad.output;
    EXPECT_NE(bad.output.find(expected), std::string::npos) << bad.output;
    EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
  }
}

TEST(CommandLine, CylindersPulledIntoContactStopTheRunWithTheContactNamed) {
  // Two chi = 10 cylinders a/18.75 apart at Mn = 0.005 with a contact force 1e5 times too
  // weak: the attraction closes the gap within tens of steps, the FE mesh cannot be made,
  // and the run stops (exit 3) saying that the contact force did not hold the gap.
  const auto directory = std::filesystem::temp_directory_path() / "magchain_cli_contact";
  std::filesystem::remove_all(directory);
  const Outcome outcome =
      run("run " + std::string(MAGCHAIN_SOURCE_DIR) + "/cases/table1_chain8.prm" +
          " --set \"Particles/chain cylinders=2\" --set \"SPH/particles per radius=4\""
          " --set \"Magnetics/Mason number=0.005\" --set \"Particles/susceptibility=10\""
          " --set \"Contact/strength=0.001\" --set \"Time/end strain=0.2\""
          " --set \"SPH/viscous step=explicit\" --set \"SPH/body coupling=partitioned\" --output " +
          directory.string());
  EXPECT_EQ(outcome.exit_code, 3) << outcome.output;
  EXPECT_NE(outcome.output.find("the contact force did not hold them apart"), std::string::npos)
      << outcome.output;
  EXPECT_NE(read_file(directory / "summary.json").find("\"status\": \"unstable\""),
            std::string::npos);
}
