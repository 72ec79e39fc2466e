// SPH magnetostatics (sph/magnetostatics.h), the paper's formulation (Magnetics/SPH
// formulation = paper, M1-M5), through the SPH adapter of the magnetic-solver
// interface: exact uniform field, the single-cylinder interior field and zero force,
// Newton's third law for a pair, convergence of the pair force towards the FE force (and the
// FE force against the free-space multipole: the channel is wide, walls and images far away).
#include "sph/channel_lattice.h"
#include "sph/magnetostatics.h"
#include "src/input/input_error.h"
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
std::string point(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "%.12g,%.12g", x, y);
  return text;
}
std::string pair_centers(double x1, double y1, double x2, double y2) {
  return point(x1, y1) + "; " + point(x2, y2);
}

// Channel L x H (periodic in x), cylinders at `centers` ("x1,y1; x2,y2"), a / dp = resolution.
Scene channel_scene(double length, double height, const std::string& centers, double chi,
                    double resolution) {
  std::vector<std::string> set = {"Domain/type=channel",
                                  "Domain/length=" + number(length),
                                  "Domain/height=" + number(height),
                                  "Particles/radius=" + number(a),
                                  "Particles/susceptibility=" + number(chi),
                                  "Magnetics/solver=sph",
                                  "Magnetics/SPH formulation=paper",
                                  "Magnetics/applied field=" + number(field),
                                  "SPH/particles per radius=" + number(resolution)};
  if (!centers.empty())
    set.push_back("Particles/centers=" + centers);
  return read_scene_from_string("", set, "sph_magnetics");
}

double stress_scale() {
  return mu0 * field * field * a;
} // mu0 H0^2 a [N/m]

} // namespace

// No cylinders: the walls carry phi = H0 y, the lattice is symmetric about every particle,
// so phi = H0 y solves (M1) exactly and the corrected gradient (M2) returns H0 e_y.
TEST(SPHMagnetostatics, UniformFieldWithoutCylinders) {
  const Scene scene = channel_scene(0.005, 0.01, "", 1.0, 6.0);
  SPHMagneticSolver solver(scene);
  solver.compute({});
  const auto& f = solver.last_field();
  ASSERT_GT(f.x.size(), 1000u);
  double worst = 0;
  for (std::size_t i = 0; i < f.x.size(); ++i)
    if (!f.wall[i])
      worst = std::max({worst, std::abs(f.hx[i]), std::abs(f.hy[i] - field)});
  EXPECT_LT(worst, 1e-7 * field);
  EXPECT_LT(solver.last_symmetry_defect(), 1e-12); // (M1) times V_i is symmetric
}

// The same through the library with a zero initial guess: CG must find phi = H0 y.
TEST(SPHMagnetostatics, UniformFieldFromZeroGuess) {
  sph::ChannelLattice lattice;
  lattice.length = 0.004;
  lattice.height = 0.008;
  lattice.spacing = a / 6;
  sph::LatticeInfo info;
  const sph::ParticleArrays particles = sph::build_channel_particles(lattice, info);
  sph::MagnetostaticParticles p;
  p.x = particles.x;
  p.y = particles.y;
  p.volume = particles.volume;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const bool wall = particles.body[i] == 0 || particles.body[i] == 1;
    p.permeability.push_back(mu0);
    p.dirichlet.push_back(wall);
    p.potential.push_back(wall ? field * particles.y[i] : 0.0);
    p.region.push_back(0);
  }
  sph::MagnetostaticOptions o;
  o.length = lattice.length;
  o.y_min = info.y_min;
  o.y_max = info.y_max;
  o.spacing = lattice.spacing;
  o.smoothing_length = 1.3 * lattice.spacing;
  sph::MagnetostaticSolver solver(p, o);
  const sph::MagnetostaticSolution& s = solver.solve();
  EXPECT_GT(s.iterations, 0);
  EXPECT_LT(s.residual, 1e-9);
  double worst_phi = 0, worst_h = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst_phi = std::max(worst_phi, std::abs(s.phi[i] - field * p.y[i]));
    if (!p.dirichlet[i])
      worst_h = std::max({worst_h, std::abs(s.hx[i]), std::abs(s.hy[i] - field)});
  }
  EXPECT_LT(worst_phi, 1e-8 * field * lattice.height);
  EXPECT_LT(worst_h, 1e-6 * field);
  double hx = 0, hy = 0; // the MLS fit (M4) reproduces it between particles
  ASSERT_TRUE(solver.fluid_field_at(0.0011, 0.0031, hx, hy));
  EXPECT_NEAR(hx, 0.0, 1e-6 * field);
  EXPECT_NEAR(hy, field, 1e-6 * field);
}

// One cylinder centred in a wide channel (L = H = 20 a): the x-force and the torque vanish
// by mirror symmetry (to round-off), the y-force is small; the interior field is close to
// the free-space value 2 H0 / (1 + beta) (walls and images change it by about K f ~ 0.3 %).
TEST(SPHMagnetostatics, SingleCentredCylinder) {
  const double chi = 1.0, beta = 1.0 + chi;
  const double side = 20 * a;
  const Scene scene = channel_scene(side, side, point(0.5 * side, 0.5 * side), chi, 9.0);
  SPHMagneticSolver solver(scene);
  const MagneticForceReport r = solver.compute(scene.particles.centers);
  ASSERT_EQ(r.loads.size(), 1u);
  const double scale = stress_scale();
  EXPECT_LT(std::abs(r.loads[0].force_x), 1e-10 * scale);
  EXPECT_LT(std::abs(r.loads[0].torque), 1e-10 * scale * a);
  EXPECT_LT(std::abs(r.loads[0].force_y), 1e-3 * scale);

  const auto& f = solver.last_field();
  const double exact = 2.0 * field / (1.0 + beta);
  double mean = 0;
  int count = 0;
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    if (f.region[i] != 1)
      continue;
    const double r2 = std::pow(f.x[i] - 0.5 * side, 2) + std::pow(f.y[i] - 0.5 * side, 2);
    if (r2 < 0.25 * a * a) { // inner half radius: away from the smeared interface
      mean += f.hy[i];
      ++count;
      EXPECT_NEAR(f.hx[i], 0.0, 0.03 * exact);
    }
  }
  ASSERT_GT(count, 10);
  std::cout << "interior H_y / (2 H0 / (1 + beta)) = " << mean / count / exact
            << ", F_y / (mu0 H0^2 a) = " << r.loads[0].force_y / scale << "\n";
  EXPECT_NEAR(mean / count, exact, 0.03 * exact);
  EXPECT_LT(solver.last_symmetry_defect(), 1e-12);
}

// Two cylinders at an oblique angle to the field, off the channel centre, in a wide channel:
// equal and opposite forces (the walls and images take little), |F1 + F2| << |F1|.
TEST(SPHMagnetostatics, NewtonThirdLawForAPair) {
  const double side = 24 * a;
  const double cx = 0.47 * side, cy = 0.52 * side, d = 3.0 * a, angle = 0.3;
  const Scene scene =
      channel_scene(side, side,
                    pair_centers(cx - 0.5 * d * std::sin(angle), cy - 0.5 * d * std::cos(angle),
                                 cx + 0.5 * d * std::sin(angle), cy + 0.5 * d * std::cos(angle)),
                    1.0, 9.0);
  SPHMagneticSolver solver(scene);
  const MagneticForceReport r = solver.compute(scene.particles.centers);
  ASSERT_EQ(r.loads.size(), 2u);
  const double f1 = std::hypot(r.loads[0].force_x, r.loads[0].force_y);
  const double sum =
      std::hypot(r.loads[0].force_x + r.loads[1].force_x, r.loads[0].force_y + r.loads[1].force_y);
  EXPECT_GT(f1, 1e-3 * stress_scale());
  EXPECT_LT(sum, 0.05 * f1);
}

// Pair along the field at gap a (centre distance 3 a), chi = 0.5, centred in a 20 a x 20 a
// channel: the SPH force converges to the FE force of the same channel (Q2, fitted mesh),
// which lies within 1 % of the free-space multipole force (walls and images are far).
// Measured: 4.0 % at a/dp = 6, 0.63 % at a/dp = 18.75 (not monotone in between: 6.9 % at
// a/dp = 9, 2.7 % at 12.5, the staircase cylinder surface changes with the lattice).
TEST(SPHMagnetostatics, PairForceConvergesToFE) {
  const double chi = 0.5, side = 20 * a, d = 3.0 * a;
  const std::vector<reference::MultipoleCylinder> cylinders = {{0.0, -0.5 * d, chi},
                                                               {0.0, 0.5 * d, chi}};
  const double fy_free_space = reference::free_space_loads(cylinders, a, field, mu0)[0].force_y;
  const std::string centers =
      pair_centers(0.5 * side, 0.5 * side - 0.5 * d, 0.5 * side, 0.5 * side + 0.5 * d);
  Scene fe_scene = channel_scene(side, side, centers, chi, 6.0);
  const double fy_fe = create_magnetic_solver(MagneticSolverKind::fe, fe_scene)
                           ->compute(fe_scene.particles.centers)
                           .loads[0]
                           .force_y;
  ASSERT_GT(fy_fe, 0.0); // the lower cylinder is pulled up
  EXPECT_NEAR(fy_fe, fy_free_space, 0.01 * fy_free_space);
  std::vector<double> errors;
  for (const double resolution : {6.0, 18.75}) {
    const Scene scene = channel_scene(side, side, centers, chi, resolution);
    SPHMagneticSolver solver(scene);
    const MagneticForceReport r = solver.compute(scene.particles.centers);
    errors.push_back(std::abs(r.loads[0].force_y - fy_fe) / fy_fe);
    std::cout << "a/dp = " << resolution << ": F_y = " << r.loads[0].force_y << " N/m, FE " << fy_fe
              << ", multipole (free space) " << fy_free_space << ", relative error "
              << errors.back() << "\n";
  }
  EXPECT_LT(errors[0], 0.06);
  EXPECT_LT(errors[1], 0.015);
  EXPECT_LT(errors[1], 0.5 * errors[0]);
}

// The paper's N = 9 chain (gap dp at a/dp = 18.75, chi = 1): no fluid ring fits in the gaps,
// the forces come from the interior field and the interface conditions (M5). Against the FE
// forces (Q2) of the same channel: max_i |F_i - F_i^FE| / max_i |F_i^FE| measured 2.9 %
// (against Q3); the chain is symmetric about its middle, so F_1 = -F_9 to solver tolerance.
TEST(SPHMagnetostatics, PaperChainAgainstFE) {
  Scene scene = read_scene(std::string(MAGCHAIN_SOURCE_DIR) + "/cases/forces_chain9.prm",
                           {"Particles/susceptibility=1", "SPH/particles per radius=18.75"});
  const auto fe =
      create_magnetic_solver(MagneticSolverKind::fe, scene)->compute(scene.particles.centers).loads;
  SPHMagneticSolver solver(scene);
  const auto sph = solver.compute(scene.particles.centers).loads;
  ASSERT_EQ(sph.size(), 9u);
  double scale = 0, error = 0;
  for (std::size_t i = 0; i < fe.size(); ++i) {
    scale = std::max(scale, std::hypot(fe[i].force_x, fe[i].force_y));
    error =
        std::max(error, std::hypot(sph[i].force_x - fe[i].force_x, sph[i].force_y - fe[i].force_y));
  }
  std::cout << "chain9, chi = 1, a/dp = 18.75: F_y(1) = " << sph[0].force_y << " N/m, FE "
            << fe[0].force_y << ", max relative error " << error / scale << "\n";
  EXPECT_GT(fe[0].force_y, 0.0); // the end cylinders are pulled into the chain
  EXPECT_LT(error / scale, 0.08);
  EXPECT_NEAR(sph[0].force_y, -sph[8].force_y, 1e-6 * scale);
}

TEST(SPHMagnetostatics, FreeSpaceIsRejected) {
  Scene scene = channel_scene(0.01, 0.025, "0.005,0.0125", 1.0, 6.0);
  scene.domain.type = DomainType::free_space;
  EXPECT_THROW(create_magnetic_solver(MagneticSolverKind::sph, scene), InputError);
}
