// Suspended cylinders in the coupled run (simulate()): a free cylinder in shear, the
// non-magnetic limit, the magnetic coupling's bookkeeping and the scene's chain builder.
#include "src/input/scene.h"
#include "src/run/simulation.h"
#include "tests/run/quiet_run.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace magchain;

namespace {

// A cylinder of radius a at mid-channel, H = L = 8a, a/dp = 6, steady shear at Re_p.
std::string free_cylinder_scene(double particle_reynolds, double end_strain) {
  return R"(
subsection Domain
  set length = 0.01
  set height = 0.01
end
subsection Fluid
  set viscosity = 1
  set particle Reynolds number = )" +
         std::to_string(particle_reynolds) + R"(
end
subsection Flow
  set mode = steady
  set shear rate amplitude = 1
end
subsection Particles
  set radius = 0.00125
  set centers = 0.005, 0.005
  set susceptibility = 1
end
subsection SPH
  set particles per radius = 6
end
subsection Time
  set end strain = )" +
         std::to_string(end_strain) + R"(
end
subsection Rheology
  set steady tolerance = 1e-12
end
)";
}

using magchain::test::quiet;

} // namespace

TEST(Suspension, FreeCylinderAtMidChannelSpinsWithTheShearAndDoesNotDrift) {
  // Torque-free cylinder at the centre of a Couette flow u = gdot (y - H/2): by symmetry it
  // does not translate, and it turns at close to the fluid's rotation rate -gdot/2.
  // Coarse: a/dp = 6, transport velocity (the default with cylinders).
  const Scene scene = read_scene_from_string(free_cylinder_scene(0.05, 1.5));
  const RunResult r = simulate(scene, quiet());
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(r.cylinders.size(), 1u);
  const auto& c = r.cylinders[0];
  const double gdot = 1.0, a = 0.00125, wall_speed = 0.5 * gdot * 0.01;
  // Mean rotation rate over the run (the spin-up takes a^2/nu, 5 % of it).
  const double end_time = 1.5 / gdot;
  const double rotation = -c.angle / (0.5 * gdot * end_time);
  // Against the Stokes value of this cell, 0.9711283 (verify stokes-cylinder): measured
  // 0.9637 over gdot t = 3 (verify free-cylinder --quick) with the pair forces applied at the
  // pair midpoints; 1.026 with the fluid particles' lever arms (fluid_forces.h). The
  // background pressure in the equation of state slowed it to 0.91; without the traction
  // correction it turned 30-40 % too fast.
  EXPECT_NEAR(rotation / 0.9711283, 1.0, 0.02);
  // No drift: the centre stays within a small fraction of a, its speed << U.
  EXPECT_LT(std::hypot(c.x - 0.005, c.y - 0.005), 0.02 * a);
  EXPECT_LT(std::hypot(c.vx, c.vy), 1e-2 * wall_speed);
}

TEST(Suspension, HeldCentreStaysWhileTheCylinderTurnsFreely) {
  // Particles/hold centers: off the centre line the flow drags a cylinder along x
  // (u = gdot (y - H/2) = 1 mm/s at y = H/2 + 0.8 a), but a held centre stays exactly where
  // it is while the cylinder turns as its torque makes it, with the shear (clockwise), at a
  // rate near the free cylinder's -gdot/2 (the spin-up takes a^2/nu, a few % of the run).
  std::string text = free_cylinder_scene(0.05, 0.5);
  text.replace(text.find("0.005, 0.005"), 12, "0.005, 0.006");
  const Scene scene =
      read_scene_from_string(text + "subsection Particles\n  set hold centers = true\nend\n");
  RunOptions options = quiet();
  options.load_average_from = 0; // the mean turning rate over the whole run
  const RunResult r = simulate(scene, options);
  ASSERT_TRUE(r.completed) << r.failure;
  const auto& c = r.cylinders[0];
  EXPECT_EQ(c.x, 0.005);
  EXPECT_EQ(c.y, 0.006);
  EXPECT_EQ(c.vx, 0.0);
  const double rotation = -c.angle / (0.5 * 1.0 * 0.5);
  EXPECT_GT(rotation, 0.7);
  EXPECT_LT(rotation, 1.1);
  // the angle is the time integral of the rate: the mean rate times the run's time
  ASSERT_EQ(r.rotation_rate_mean.size(), 1u);
  EXPECT_NEAR(r.rotation_rate_mean[0] * r.steps * r.time_step / c.angle, 1.0, 0.02);
}

TEST(Suspension, ZeroFieldIsTheNonMagneticSuspension) {
  // H0 = 0 with solver = fe builds no magnetic solver: the run is bit-identical to
  // solver = none, and no field is ever solved.
  const std::string text = free_cylinder_scene(0.05, 0.05);
  const Scene none = read_scene_from_string(text, {"Magnetics/solver=none"});
  const Scene fe =
      read_scene_from_string(text, {"Magnetics/solver=fe", "Magnetics/applied field=0"});
  const RunResult a = simulate(none, quiet()), b = simulate(fe, quiet());
  ASSERT_TRUE(a.completed && b.completed);
  EXPECT_EQ(b.magnetic_solves, 0);
  ASSERT_EQ(a.sigma_bottom.size(), b.sigma_bottom.size());
  for (std::size_t k = 0; k < a.sigma_bottom.size(); ++k)
    EXPECT_EQ(a.sigma_bottom[k], b.sigma_bottom[k]);
  EXPECT_EQ(a.cylinders[0].omega, b.cylinders[0].omega);
}

TEST(Suspension, FieldWithoutSolverIsAnInputError) {
  const Scene scene =
      read_scene_from_string(free_cylinder_scene(0.05, 0.05), {"Magnetics/applied field=1000"});
  EXPECT_THROW(simulate(scene, quiet()), InputError);
}

TEST(Suspension, MagneticFieldIsResolvedOnlyWhenTheCylindersMove) {
  // Two fixed cylinders in a field: one solve for the whole run. Free cylinders: more.
  const std::string text = free_cylinder_scene(0.05, 0.02);
  const std::vector<std::string> pair = {"Particles/centers=0.005, 0.0035; 0.005, 0.0065",
                                         "Magnetics/solver=sph", "Magnetics/Mason number=0.1"};
  auto fixed_overrides = pair;
  fixed_overrides.push_back("Particles/fixed=true");
  const RunResult fixed = simulate(read_scene_from_string(text, fixed_overrides), quiet());
  ASSERT_TRUE(fixed.completed) << fixed.failure;
  EXPECT_EQ(fixed.magnetic_solves, 1);
  auto free_overrides = pair;
  free_overrides.push_back("Magnetics/re-solve distance=1e-4");
  const RunResult free = simulate(read_scene_from_string(text, free_overrides), quiet());
  ASSERT_TRUE(free.completed) << free.failure;
  EXPECT_GT(free.magnetic_solves, 1);
  EXPECT_LT(free.magnetic_solves, free.steps);
  // The field pulls the pair together along y (chain formation).
  EXPECT_GT(free.cylinders[0].vy, 0.0);
  EXPECT_LT(free.cylinders[1].vy, 0.0);
}

TEST(Scene, GeneratedChainHasGapsOfOneParticleSpacing) {
  const Scene scene = read_scene_from_string(free_cylinder_scene(0.05, 1),
                                             {"Particles/centers=", "Particles/chain cylinders=3",
                                              "Domain/height=0.025", "SPH/particles per radius=5"});
  ASSERT_EQ(scene.particles.count(), 3u);
  const double dp = 0.00125 / 5;
  EXPECT_DOUBLE_EQ(scene.particles.centers[1][1], 0.0125);
  EXPECT_NEAR(scene.particles.centers[2][1] - scene.particles.centers[1][1], 2 * 0.00125 + dp,
              1e-15);
  EXPECT_DOUBLE_EQ(scene.particles.centers[0][0], 0.005);
  EXPECT_EQ(scene.particles.susceptibility.size(), 3u);
  EXPECT_THROW(read_scene_from_string(free_cylinder_scene(0.05, 1),
                                      {"Particles/chain cylinders=2.5", "Particles/centers="}),
               InputError);
  EXPECT_THROW(
      read_scene_from_string(free_cylinder_scene(0.05, 1), {"Particles/chain cylinders=2"}),
      InputError); // both centers and a chain
}

TEST(Suspension, FixedCylinderInShearFeelsTheStokesTorque) {
  // A cylinder held at rest at the centre of the sheared cell H = L = 8a: the fluid's
  // rotation -gdot/2 turns against it with T0 = -1.0265626 x 2 pi eta a^2 gdot (the Stokes
  // value of this periodic cell, verification/results/stokes-fixed-cylinder.md). With the
  // pair forces applied at the pair midpoints (sph/fluid_forces.h) the SPH torque is 5 %
  // too large at a/dp = 4 (18 % with the fluid particles' lever arms); run to
  // t = 0.5 H^2/nu, loads averaged over the last quarter.
  Scene scene = read_scene_from_string(free_cylinder_scene(0.05, 1.6),
                                       {"Particles/fixed=true", "SPH/particles per radius=4"},
                                       "fixed_in_shear");
  RunOptions options = quiet();
  options.load_average_from = 0.75 * scene.end_time();
  const RunResult r = simulate(scene, options);
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(r.hydrodynamic_mean.size(), 1u);
  const double a = scene.particles.radius;
  const double stokes = -1.0265626 * 2 * M_PI * scene.fluid.viscosity * a * a;
  EXPECT_NEAR(r.hydrodynamic_mean[0].torque / stokes, 1, 0.08);
  EXPECT_LT(std::abs(r.hydrodynamic_mean[0].force_x), 1e-6 * std::abs(stokes) / a); // symmetry
  EXPECT_DOUBLE_EQ(r.cylinders[0].x, 0.005);                                        // held
  EXPECT_DOUBLE_EQ(r.cylinders[0].angle, 0);
}
