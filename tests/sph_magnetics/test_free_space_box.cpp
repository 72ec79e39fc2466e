// Free-space pairs in a square box (the box rows of `verify sph-vs-fe`): a cell of side B,
// periodic in x, phi = 0 and H0 B on the walls, the pair at its centre. Its forces differ from
// the free-space multipole forces by the field of the images of the induced dipoles (periodic
// copies and wall images), which falls like (a/B)^2 at the pair; the SPH force in the box
// follows the FE force of the same box.
#include "src/input/scene.h"
#include "src/magnetics/magnetic_solver.h"
#include "src/magnetics/sph_magnetic_solver.h"
#include "verification/reference/multipole.h"

#include "tests/sph_magnetics/test_common.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

using namespace magchain;

namespace {

using namespace sph_magnetics_test;

// Pair at surface gap `gap`, along H0 (parallel) or across it, centred in a box of side B.
Scene box_scene(double side, double gap, bool parallel, double chi, double resolution,
                int fe_degree = 2, double fe_mesh_size = 0.2) {
  const double c = 0.5 * side, d = a + 0.5 * gap;
  const std::string centers =
      parallel ? number(c) + "," + number(c - d) + "; " + number(c) + "," + number(c + d)
               : number(c - d) + "," + number(c) + "; " + number(c + d) + "," + number(c);
  return read_scene_from_string(
      "",
      {"Domain/type=channel", "Domain/length=" + number(side), "Domain/height=" + number(side),
       "Particles/radius=" + number(a), "Particles/susceptibility=" + number(chi),
       "Particles/centers=" + centers, "Magnetics/applied field=" + number(field),
       "Magnetics/FE/degree=" + std::to_string(fe_degree),
       "Magnetics/FE/cylinder mesh size=" + number(fe_mesh_size),
       "SPH/particles per radius=" + number(resolution)},
      "free_space_box");
}

// Free-space multipole force on the second cylinder of the same pair.
reference::MultipoleLoad free_space_load(double gap, bool parallel, double chi) {
  const double d = a + 0.5 * gap;
  std::vector<reference::MultipoleCylinder> cylinders =
      parallel ? std::vector<reference::MultipoleCylinder>{{0, -d, chi}, {0, d, chi}}
               : std::vector<reference::MultipoleCylinder>{{-d, 0, chi}, {d, 0, chi}};
  return reference::free_space_loads(cylinders, a, field, mu0)[1];
}

sph::Load fe_load(const Scene& scene) {
  return create_magnetic_solver(MagneticSolverKind::fe, scene)
      ->compute(scene.particles.centers)
      .loads[1];
}

} // namespace

// FE (Q3, its own error far below the truncation) in boxes of 20 a and 40 a against the
// free-space multipole. The walls fix the cell-mean field at H0 (the integral of dphi/dy over
// the cell is H0 B^2); the cylinders (area fraction f = 2 pi a^2 / B^2) carry less field,
// H_in ~ (1 - K) H0 with K = chi/(chi + 2), so the fluid field is raised by about f K H0 and the
// force (quadratic in H) by 2 f K = 4 pi K (a/B)^2: the box force is the larger and its excess
// falls by (40/20)^2 = 4 when the box doubles. Measured here at chi = 10 (Q3, a/5): parallel
// 2.58 % and 0.70 % (2 f K: 2.6 %, 0.65 %), perpendicular 1.84 % and 0.57 % (the row of periodic
// images along the line of centres lowers the field there); verify sph-vs-fe (Q3, a/10, table
// sph-vs-fe-fe) gives the same values to the digits shown.
TEST(FreeSpaceBox, TruncationErrorFallsLikeInverseBoxSizeSquared) {
  const double chi = 10, gap = a, K = chi / (chi + 2);
  for (const bool parallel : {true, false}) {
    const reference::MultipoleLoad free = free_space_load(gap, parallel, chi);
    const double free_force = std::hypot(free.force_x, free.force_y);
    std::vector<double> excess;
    for (const double side_over_a : {20.0, 40.0}) {
      const sph::Load f = fe_load(box_scene(side_over_a * a, gap, parallel, chi, 6, 3, 0.2));
      excess.push_back(std::hypot(f.force_x, f.force_y) / free_force - 1);
      const double mean_field_estimate = 4 * M_PI * K / (side_over_a * side_over_a);
      std::cout << (parallel ? "parallel" : "perpendicular") << ", box " << side_over_a
                << " a: |F_box| / |F_free| - 1 = " << excess.back()
                << " (2 f K = " << mean_field_estimate << ")\n";
      EXPECT_GT(excess.back(), 0.0);
      if (parallel) {
        EXPECT_NEAR(excess.back(), mean_field_estimate, 0.25 * mean_field_estimate);
      }
    }
    EXPECT_GT(excess[0] / excess[1], 3.0);
    EXPECT_LT(excess[0] / excess[1], 5.0);
  }
}

// A pair across the field repels (the surfaces facing each other sit in the reduced field):
// the right cylinder is pushed along +x in SPH (a/dp = 9) and in the FE of the same box, and
// the SPH force follows the FE force; by symmetry F_y = 0.
TEST(FreeSpaceBox, PerpendicularPairRepelsInSPHAndFE) {
  const double chi = 1, gap = a, side = 20 * a;
  const Scene scene = box_scene(side, gap, false, chi, 9);
  const sph::Load fe = fe_load(scene);
  SPHMagneticSolver solver(scene);
  const sph::Load sph = solver.compute(scene.particles.centers).loads[1];
  const reference::MultipoleLoad free = free_space_load(gap, false, chi);
  std::cout << "perpendicular pair, chi = 1: F_x SPH " << sph.force_x << ", FE " << fe.force_x
            << ", multipole " << free.force_x << " N/m\n";
  EXPECT_GT(free.force_x, 0.0);
  EXPECT_GT(fe.force_x, 0.0);
  EXPECT_GT(sph.force_x, 0.0);
  EXPECT_NEAR(fe.force_x, free.force_x, 0.01 * free.force_x);
  EXPECT_NEAR(sph.force_x, fe.force_x, 0.15 * fe.force_x);
  EXPECT_LT(std::abs(sph.force_y), 1e-6 * sph.force_x);
}
