// The FE-versus-SPH field comparison (src/magnetics/field_comparison.h) and the H0^2 scaling of the
// magnetic forces of both solvers (F = oint T n ds with T quadratic in H, H linear in H0).
#include "src/input/scene.h"
#include "src/magnetics/field_comparison.h"
#include "src/magnetics/magnetic_solver.h"

#include "tests/sph_magnetics/test_common.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <vector>

using namespace magchain;

namespace {

using namespace sph_magnetics_test;

// Channel 5 mm x 10 mm (periodic in x), Q2 FE, a / dp = resolution.
Scene channel_scene(const std::string& centers, double chi, double resolution,
                    double applied_field = field) {
  std::vector<std::string> set = {"Domain/type=channel",
                                  "Domain/length=0.005",
                                  "Domain/height=0.01",
                                  "Particles/radius=" + number(a),
                                  "Particles/susceptibility=" + number(chi),
                                  "Magnetics/applied field=" + number(applied_field),
                                  "SPH/particles per radius=" + number(resolution)};
  if (!centers.empty())
    set.push_back("Particles/centers=" + centers);
  return read_scene_from_string("", set, "field_comparison");
}

int run_binary(const std::string& arguments) {
  const std::string command = std::string(MAGCHAIN_BINARY) + " " + arguments + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

// No cylinders: phi = H0 y is exact for both discretisations (linear FE space; SPH lattice
// symmetric about every particle, renormalised gradient exact for linear phi), so both fields
// equal H0 e_y at every grid point and particle, and so does their difference vanish.
TEST(FieldComparison, NoCylindersBothFieldsAreTheUniformField) {
  const Scene scene = channel_scene("", 1.0, 6.0);
  FieldComparisonOptions options;
  options.grid_points_per_radius = 4;
  const FieldComparison c = compare_fields(scene, options);
  ASSERT_EQ(c.grid.samples.size(), c.grid.nx * c.grid.ny);
  ASSERT_GT(c.grid.samples.size(), 100u);
  ASSERT_GT(c.particles.samples.size(), 500u);
  for (const auto* set : {&c.grid, &c.particles})
    for (const auto& s : set->samples) {
      ASSERT_TRUE(s.valid);
      EXPECT_EQ(s.region, 0);
      EXPECT_NEAR(s.fe_hx, 0.0, 1e-8 * field);
      EXPECT_NEAR(s.fe_hy, field, 1e-8 * field);
      EXPECT_NEAR(s.sph_hx, 0.0, 1e-7 * field);
      EXPECT_NEAR(s.sph_hy, field, 1e-7 * field);
    }
  const auto& fluid = c.find("grid", "fluid");
  EXPECT_EQ(fluid.samples, c.grid.samples.size());
  EXPECT_LT(fluid.max[0], 1e-7);
  EXPECT_EQ(c.find("grid", "cylinders").samples, 0u);
}

// One centred cylinder (chi = 1): every sample keeps its side of the surface, the field
// difference is small and the fluid L2 norm falls with a/dp; both forces vanish by symmetry.
TEST(FieldComparison, OneCylinderDifferenceIsSmallAndFallsWithResolution) {
  FieldComparisonOptions options;
  options.grid_points_per_radius = 6;
  double previous = 0;
  for (const double resolution : {6.0, 18.0}) {
    const Scene scene = channel_scene("0.0025,0.005", 1.0, resolution);
    const FieldComparison c = compare_fields(scene, options);
    const auto& fluid = c.find("grid", "fluid");
    const auto& cylinder = c.find("grid", "cylinders");
    EXPECT_EQ(fluid.missing + cylinder.missing, 0u);
    EXPECT_GT(cylinder.samples, 100u);
    // interior field of a cylinder in a wide channel: close to 2 H0 / (2 + chi) e_y
    double interior = 0;
    std::size_t n = 0;
    for (const auto& s : c.grid.samples)
      if (s.region == 1 && s.surface_distance > 0.5 * a) {
        interior += s.fe_hy;
        ++n;
      }
    ASSERT_GT(n, 10u);
    EXPECT_NEAR(interior / n, 2.0 / 3.0 * field, 0.02 * field);
    EXPECT_LT(fluid.l2[0], 0.02);
    EXPECT_LT(cylinder.l2[0], 0.025);
    EXPECT_LT(c.find("grid", "fluid bulk").l2[0], 5e-3);
    EXPECT_LT(c.find("particles", "fluid bulk").l2[0], 5e-3);
    if (previous > 0) {
      EXPECT_LT(fluid.l2[0], 0.5 * previous) << "a/dp " << resolution;
    }
    previous = fluid.l2[0];
    const double scale = mu0 * field * field * a;
    for (const auto& loads : {c.fe_loads, c.sph_loads})
      EXPECT_LT(std::hypot(loads[0].force_x, loads[0].force_y), 1e-3 * scale);
  }
}

// The files of the command: both VTU files and the norms; bad --grid is an input error.
TEST(FieldComparison, CommandWritesFilesAndRejectsBadGrid) {
  const std::string dir = ::testing::TempDir() + "/magchain_fields";
  std::filesystem::remove_all(dir);
  const std::string scene = "/dev/null --set Domain/length=0.005 --set Domain/height=0.01 "
                            "--set Particles/centers=0.0025,0.005 --set "
                            "\"SPH/particles per radius=4\" --set \"Magnetics/applied field=1000\"";
  EXPECT_EQ(run_binary("fields " + scene + " --grid 3 --output " + dir), 0);
  for (const char* file : {"fields_grid.vtu", "fields_grid.csv", "fields_particles.vtu",
                           "fields_particles.csv", "field_norms.csv", "force_differences.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  std::ifstream norms(dir + "/field_norms.csv");
  std::string header;
  std::getline(norms, header);
  EXPECT_EQ(header.rfind("sample_set,region,samples,missing,l2_dH,max_dH", 0), 0u);
  EXPECT_EQ(run_binary("fields " + scene + " --grid 0"), 2);
  EXPECT_EQ(run_binary("fields " + scene + " --grid x"), 2);
  std::filesystem::remove_all(dir);
}

// Forces scale exactly with H0^2 for a fixed geometry: phi is linear in H0 (the wall
// potential H0 y is the only source, the CG tolerance is relative), T quadratic in H. An
// oblique pair has both force components and a torque-free but non-trivial load.
TEST(MagneticForces, ScaleWithAppliedFieldSquaredForBothSolvers) {
  const std::string pair = "0.0019,0.0035; 0.0031,0.0064";
  for (const auto kind : {MagneticSolverKind::fe, MagneticSolverKind::sph}) {
    std::vector<sph::Load> base;
    for (const double factor : {1.0, 3.0, 0.1}) {
      const Scene scene = channel_scene(pair, 1.0, 6.0, factor * field);
      auto solver = create_magnetic_solver(kind, scene);
      solver->set_report(false);
      const auto loads = solver->compute(scene.particles.centers).loads;
      if (base.empty()) {
        base = loads;
        ASSERT_GT(std::abs(base[0].force_x), 1e-3 * mu0 * field * field * a);
        ASSERT_GT(std::abs(base[0].force_y), 1e-3 * mu0 * field * field * a);
        continue;
      }
      for (std::size_t k = 0; k < loads.size(); ++k) {
        const double scale = factor * factor * std::hypot(base[k].force_x, base[k].force_y);
        EXPECT_NEAR(loads[k].force_x, factor * factor * base[k].force_x, 1e-9 * scale)
            << solver->name() << " cylinder " << k + 1 << " H0 x " << factor;
        EXPECT_NEAR(loads[k].force_y, factor * factor * base[k].force_y, 1e-9 * scale)
            << solver->name() << " cylinder " << k + 1 << " H0 x " << factor;
      }
    }
  }
}
