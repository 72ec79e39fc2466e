// Finite-element magnetostatics (fem/): exact solutions, conservation and symmetry laws,
// periodicity, mesh reuse and rejection of bad input. Coarse meshes, Q2.
#include "fem/magnetostatics.h"
#include "fem/maxwell_stress.h"
#include "fem/physical_constants.h"
#include "src/input/input_error.h"
#include "src/input/scene.h"
#include "verification/reference/multipole.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace magchain;
using namespace magchain::fem;

namespace {

constexpr double mu0 = vacuum_permeability;
constexpr double a = 1.0; // radius (the problem is scale-free)

ProblemDescription free_space(std::vector<std::array<double, 2>> centers, double chi) {
  ProblemDescription p;
  p.geometry = Geometry::free_space;
  p.radius = a;
  p.centers = std::move(centers);
  p.susceptibility = {chi};
  p.applied_field = 1.0;
  p.mu0 = mu0;
  p.outer_radius = 30;
  return p;
}

FEOptions coarse() {
  FEOptions o;
  o.degree = 2;
  o.cylinder_mesh_size = 0.2;
  o.linear_solver = "cg-amg";
  return o;
}

double force_scale() {
  return mu0 * 1.0 * 1.0 * a;
} // mu0 H0^2 a

} // namespace

// Exact: uniform interior field 2 H0/(1 + beta) e_y, exterior H0 y + K a^2 H0 y / r^2,
// no force. The dipole Robin condition is exact for it at any outer radius.
TEST(FESingleCylinder, ExactFieldAndZeroForce) {
  const double chi = 3.0, K = chi / (chi + 2);
  ProblemDescription p = free_space({{{0.1, -0.2}}}, chi);
  FEOptions o = coarse();
  o.field_points = {{{0.1, -0.2}}, {{0.5, 0.2}}, {{0.1 + 2.0, -0.2 + 1.0}}};
  const MagnetostaticResult r = solve_magnetostatics(p, o);
  const double inside = single_cylinder_interior_factor(chi);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(r.field_samples[k][0], 0.0, 1e-4 * inside);
    EXPECT_NEAR(r.field_samples[k][1], inside, 1e-4 * inside);
  }
  // exterior: phi = H0 y - K a^2 H0 y / r^2, at (x, y) = (2, 1) from the centre
  const double x = 2, y = 1, r2 = x * x + y * y;
  EXPECT_NEAR(r.field_samples[2][0], K * 2 * x * y / (r2 * r2), 1e-3);
  EXPECT_NEAR(r.field_samples[2][1], 1 - K * (x * x - y * y) / (r2 * r2), 1e-3);
  // no force: the volume form to 1e-3 mu0 H0^2 a already on this coarse mesh
  EXPECT_LT(std::hypot(r.loads[0].force_x, r.loads[0].force_y), 1e-3 * force_scale());
  EXPECT_LT(std::hypot(r.surface_loads[0].force_x, r.surface_loads[0].force_y),
            1e-2 * force_scale());
}

// Two cylinders, line of centres along H0, gap a/18.75, chi = 10: attraction against the
// multipole reference, equal and opposite.
TEST(FETwoCylinders, NewtonThirdLawAndReferenceForce) {
  const double D = 2 + 1 / 18.75;
  const ProblemDescription p = free_space({{{0, -D / 2}}, {{0, D / 2}}}, 10.0);
  const MagnetostaticResult r = solve_magnetostatics(p, coarse());
  const auto ref = reference::free_space_loads({{0, -D / 2, 10.0}, {0, D / 2, 10.0}}, a, 1.0, mu0);
  const auto& f = r.loads;
  EXPECT_LT(f[1].force_y, 0); // upper cylinder pulled down: attraction
  EXPECT_NEAR(f[1].force_y, ref[1].force_y, 1e-4 * std::abs(ref[1].force_y));
  EXPECT_NEAR(f[0].force_y + f[1].force_y, 0, 1e-4 * std::abs(f[1].force_y));
  EXPECT_NEAR(f[0].force_x, 0, 1e-4 * std::abs(f[1].force_y));
  EXPECT_NEAR(f[0].torque, 0, 1e-4 * std::abs(f[1].force_y) * a);
  EXPECT_LT(r.force_difference, 1e-2); // surface formula agrees to its (lower) accuracy
}

// Magnetics/FE/gmsh options reach gmsh: without the recombination (Mesh.RecombineAll = 0)
// every triangle is split into three quads instead of two triangles into one quad split
// into four, so the mesh has about 3/2 the cells; the forces stay those of the multipole
// reference. Bad options are a one-line InputError naming the parameter.
TEST(FEMeshOptions, GmshOptionsReachTheMeshGenerator) {
  const double D = 2 + 1 / 18.75;
  const ProblemDescription p = free_space({{{0, -D / 2}}, {{0, D / 2}}}, 10.0);
  FEOptions split = coarse();
  split.gmsh_options = {{"Mesh.RecombineAll", 0}};
  const MagnetostaticResult recombined = solve_magnetostatics(p, coarse());
  const MagnetostaticResult r = solve_magnetostatics(p, split);
  const double ratio = double(r.cycles.back().cells) / double(recombined.cycles.back().cells);
  EXPECT_GT(ratio, 1.3);
  EXPECT_LT(ratio, 1.7);
  const auto ref = reference::free_space_loads({{0, -D / 2, 10.0}, {0, D / 2, 10.0}}, a, 1.0, mu0);
  EXPECT_NEAR(r.loads[1].force_y, ref[1].force_y, 1e-4 * std::abs(ref[1].force_y));
  for (const std::string& bad : {"Magnetics/FE/gmsh options=Mesh.NoSuchOption = 1",
                                 "Magnetics/FE/gmsh options=General.Terminal = 1",
                                 "Magnetics/FE/gmsh options=Mesh.Smoothing = often",
                                 "Magnetics/FE/gmsh options=Mesh.Smoothing"}) {
    try {
      read_scene_from_string("", {bad});
      FAIL() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("Magnetics/FE/gmsh options"), std::string::npos);
    }
  }
  EXPECT_NO_THROW(read_scene_from_string(
      "", {"Magnetics/FE/gmsh options=Mesh.Smoothing = 0, Mesh.RecombineAll = 1"}));
}

// Weak susceptibility, chi = 0.1: the force (order chi^2) is twenty times smaller than the
// part of the Maxwell stress linear in the disturbance (order chi), which exerts no force
// exactly. The volume force integrates only the quadratic part, so its relative error is
// that of chi = 10: measured 6.8e-6 along H0 and 1.5e-5 across at the default mesh
// (integrating T(H) - T(H0) gave 3.8e-4 and 2.9e-4; verify fem-forces).
TEST(FETwoCylinders, WeakSusceptibilityForceAsAccurateAsStrong) {
  const double D = 2 + 1 / 18.75, chi = 0.1;
  for (const bool along_field : {true, false}) {
    const double dx = along_field ? 0 : D / 2, dy = along_field ? D / 2 : 0;
    const ProblemDescription p = free_space({{{-dx, -dy}}, {{dx, dy}}}, chi);
    const MagnetostaticResult r = solve_magnetostatics(p, coarse());
    const auto ref = reference::free_space_loads({{-dx, -dy, chi}, {dx, dy, chi}}, a, 1.0, mu0);
    const double magnitude = std::hypot(ref[1].force_x, ref[1].force_y);
    EXPECT_NEAR(r.loads[1].force_x, ref[1].force_x, 5e-5 * magnitude) << along_field;
    EXPECT_NEAR(r.loads[1].force_y, ref[1].force_y, 5e-5 * magnitude) << along_field;
  }
}

// Mirror x -> -x of an oblique pair: Fx changes sign, Fy does not (the two meshes are not
// mirror images: equal to the discretisation error of the coarse mesh, measured ~7e-4).
TEST(FETwoCylinders, MirrorSymmetry) {
  const double c = 1.3 * std::cos(0.6), s = 1.3 * std::sin(0.6);
  const auto r1 = solve_magnetostatics(free_space({{{-c, -s}}, {{c, s}}}, 10.0), coarse());
  const auto r2 = solve_magnetostatics(free_space({{{c, -s}}, {{-c, s}}}, 10.0), coarse());
  const double scale = std::hypot(r1.loads[1].force_x, r1.loads[1].force_y);
  EXPECT_GT(scale, 0.1 * force_scale());
  EXPECT_NEAR(r1.loads[1].force_x, -r2.loads[1].force_x, 3e-3 * scale);
  EXPECT_NEAR(r1.loads[1].force_y, r2.loads[1].force_y, 3e-3 * scale);
  // oblique pair: the force is not along the line of centres, but the pair balances
  EXPECT_NEAR(r1.loads[0].force_x + r1.loads[1].force_x, 0, 3e-3 * scale);
  EXPECT_NEAR(r1.loads[0].force_y + r1.loads[1].force_y, 0, 3e-3 * scale);
  const double angle_force = std::atan2(r1.loads[1].force_y, r1.loads[1].force_x);
  EXPECT_GT(std::abs(angle_force - 0.6), 0.1);
}

// Channel cell with one centred cylinder = square array: mu_eff against Rayleigh's
// reference (magnetics_references.md, beta = 2, f = 0.3: 1.2222902).
TEST(FEChannel, SquareArrayEffectivePermeability) {
  const double f = 0.3, L = std::sqrt(M_PI / f);
  ProblemDescription p;
  p.geometry = Geometry::channel;
  p.length = p.height = L;
  p.radius = a;
  p.centers = {{{0.5 * L, 0.5 * L}}};
  p.susceptibility = {1.0};
  p.applied_field = 1;
  p.mu0 = mu0;
  const auto r = solve_magnetostatics(p, coarse());
  const double mu_eff = r.field_energy / (mu0 * L * L);
  EXPECT_NEAR(mu_eff, 1.2222902, 2e-6);
  // the symmetric cell: no net force (to the coarse mesh's error, measured 2e-4)
  EXPECT_LT(std::hypot(r.loads[0].force_x, r.loads[0].force_y), 1e-3 * force_scale());
}

// Periodicity: shifting every cylinder by L changes nothing; by a fraction of L (the
// periodic cut of the mesh moves, and cylinders straddle x = 0) only within the error.
TEST(FEChannel, PeriodicShiftGivesSameForces) {
  ProblemDescription p;
  p.geometry = Geometry::channel;
  p.length = 8;
  p.height = 12;
  p.radius = a;
  p.centers = {{{3.0, 4.0}}, {{4.2, 6.1}}, {{7.5, 8.0}}};
  p.susceptibility = {2.0};
  p.applied_field = 1;
  p.mu0 = mu0;
  const auto r0 = solve_magnetostatics(p, coarse());
  ProblemDescription q = p;
  for (auto& c : q.centers)
    c[0] += p.length;
  const auto r1 = solve_magnetostatics(q, coarse());
  for (auto& c : q.centers)
    c[0] = std::fmod(c[0] - p.length + 0.3712345 * p.length, p.length); // cylinder 3 at x = 0.47
  const auto r2 = solve_magnetostatics(q, coarse());
  EXPECT_NE(r0.periodic_cut, r2.periodic_cut);
  for (std::size_t i = 0; i < 3; ++i) {
    const double scale = std::hypot(r0.loads[i].force_x, r0.loads[i].force_y);
    EXPECT_GT(scale, 1e-3 * force_scale());
    // the same mesh up to round-off: equal to the CG tolerance
    EXPECT_NEAR(r0.loads[i].force_x, r1.loads[i].force_x, 1e-7 * scale);
    EXPECT_NEAR(r0.loads[i].force_y, r1.loads[i].force_y, 1e-7 * scale);
    // a different mesh: equal to the discretisation error of this coarse mesh (~5e-4)
    EXPECT_NEAR(r0.loads[i].force_x, r2.loads[i].force_x, 2e-3 * scale);
    EXPECT_NEAR(r0.loads[i].force_y, r2.loads[i].force_y, 2e-3 * scale);
  }
}

namespace {
// Two cylinders one above the other in a channel cell (chi = 1), for the mesh-reuse tests.
ProblemDescription two_cylinder_channel() {
  ProblemDescription p;
  p.geometry = Geometry::channel;
  p.length = 8;
  p.height = 16;
  p.radius = a;
  p.centers = {{{4.0, 6.9}}, {{4.0, 9.1}}};
  p.susceptibility = {1.0};
  p.applied_field = 1;
  p.mu0 = mu0;
  return p;
}
} // namespace

// Mesh reuse: a small move reuses (moves) the mesh and agrees with a fresh mesh.
TEST(FEMeshReuse, MovedMeshAgreesWithFreshMesh) {
  ProblemDescription p = two_cylinder_channel();
  MagnetostaticSolver solver(p, coarse());
  const auto first = solver.solve(p.centers);
  EXPECT_TRUE(first.remeshed);
  std::vector<std::array<double, 2>> moved = {{{4.01, 6.9}}, {{3.995, 9.105}}};
  const auto reused = solver.solve(moved);
  EXPECT_FALSE(reused.remeshed) << reused.mesh_decision;
  p.centers = moved;
  const auto fresh = solve_magnetostatics(p, coarse());
  for (std::size_t i = 0; i < 2; ++i) {
    const double scale = std::hypot(fresh.loads[i].force_x, fresh.loads[i].force_y);
    // different meshes: equal to the discretisation error (measured ~1e-3 here)
    EXPECT_NEAR(reused.loads[i].force_x, fresh.loads[i].force_x, 4e-3 * scale);
    EXPECT_NEAR(reused.loads[i].force_y, fresh.loads[i].force_y, 4e-3 * scale);
  }
  // a large move regenerates
  const auto regenerated = solver.solve({{{4.0, 6.0}}, {{4.0, 9.1}}});
  EXPECT_TRUE(regenerated.remeshed) << regenerated.mesh_decision;
}

// The moved mesh depends on the current centres only, not on the path that led there. A
// pair a/18.75 apart (chi = 10) whose upper cylinder slides back and forth along the gap
// by half its width, 30 times, with reuse forced: back at the start, the mesh is the
// generated one again, so the forces are those of the first solve to round-off. Moving the
// vertices step by step from their current positions instead drifted them (the weights
// change by O(1) across the gap): 8.2e-4 of the force here, and in a Table 1 run at gaps
// of a/51 forces 20 times too large after 153 moves.
TEST(FEMeshReuse, MovedMeshDependsOnTheCentresNotOnThePath) {
  ProblemDescription p = two_cylinder_channel();
  const double gap = a / 18.75;
  p.centers = {{{4.0, 8.0 - a - 0.5 * gap}}, {{4.0, 8.0 + a + 0.5 * gap}}};
  p.susceptibility = {10.0};
  FEOptions forced = coarse();
  forced.reuse_strain = 1e9; // reuse whatever the motion
  forced.reuse_shear = 1e9;
  MagnetostaticSolver solver(p, forced);
  const auto first = solver.solve(p.centers);
  ASSERT_TRUE(first.remeshed);
  auto moved = p.centers;
  for (int k = 0; k < 30; ++k)
    for (const double slide : {0.5, -0.5}) {
      moved[1][0] = p.centers[1][0] + slide * gap;
      moved[0][1] = p.centers[0][1] - 0.05 * gap * (k % 3); // a little squeeze too
      ASSERT_FALSE(solver.solve(moved).remeshed);
    }
  const auto back = solver.solve(p.centers);
  ASSERT_FALSE(back.remeshed) << back.mesh_decision;
  const double scale = std::hypot(first.loads[0].force_x, first.loads[0].force_y);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(back.loads[i].force_x, first.loads[i].force_x, 1e-9 * scale);
    EXPECT_NEAR(back.loads[i].force_y, first.loads[i].force_y, 1e-9 * scale);
  }
}

// Cylinders sliding past each other shear the cells of their gap without changing its width:
// the reuse rule bounds the slide too, to 0.5 of the gap (verify fem-mesh-reuse).
TEST(FEMeshReuse, SlidingPastANeighbourRegeneratesTheMesh) {
  ProblemDescription p = two_cylinder_channel();
  const double gap = a / 18.75;
  p.centers = {{{4.0, 8.0 - a - 0.5 * gap}}, {{4.0, 8.0 + a + 0.5 * gap}}};
  MagnetostaticSolver solver(p, coarse());
  solver.solve(p.centers);
  // 0.1 of the gap: reused
  EXPECT_FALSE(solver.solve({p.centers[0], {{4.0 + 0.1 * gap, p.centers[1][1]}}}).remeshed);
  // a whole gap along the surfaces: the gap's width changes by 1.3 % only, but its cells shear
  const auto slid = solver.solve({p.centers[0], {{4.0 + gap, p.centers[1][1]}}});
  EXPECT_TRUE(slid.remeshed) << slid.mesh_decision;
  // the pair translating together by the same amount: nothing shears
  MagnetostaticSolver together(p, coarse());
  together.solve(p.centers);
  EXPECT_FALSE(together
                   .solve({{{p.centers[0][0] + gap, p.centers[0][1]}},
                           {{p.centers[1][0] + gap, p.centers[1][1]}}})
                   .remeshed);
}

// A moved mesh whose forces' two formulas disagree far more than on the generated mesh is
// replaced by a new one. Reuse is forced past its limit: the upper cylinder of a pair a/18.75
// apart slides along the gap by 0.5 a (9 gaps), which costs 0.9 % of the force and raises
// the volume-surface difference from 0.0034 to 0.0147. The default guard (10 times, floor
// 0.01) lets that pass; at 2 times it regenerates, and the forces are the fresh mesh's.
TEST(FEMeshReuse, DoubtfulForcesOnAMovedMeshRegenerateIt) {
  ProblemDescription p = two_cylinder_channel();
  const double gap = a / 18.75;
  p.centers = {{{4.0, 8.0 - a - 0.5 * gap}}, {{4.0, 8.0 + a + 0.5 * gap}}};
  p.susceptibility = {10.0};
  const std::vector<std::array<double, 2>> slid = {p.centers[0],
                                                   {{4.0 + 0.5 * a, p.centers[1][1]}}};
  ProblemDescription q = p;
  q.centers = slid;
  const auto fresh = solve_magnetostatics(q, coarse());
  const auto error = [&](const MagnetostaticResult& r) {
    return std::hypot(r.loads[0].force_x - fresh.loads[0].force_x,
                      r.loads[0].force_y - fresh.loads[0].force_y) /
           std::hypot(fresh.loads[0].force_x, fresh.loads[0].force_y);
  };
  FEOptions forced = coarse();
  forced.reuse_strain = 1e9;
  forced.reuse_shear = 1e9;
  FEOptions strict = forced;
  strict.reuse_indicator_growth = 2;
  strict.reuse_indicator_floor = 0.005;
  MagnetostaticSolver default_solver(p, forced), strict_solver(p, strict);
  default_solver.solve(p.centers);
  strict_solver.solve(p.centers);
  const auto passed = default_solver.solve(slid);
  const auto replaced = strict_solver.solve(slid);
  EXPECT_FALSE(passed.remeshed) << passed.mesh_decision;
  EXPECT_GT(passed.force_difference, 2.5 * fresh.force_difference);
  EXPECT_GT(error(passed), 1e-3);
  EXPECT_TRUE(replaced.remeshed) << replaced.mesh_decision;
  EXPECT_NE(replaced.mesh_decision.find("doubtful"), std::string::npos) << replaced.mesh_decision;
  EXPECT_LT(error(replaced), 1e-12); // the same mesh as the fresh solve's
}

// CG on a moved mesh with the old AMG hierarchy: when it stalls (forced here after one
// iteration) the hierarchy is rebuilt and CG restarted, with the same solution.
TEST(FEMeshReuse, StalledSolveOnMovedMeshRebuildsTheAMGHierarchy) {
  ProblemDescription p = two_cylinder_channel();
  const std::vector<std::array<double, 2>> moved = {{{4.01, 6.9}}, {{3.995, 9.105}}};
  FEOptions impatient = coarse();
  impatient.stale_amg_iterations = 1;
  MagnetostaticSolver patient_solver(p, coarse()), impatient_solver(p, impatient);
  patient_solver.solve(p.centers);
  impatient_solver.solve(p.centers);
  const auto patient = patient_solver.solve(moved);
  const auto rebuilt = impatient_solver.solve(moved);
  EXPECT_EQ(patient.mesh_decision.find("AMG rebuilt"), std::string::npos) << patient.mesh_decision;
  EXPECT_NE(rebuilt.mesh_decision.find("AMG rebuilt"), std::string::npos) << rebuilt.mesh_decision;
  EXPECT_FALSE(rebuilt.remeshed);
  EXPECT_EQ(rebuilt.dofs, patient.dofs);
  for (std::size_t i = 0; i < 2; ++i) {
    const double scale = std::hypot(patient.loads[i].force_x, patient.loads[i].force_y);
    EXPECT_NEAR(rebuilt.loads[i].force_x, patient.loads[i].force_x, 1e-7 * scale);
    EXPECT_NEAR(rebuilt.loads[i].force_y, patient.loads[i].force_y, 1e-7 * scale);
  }
}

TEST(FEInput, BadInputIsRejected) {
  EXPECT_THROW(solve_magnetostatics(free_space({{{0, 0}}, {{1.9, 0}}}, 1), coarse()),
               FEInputError); // overlap
  EXPECT_THROW(solve_magnetostatics(free_space({{{0, 0}}}, -1.0), coarse()), FEInputError);
  FEOptions degree0 = coarse();
  degree0.degree = 0;
  EXPECT_THROW(solve_magnetostatics(free_space({{{0, 0}}}, 1), degree0), FEInputError);
  ProblemDescription wall;
  wall.geometry = Geometry::channel;
  wall.radius = a;
  wall.length = 8;
  wall.height = 10;
  wall.centers = {{{4, 9.5}}};
  wall.susceptibility = {1};
  EXPECT_THROW(solve_magnetostatics(wall, coarse()), FEInputError);
  // through the scene: InputError naming the parameter
  try {
    read_scene_from_string("", {"Magnetics/FE/degree=0"});
    FAIL() << "degree 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Magnetics/FE/degree"), std::string::npos);
  }
}

// The cut-off of the volume force: 1 on its own circle, 0 on the others and beyond its
// shell, and its analytic gradient matches central differences.
TEST(FECutoff, ValuesAndGradient) {
  const CutoffFunction g({{{0, 0}}, {{2.3, 0.4}}}, 1.0, 1.0, false, 0, 0);
  dealii::Tensor<1, 2> grad;
  EXPECT_NEAR(g.value(0, dealii::Point<2>(1.0, 0.0), grad), 1.0, 1e-12);
  EXPECT_NEAR(g.value(0, dealii::Point<2>(2.3 - 1.0, 0.4), grad), 0.0, 1e-12);
  EXPECT_EQ(g.value(0, dealii::Point<2>(0.0, 2.01), grad), 0.0);
  double worst = 0;
  for (const auto& x : {dealii::Point<2>(1.1, 0.2), dealii::Point<2>(-0.7, 1.0),
                        dealii::Point<2>(1.25, 0.3), dealii::Point<2>(0.3, -1.5)}) {
    const double e = 1e-6;
    dealii::Tensor<1, 2> dummy;
    g.value(0, x, grad);
    for (unsigned int d = 0; d < 2; ++d) {
      dealii::Point<2> xp = x, xm = x;
      xp[d] += e;
      xm[d] -= e;
      const double fd = (g.value(0, xp, dummy) - g.value(0, xm, dummy)) / (2 * e);
      worst = std::max(worst, std::abs(fd - grad[d]));
    }
  }
  EXPECT_LT(worst, 1e-7);
}

// The cut-off shared out over the neighbouring cylinders only (K_i): along a chain of five,
// g_i is 1 on circle i and 0 on every other circle (those outside K_i lie beyond its shell),
// the g_i never sum to more than 1 (what the mesh motion needs), and gradients() returns
// value()'s gradient for several cylinders at once.
TEST(FECutoff, NeighbourWeightsKeepTheCircleValuesAndSumAtMostOne) {
  std::vector<std::array<double, 2>> centers;
  for (int i = 0; i < 5; ++i)
    centers.push_back({{0.0, 2.06 * i}}); // gaps 0.06 a: every neighbour inside the shell
  const CutoffFunction g(centers, 1.0, 1.0, false, 0, 0);
  dealii::Tensor<1, 2> grad;
  for (unsigned int i = 0; i < 5; ++i)
    for (unsigned int k = 0; k < 5; ++k)
      for (const double angle : {0.0, 1.0, 2.5, 4.0}) {
        const dealii::Point<2> on_circle(centers[k][0] + std::cos(angle),
                                         centers[k][1] + std::sin(angle));
        EXPECT_NEAR(g.value(i, on_circle, grad), i == k ? 1.0 : 0.0, 1e-9)
            << "g_" << i << " on circle " << k;
      }
  double largest_sum = 0;
  std::vector<unsigned int> all = {0, 1, 2, 3, 4};
  std::vector<dealii::Tensor<1, 2>> gradients;
  for (double x = -1.9; x <= 1.9; x += 0.13)
    for (double y = -1.9; y <= 10.1; y += 0.11) {
      const dealii::Point<2> p(x, y);
      bool inside = false;
      for (const auto& c : centers)
        inside = inside || std::hypot(x - c[0], y - c[1]) < 1.0;
      if (inside)
        continue;
      double sum = 0;
      g.gradients(p, all, gradients);
      for (unsigned int i = 0; i < 5; ++i) {
        sum += g.value(i, p, grad);
        EXPECT_EQ(gradients[i][0], grad[0]);
        EXPECT_EQ(gradients[i][1], grad[1]);
      }
      largest_sum = std::max(largest_sum, sum);
    }
  EXPECT_LE(largest_sum, 1.0 + 1e-12);
  EXPECT_GT(largest_sum, 0.99); // next to a circle the sum reaches 1
}
