// Checkpoint and restart: a run stopped after a checkpoint and resumed ends with exactly
// the uninterrupted run's result and output files.
#include "src/input/scene.h"
#include "src/run/checkpoint.h"
#include "src/run/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace magchain;

namespace {

const char* pair_scene = R"(
subsection Domain
  set length = 0.01
  set height = 0.01
end
subsection Fluid
  set viscosity = 1
  set particle Reynolds number = 0.05
end
subsection Flow
  set mode = steady
  set shear rate amplitude = 1
end
subsection Particles
  set radius = 0.00125
  set centers = 0.005, 0.0035; 0.0052, 0.0065
  set susceptibility = 1
end
subsection Magnetics
  set solver = sph
  set Mason number = 0.1
  set re-solve distance = 4e-3
end
subsection SPH
  set particles per radius = 4
end
subsection Time
  set end strain = 0.1
end
subsection Output
  set stress samples per period = 200
end
)";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The fields of each line of a CSV file.
std::vector<std::vector<std::string>> csv_fields(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::stringstream columns(line);
    for (std::string field; std::getline(columns, field, ',');)
      rows.back().push_back(field);
  }
  return rows;
}

// Attached to a run: a checkpoint every `every` steps, and at `kill_at` steps the run is
// abandoned like a killed process (no final outputs).
struct KillSwitch : RunObserver {
  struct Killed {};
  long every = 40, kill_at = 50;
  bool after_step(long step, double) override {
    if (step + 1 >= kill_at)
      throw Killed{};
    return (step + 1) % every == 0;
  }
};

// The pair scene with `settings` run whole in ROOT/whole, and again in ROOT/parts "killed" 10
// steps after its checkpoint at step 40 and resumed from that checkpoint.
struct InterruptedRun {
  std::string whole, parts;
  RunResult reference, resumed;
  bool killed = false;
  Checkpoint checkpoint;
  Scene resumed_scene;
};

InterruptedRun run_whole_and_interrupted(const std::filesystem::path& root,
                                         const std::vector<std::string>& settings) {
  std::filesystem::remove_all(root);
  InterruptedRun run;
  run.whole = (root / "whole").string();
  run.parts = (root / "parts").string();
  auto in_directory = [&](const std::string& directory) {
    std::vector<std::string> overrides = settings;
    overrides.push_back("Output/directory=" + directory);
    return read_scene_from_string(pair_scene, overrides);
  };
  RunOptions options;
  options.print = false;
  run.reference = simulate(in_directory(run.whole), options);
  KillSwitch kill_switch;
  RunOptions killed = options;
  killed.observers = {&kill_switch};
  try {
    simulate(in_directory(run.parts), killed);
  } catch (const KillSwitch::Killed&) {
    run.killed = true;
  }
  run.checkpoint = read_checkpoint(run.parts);
  run.resumed_scene = read_scene_from_string(run.checkpoint.scene_text, run.checkpoint.overrides,
                                             run.checkpoint.scene_name);
  RunOptions resumed_options = options;
  resumed_options.resume = &run.checkpoint;
  run.resumed = simulate(run.resumed_scene, resumed_options);
  return run;
}

} // namespace

TEST(Checkpoint, ResumedRunEqualsTheUninterruptedOne) {
  const auto root = std::filesystem::temp_directory_path() / "magchain_checkpoint_test";
  const InterruptedRun run = run_whole_and_interrupted(root, {});
  const RunResult &reference = run.reference, &resumed = run.resumed;
  ASSERT_TRUE(reference.completed) << reference.failure;
  ASSERT_GT(reference.steps, 60);
  ASSERT_GT(reference.magnetic_solves, 2);
  EXPECT_TRUE(run.killed);
  EXPECT_EQ(run.checkpoint.loop.step, 40);
  ASSERT_TRUE(resumed.completed) << resumed.failure;

  EXPECT_EQ(resumed.steps, reference.steps);
  ASSERT_EQ(resumed.sigma_bottom.size(), reference.sigma_bottom.size());
  for (std::size_t k = 0; k < reference.sigma_bottom.size(); ++k) {
    EXPECT_EQ(resumed.sigma_bottom[k], reference.sigma_bottom[k]);
    EXPECT_EQ(resumed.sigma_top[k], reference.sigma_top[k]);
  }
  ASSERT_EQ(resumed.cylinders.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(resumed.cylinders[k].x, reference.cylinders[k].x);
    EXPECT_EQ(resumed.cylinders[k].y, reference.cylinders[k].y);
    EXPECT_EQ(resumed.cylinders[k].omega, reference.cylinders[k].omega);
  }
  EXPECT_EQ(resumed.magnetic_solves, reference.magnetic_solves);
  EXPECT_EQ(resumed.steady.sigma_star, reference.steady.sigma_star);
  // The output files too (rows written between checkpoint and kill are not duplicated).
  for (const char* file : {"stress.csv", "cylinders.csv", "chain.csv", "particles.xmf"})
    EXPECT_EQ(file_text(run.parts + "/" + file), file_text(run.whole + "/" + file)) << file;
  // the log of magnetic solves: one row per solve, the same but for the wall times
  const auto solve_log = [](const std::string& directory) {
    auto rows = csv_fields(directory + "/magnetic_solves.csv");
    for (auto& fields : rows)
      if (fields.size() > 4)
        fields.erase(fields.begin() + 4); // wall_time_s
    return rows;
  };
  const auto whole_log = solve_log(run.whole);
  ASSERT_EQ(whole_log.size(), static_cast<std::size_t>(reference.magnetic_solves + 1));
  EXPECT_EQ(whole_log[0],
            (std::vector<std::string>{"t", "solve", "remeshed", "amg_rebuilt", "error_indicator",
                                      "largest_force_change", "mesh_decision"}));
  EXPECT_EQ(solve_log(run.parts), whole_log);
  std::filesystem::remove_all(root);
}

// With FE magnetics the mesh a resumed run moves is regenerated where the interrupted run's
// was made (a moved mesh depends on that and the current centres only), so the resumed run
// takes the same mesh decisions and ends with the same result to the CG tolerance (1e-10
// of the right-hand side; before, it started from a fresh mesh at its first solve).
TEST(Checkpoint, ResumedFERunEqualsTheUninterruptedOne) {
  const auto root = std::filesystem::temp_directory_path() / "magchain_checkpoint_fe_test";
  // reuse limits low enough that the mesh is regenerated several times, so that the mesh of
  // the checkpoint was not made at the initial centres
  const InterruptedRun run = run_whole_and_interrupted(
      root, {"Magnetics/solver=fe", "Magnetics/re-solve distance=1e-3",
             "Magnetics/FE/reuse strain=0.02", "Magnetics/FE/reuse shear=0.02"});
  const RunResult &reference = run.reference, &resumed = run.resumed;
  ASSERT_TRUE(reference.completed) << reference.failure;
  ASSERT_EQ(run.checkpoint.loop.step, 40);
  ASSERT_FALSE(run.checkpoint.magnetic.mesh_origin.empty());
  ASSERT_TRUE(resumed.completed) << resumed.failure;

  EXPECT_EQ(resumed.magnetic_solves, reference.magnetic_solves);
  ASSERT_EQ(resumed.sigma_bottom.size(), reference.sigma_bottom.size());
  double scale = 0, difference = 0;
  for (std::size_t k = 0; k < reference.sigma_bottom.size(); ++k) {
    scale = std::max(scale, std::abs(reference.sigma_bottom[k]));
    difference =
        std::max(difference, std::abs(resumed.sigma_bottom[k] - reference.sigma_bottom[k]));
  }
  EXPECT_LT(difference, 1e-8 * scale);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(resumed.cylinders[k].x, reference.cylinders[k].x, 1e-12);
    EXPECT_NEAR(resumed.cylinders[k].y, reference.cylinders[k].y, 1e-12);
  }
  // the same mesh decisions, solve by solve (columns remeshed and mesh_decision)
  const auto decisions = [](const std::string& directory) {
    std::vector<std::string> rows;
    for (const auto& fields : csv_fields(directory + "/magnetic_solves.csv"))
      rows.push_back(fields.size() > 7 ? fields[2] + " " + fields[7] : "");
    return rows;
  };
  const auto whole_decisions = decisions(run.whole);
  EXPECT_EQ(decisions(run.parts), whole_decisions);
  const long reused =
      std::count_if(whole_decisions.begin(), whole_decisions.end(),
                    [](const std::string& d) { return d.rfind("0 reused", 0) == 0; });
  std::printf("FE resume: %ld solves, %ld on moved meshes, max |d sigma| / max |sigma| = %.3g\n",
              reference.magnetic_solves, reused, difference / scale);
  EXPECT_GT(reused, 2);
  // the mesh of the checkpoint was not made at the initial centres (else this test could not
  // tell a restored mesh from one made anew at the resumed run's first solve)
  EXPECT_NE(run.checkpoint.magnetic.mesh_origin, run.resumed_scene.particles.centers);
  std::filesystem::remove_all(root);
}

// The projection step carries its pressure p^n from step to step (incremental) and starts
// each solve from the last dp: both are in the checkpoint, so a resumed run is the same run.
// Two-level preconditioners: their coarse grids depend on the walls only.
TEST(Checkpoint, ResumedProjectionRunEqualsTheUninterruptedOne) {
  const auto root = std::filesystem::temp_directory_path() / "magchain_checkpoint_projection";
  const InterruptedRun run = run_whole_and_interrupted(
      root, {"SPH/viscous step=crank-nicolson", "SPH/pressure step=projection",
             "SPH/body coupling=monolithic", "Contact/implicit=true",
             "SPH/implicit viscous preconditioner=two-level",
             "SPH/pressure preconditioner=two-level", "Time/end strain=1.5"});
  const RunResult &reference = run.reference, &resumed = run.resumed;
  ASSERT_TRUE(reference.completed) << reference.failure;
  ASSERT_GT(reference.steps, 60);
  EXPECT_EQ(run.checkpoint.loop.step, 40);
  EXPECT_EQ(run.checkpoint.projection_pressure.size(), run.checkpoint.particles.size());
  ASSERT_TRUE(resumed.completed) << resumed.failure;
  ASSERT_EQ(resumed.sigma_bottom.size(), reference.sigma_bottom.size());
  for (std::size_t k = 0; k < reference.sigma_bottom.size(); ++k)
    EXPECT_EQ(resumed.sigma_bottom[k], reference.sigma_bottom[k]) << k;
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(resumed.cylinders[k].x, reference.cylinders[k].x);
  std::filesystem::remove_all(root);
}

// A checkpoint with one byte flipped at a quarter, half or three quarters of its length is
// refused (HDF5's checksums on every dataset and on the metadata), not resumed silently.
TEST(Checkpoint, CorruptedByteIsRefused) {
  const auto root = std::filesystem::temp_directory_path() / "magchain_checkpoint_corrupt";
  const InterruptedRun run = run_whole_and_interrupted(root, {});
  ASSERT_TRUE(run.killed);
  const std::string original = checkpoint_path(run.parts);
  const std::string text = file_text(original);
  ASSERT_GT(text.size(), 1000u);
  for (const double where : {0.25, 0.5, 0.75}) {
    const auto directory = root / ("flipped_" + std::to_string(int(100 * where)));
    std::filesystem::create_directories(directory);
    std::string flipped = text;
    flipped[static_cast<std::size_t>(where * flipped.size())] ^= 0x5a;
    std::ofstream(checkpoint_path(directory.string()), std::ios::binary) << flipped;
    EXPECT_THROW(read_checkpoint(directory.string()), InputError) << "byte at " << where;
  }
  EXPECT_NO_THROW(read_checkpoint(run.parts));
  std::filesystem::remove_all(root);
}

TEST(Checkpoint, MissingOrForeignCheckpointIsAnInputError) {
  const auto root = std::filesystem::temp_directory_path() / "magchain_checkpoint_missing";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  EXPECT_THROW(read_checkpoint(root.string()), InputError);
  std::ofstream(root / "checkpoint.h5") << "not a checkpoint";
  EXPECT_THROW(read_checkpoint(root.string()), InputError);
  std::filesystem::remove_all(root);
}
