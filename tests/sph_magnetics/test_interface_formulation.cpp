// The interface formulation of SPH magnetostatics (sph/magnetostatics.h, M6-M7,
// Magnetics/SPH formulation = interface): the exact interior field of a cylinder in a uniform
// field, a symmetric operator, equal and opposite forces for a symmetric pair at a gap of one
// particle spacing, and the pair force at that gap converging to the FE force.
#include "src/input/scene.h"
#include "src/magnetics/field_comparison.h"
#include "src/magnetics/magnetic_solver.h"
#include "src/magnetics/sph_magnetic_solver.h"

#include "tests/sph_magnetics/test_common.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace magchain;

namespace {

using namespace sph_magnetics_test;

std::string point(double x, double y) {
  return number(x) + "," + number(y);
}

// Channel L x H, cylinders at `centers`, a / dp = resolution, the interface formulation.
Scene interface_scene(double length, double height, const std::string& centers, double chi,
                      double resolution) {
  return read_scene_from_string(
      "",
      {"Domain/type=channel", "Domain/length=" + number(length), "Domain/height=" + number(height),
       "Particles/radius=" + number(a), "Particles/susceptibility=" + number(chi),
       "Particles/centers=" + centers, "Magnetics/solver=sph",
       "Magnetics/SPH formulation=interface", "Magnetics/applied field=" + number(field),
       "SPH/particles per radius=" + number(resolution)},
      "sph_interface");
}

// A pair along H0 at surface gap `gap`, symmetric about the centre of an 8a x 20a channel.
std::string vertical_pair(double gap) {
  const double cx = 4 * a, cy = 10 * a, d = a + 0.5 * gap;
  return point(cx, cy - d) + "; " + point(cx, cy + d);
}

} // namespace

// One cylinder in a wide channel (20 a x 20 a): inside, the exact 2D field is uniform,
// H_in = 2 H0 / (2 + chi) e_y in free space (the walls and periodic images raise it by a few
// tenths of a per cent and keep it uniform to about 1e-4). Every particle of the cylinder
// carries the field of the harmonic fit (M7); with the consistent flux (M8) the field is
// uniform over the whole cylinder, surface layer included, and the same at both resolutions.
// F_x and the torque vanish by mirror symmetry.
TEST(SPHInterfaceFormulation, UniformFieldThroughOneCylinder) {
  const double side = 20 * a, chi = 1.0;
  const double exact = 2.0 * field / (2.0 + chi);
  std::vector<double> means;
  for (const double resolution : {12.5, 18.75}) {
    const Scene scene = interface_scene(side, side, point(0.5 * side, 0.5 * side), chi, resolution);
    SPHMagneticSolver solver(scene);
    const MagneticForceReport r = solver.compute(scene.particles.centers);
    EXPECT_EQ(r.method, "sph-interface");
    const auto& f = solver.last_field();
    double sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < f.x.size(); ++i)
      if (f.region[i] == 1) {
        sum += f.hy[i];
        ++count;
      }
    const double mean = sum / count;
    double spread = 0;
    for (std::size_t i = 0; i < f.x.size(); ++i)
      if (f.region[i] == 1)
        spread = std::max(spread, std::hypot(f.hx[i], f.hy[i] - mean));
    std::cout << "a/dp = " << resolution
              << ": mean H_y / H_in(free space) - 1 = " << mean / exact - 1
              << ", max |H - mean| / H_in = " << spread / exact << "\n";
    EXPECT_LT(std::abs(mean / exact - 1), 0.005);
    EXPECT_LT(spread, 1e-3 * exact);
    means.push_back(mean);
    const double scale = mu0 * field * field * a;
    EXPECT_LT(std::abs(r.loads[0].force_x), 1e-9 * scale);
    EXPECT_LT(std::abs(r.loads[0].torque), 1e-9 * scale * a);
  }
  EXPECT_LT(std::abs(means[1] - means[0]), 1e-4 * exact);
}

// One cylinder in the 8a x 20a channel, its centre a quarter spacing off the lattice's mirror
// line in x (the channel is periodic in x: the exact Fx is zero whatever the offset; Fy is
// zero by mirror symmetry about y = H/2). The lattice-dependent part of the pair fluxes
// across r = a acts like a lopsided cylinder and gives a self-force; with the consistent
// flux (M8) it stays below 3e-3 (dp/a)^2 mu0 H0^2 a (the gap-a pair force is 0.052
// mu0 H0^2 a at chi = 1), at chi = 1 and 100.
TEST(SPHInterfaceFormulation, LoneCylinderSelfForceFallsWithResolution) {
  const double length = 8 * a, height = 20 * a, scale = mu0 * field * field * a;
  for (const double chi : {1.0, 100.0})
    for (const double resolution : {6.0, 12.5, 18.75}) {
      if (chi > 1 && resolution > 12.5)
        continue;
      const double dp = a / resolution;
      const Scene scene = interface_scene(
          length, height, point(0.5 * length + 0.25 * dp, 0.5 * height), chi, resolution);
      SPHMagneticSolver solver(scene);
      const MagneticForceReport r = solver.compute(scene.particles.centers);
      const double fx = r.loads[0].force_x / scale, fy = r.loads[0].force_y / scale;
      const double bound = 3e-3 / (resolution * resolution);
      std::cout << "chi = " << chi << ", a/dp = " << resolution << ": Fx = " << fx
                << ", Fy = " << fy << " mu0 H0^2 a (bound " << bound << ")\n";
      EXPECT_LT(std::abs(fx), bound);
      EXPECT_LT(std::abs(fy), 1e-9);
    }
}

// A pair along H0 at a gap of one particle spacing, mirror-symmetric about the channel's
// mid-line (the lattice is too): F_1 = -F_2 to round-off, no x-force; the operator (M6) is
// symmetric (the segment i-j and j-i cross the same chords).
TEST(SPHInterfaceFormulation, SymmetricPairAtOneSpacing) {
  const double resolution = 18.75;
  const Scene scene =
      interface_scene(8 * a, 20 * a, vertical_pair(a / resolution), 1.0, resolution);
  SPHMagneticSolver solver(scene);
  const MagneticForceReport r = solver.compute(scene.particles.centers);
  ASSERT_EQ(r.loads.size(), 2u);
  const double f = std::abs(r.loads[0].force_y);
  EXPECT_GT(r.loads[0].force_y, 0.0); // the lower cylinder is pulled up
  EXPECT_NEAR(r.loads[0].force_y, -r.loads[1].force_y, 1e-6 * f);
  EXPECT_LT(std::abs(r.loads[0].force_x), 1e-6 * f);
  EXPECT_LT(solver.last_symmetry_defect(), 1e-12);
}

// The same pair (gap a/18.75, chi = 1): against the FE force of the same channel (Q3, mesh
// a/10 at the cylinders, 6 cells across the gap), the SPH force error falls from a/dp = 12.5
// to 18.75 and lies within 5 % there; the paper's formulation errs more at a/dp = 12.5.
TEST(SPHInterfaceFormulation, NarrowGapPairConvergesToFE) {
  const double gap = a / 18.75;
  Scene fe_scene = interface_scene(8 * a, 20 * a, vertical_pair(gap), 1.0, 12.5);
  fe_scene.fe.degree = 3;
  fe_scene.fe.cylinder_mesh_size = 0.1;
  fe_scene.fe.gap_cells = 6;
  const double fy_fe = create_magnetic_solver(MagneticSolverKind::fe, fe_scene)
                           ->compute(fe_scene.particles.centers)
                           .loads[0]
                           .force_y;
  ASSERT_GT(fy_fe, 0.0);
  std::vector<double> errors;
  for (const double resolution : {12.5, 18.75}) {
    const Scene scene = interface_scene(8 * a, 20 * a, vertical_pair(gap), 1.0, resolution);
    SPHMagneticSolver solver(scene);
    const double fy = solver.compute(scene.particles.centers).loads[0].force_y;
    errors.push_back(std::abs(fy - fy_fe) / fy_fe);
    std::cout << "a/dp = " << resolution << ": F_y = " << fy << " N/m, FE " << fy_fe
              << ", relative error " << errors.back() << "\n";
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[1], 0.05);
  Scene paper = interface_scene(8 * a, 20 * a, vertical_pair(gap), 1.0, 12.5);
  paper.magnetics.sph_formulation = SPHMagneticFormulation::paper;
  SPHMagneticSolver paper_solver(paper);
  const double fy_paper = paper_solver.compute(paper.particles.centers).loads[0].force_y;
  std::cout << "paper's formulation at a/dp = 12.5: relative error "
            << std::abs(fy_paper - fy_fe) / fy_fe << "\n";
  EXPECT_GT(std::abs(fy_paper - fy_fe) / fy_fe, errors[0]);
}

// Three cylinders along H0 at gaps of one spacing (a/dp = 12.5, gap a/12.5, chi = 1) in a
// 6a x 12a channel, fields against the Q2 FE (magchain fields). In the gaps (fluid samples
// within one spacing of two surfaces) the paper's formulation is off by a large fraction of
// H0 (a single row of fluid particles: a degenerate M2 stencil); the interface formulation
// takes the field there from the interface conditions (measured 2.2 % of H0, the paper's
// formulation 31 %) and must agree with FE to 3 % of H0.
TEST(SPHInterfaceFormulation, FieldInOneSpacingGapsMatchesFE) {
  const double dp = a / 12.5, pitch = 2 * a + dp;
  std::vector<std::array<double, 2>> c3;
  std::string centers;
  for (int k = -1; k <= 1; ++k) {
    c3.push_back({3 * a, 6 * a + k * pitch});
    centers += (centers.empty() ? "" : "; ") + point(c3.back()[0], c3.back()[1]);
  }
  FieldComparisonOptions options;
  options.grid_points_per_radius = 8;
  double in_gaps[2] = {0, 0}, fluid_l2[2] = {0, 0};
  for (const auto formulation :
       {SPHMagneticFormulation::paper, SPHMagneticFormulation::interface}) {
    Scene scene = interface_scene(6 * a, 12 * a, centers, 1.0, 12.5);
    scene.magnetics.sph_formulation = formulation;
    const FieldComparison c = compare_fields(scene, options);
    const bool interface = formulation == SPHMagneticFormulation::interface;
    int samples = 0;
    for (const auto& q : c.grid.samples) {
      int close = 0;
      for (const auto& center : c3)
        close += std::hypot(q.x - center[0], q.y - center[1]) - a < dp;
      if (q.region != 0 || close < 2)
        continue;
      ASSERT_TRUE(q.valid);
      ++samples;
      in_gaps[interface] =
          std::max(in_gaps[interface], std::hypot(q.sph_hx - q.fe_hx, q.sph_hy - q.fe_hy) / field);
    }
    EXPECT_GT(samples, 4);
    fluid_l2[interface] = c.find("grid", "fluid").l2[0];
    std::cout << (interface ? "interface" : "paper") << ": max |dH| / H0 in the gaps "
              << in_gaps[interface] << " (" << samples << " samples), fluid L2 "
              << fluid_l2[interface] << ", force difference " << c.force_difference << "\n";
  }
  EXPECT_LT(in_gaps[1], 0.03);
  EXPECT_GT(in_gaps[0], 0.1);
  EXPECT_LT(fluid_l2[1], fluid_l2[0]);
}
