// Stokes-flow chain reference (verification/reference/stokes_chain.h) in the Table 1 channel
// (H = 25 mm, L = 12.5 mm, a = 1.25 mm): one cylinder on the fitted gmsh mesh against the
// plate_with_a_hole solver, the 180-degree rotation symmetry of the centred chain, the power
// balance (dissipation = power of the walls), and the minimum-dissipation theorem.
#include "verification/reference/stokes_chain.h"
#include "verification/reference/stokes_cylinder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace magchain::reference;

namespace {

constexpr double a = 0.00125, H = 0.025, L = 0.0125;

ChainChannel table1_channel(unsigned int cylinders, double viscosity = 1) {
  ChainChannel channel;
  channel.radius = a;
  channel.height = H;
  channel.length = L;
  channel.viscosity = viscosity;
  channel.centers = vertical_chain_centers(cylinders, a, a / 18.75, L, H);
  return channel;
}

StokesChainOptions coarse(unsigned int degree, unsigned int refinements) {
  StokesChainOptions o;
  o.stokes.degree = degree;
  o.stokes.refinements = refinements;
  return o;
}

// The Table 1 chain (N = 8), Q2 on the coarse mesh: one solve shared by the tests below.
const StokesChainResult& chain8() {
  static const StokesChainResult result = solve_channel_chain(table1_channel(8), coarse(2, 0));
  return result;
}

TEST(StokesChain, VerticalChainCentresHaveTheGivenGaps) {
  const double gap = a / 18.75;
  const auto c = vertical_chain_centers(8, a, gap, L, H);
  ASSERT_EQ(c.size(), 8u);
  EXPECT_NEAR(0.5 * (c[3][1] + c[4][1]), 0.5 * H, 1e-15);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    EXPECT_EQ(c[i][0], 0.5 * L);
    EXPECT_NEAR(c[i + 1][1] - c[i][1] - 2 * a, gap, 1e-15);
  }
}

// One centred cylinder on two independent meshes (fitted gmsh with the disc removed, and
// plate_with_a_hole): the torque on the held cylinder, its free rotation rate and the
// fixed sigma* agree to the discretisation error of the coarser (gmsh, Q3 unrefined) mesh.
TEST(StokesChain, SingleCylinderMatchesPlateWithAHoleSolver) {
  const auto gmsh = solve_channel_chain(table1_channel(1), coarse(3, 0));
  StokesOptions plate;
  plate.degree = 3;
  plate.refinements = 2;
  const auto free = solve_channel_cylinder(a, H, L, 1, plate);
  const auto fixed = solve_fixed_cylinder(a, H, L, 0.5 * H, 1, plate);
  EXPECT_NEAR(gmsh.fixed.cylinder_loads[0].torque.volume / free.walls_moving.volume, 1, 1e-5);
  EXPECT_NEAR(gmsh.torque_free.rotation_rates[0] / -0.5 / free.ratio, 1, 1e-5);
  EXPECT_NEAR(gmsh.fixed.sigma_star.volume / fixed.shear_sigma_star.volume, 1, 1e-5); // 3e-6
  // A single cylinder at 2a/H = 0.1 turns nearly at the rate of unbounded shear (slower: the
  // walls and its images at L = 10 a; 0.967) and barely raises the wall stress.
  EXPECT_GT(free.ratio, 0.95);
  EXPECT_LT(free.ratio, 1);
  EXPECT_GT(gmsh.fixed.sigma_star.volume, 1);
  EXPECT_LT(gmsh.fixed.sigma_star.volume, 1.1);
}

// The centred chain is invariant under the 180-degree rotation about (L/2, H/2), which
// reverses the walls' velocities: F_i = -F_{N+1-i}, T_i = T_{N+1-i}, hence no net x force on
// the chain, and the walls' forces equal and opposite. (The gmsh mesh is not exactly
// symmetric: the tolerances are its discretisation error.)
TEST(StokesChain, SymmetricChainHasNoNetForceAndOppositeWallForces) {
  const auto& r = chain8();
  const std::size_t n = 8;
  const auto& fixed = r.fixed;
  const double wall = std::abs(fixed.top_force_x.volume);
  double net_x = 0, largest_fx = 0, largest_torque = 0;
  for (std::size_t i = 0; i < n; ++i) {
    net_x += fixed.cylinder_loads[i].force_x.volume;
    largest_fx = std::max(largest_fx, std::abs(fixed.cylinder_loads[i].force_x.volume));
    largest_torque = std::max(largest_torque, std::abs(fixed.cylinder_loads[i].torque.volume));
  }
  EXPECT_GT(largest_fx, 0.05 * wall); // the outer cylinders are dragged by the walls
  EXPECT_LT(std::abs(net_x), 1e-4 * wall);
  EXPECT_NEAR(fixed.bottom_force_x.volume / -fixed.top_force_x.volume, 1, 1e-4);
  EXPECT_NEAR(fixed.bottom_force_x.boundary / -fixed.top_force_x.boundary, 1, 1e-3);
  for (std::size_t i = 0; i < n / 2; ++i) {
    const auto& lower = fixed.cylinder_loads[i];
    const auto& upper = fixed.cylinder_loads[n - 1 - i];
    EXPECT_NEAR(lower.force_x.volume, -upper.force_x.volume, 1e-4 * wall) << i;
    EXPECT_NEAR(lower.force_y.volume, -upper.force_y.volume, 1e-4 * wall) << i;
    EXPECT_NEAR(lower.torque.volume, upper.torque.volume, 1e-3 * largest_torque) << i;
    EXPECT_NEAR(r.torque_free.rotation_rates[i], r.torque_free.rotation_rates[n - 1 - i], 2e-3)
        << i;
  }
}

// Stokes power balance: what the walls (and cylinders) put in is dissipated. In the
// discrete form the dissipation equals the work of the reaction-form loads exactly,
// int 2 eta D(u_h):D(u_h) = -sum_b U_b . F_b = -U (F_top - F_bottom) (no cylinder works:
// fixed, or zero volume-form torques), which checks the dissipation integral and the wall
// loads against each other; the boundary form agrees to its discretisation error.
TEST(StokesChain, DissipationEqualsWallPower) {
  const auto& r = chain8();
  EXPECT_LT(r.solver_residual, 1e-11); // the identity holds to the solver's accuracy
  const double gdot = 1, U = 0.5 * gdot * H;
  for (const ChainFlow* flow : {&r.fixed, &r.torque_free}) {
    const double wall_power = -U * (flow->top_force_x.volume - flow->bottom_force_x.volume);
    EXPECT_NEAR(flow->dissipation / wall_power, 1, 1e-9);
    EXPECT_NEAR(flow->sigma_star_dissipation / flow->sigma_star.volume, 1, 1e-4);
    EXPECT_NEAR(flow->sigma_star.boundary / flow->sigma_star.volume, 1, 1e-2);
  }
  for (const auto& load : r.torque_free.cylinder_loads)
    EXPECT_LT(std::abs(load.torque.volume),
              1e-9 * std::abs(r.fixed.cylinder_loads[0].torque.volume));
}

// Minimum dissipation (Helmholtz-Korteweg): freeing the rotations cannot raise the
// dissipation, so sigma*(torque-free) <= sigma*(fixed) (in the discrete problem too: the
// torque-free solution minimises the discrete dissipation over the rates). The end
// cylinders, sheared by the walls, turn with the flow's vorticity (clockwise, Omega < 0)
// but slower than in unbounded shear (-gdot/2); across the narrow gaps a turning cylinder
// drags its neighbour the other way, like a gear (lubrication), so the next ones turn
// counter-clockwise, ever slower towards the middle of the chain.
TEST(StokesChain, TorqueFreeChainDissipatesLessThanFixedChain) {
  const auto& r = chain8();
  EXPECT_LT(r.torque_free.sigma_star.volume, r.fixed.sigma_star.volume);
  EXPECT_LT(r.torque_free.dissipation, r.fixed.dissipation);
  EXPECT_GT(r.fixed.sigma_star.volume, 2); // a blockage of 0.8 more than doubles the stress
  const auto& omega = r.torque_free.rotation_rates;
  EXPECT_LT(omega[0], 0);
  EXPECT_GT(omega[0], -0.5);
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_GT(omega[i], 0) << i;
    EXPECT_LT(omega[i], std::abs(omega[i - 1])) << i;
  }
}

} // namespace

// Linearity: the prescribed-rates flow with the torque-free rates is the torque-free flow
// (same sigma*, zero torques), and with all rates zero it is the fixed flow.
TEST(StokesChain, PrescribedRatesReproduceTheTorqueFreeAndFixedFlows) {
  ChainChannel channel = table1_channel(3);
  const auto free = solve_channel_chain(channel, coarse(2, 0));
  channel.prescribed_rotation_rates = free.torque_free.rotation_rates;
  const auto prescribed = solve_channel_chain(channel, coarse(2, 0));
  EXPECT_NEAR(prescribed.prescribed.sigma_star.volume, free.torque_free.sigma_star.volume, 1e-10);
  const double torque_scale = std::abs(free.fixed.cylinder_loads[0].torque.volume);
  for (const auto& load : prescribed.prescribed.cylinder_loads)
    EXPECT_NEAR(load.torque.volume, 0, 1e-8 * torque_scale);
  channel.prescribed_rotation_rates.assign(3, 0.0);
  const auto still = solve_channel_chain(channel, coarse(2, 0));
  EXPECT_NEAR(still.prescribed.sigma_star.volume, free.fixed.sigma_star.volume, 1e-10);
}

// The tilt of the least-squares line through a straight chain is the tilt it was built
// with, from the vertical and positive towards +x, for either sign.
TEST(StokesChain, ChainTiltOfAStraightChainIsItsBuildTilt) {
  for (const double tilt_deg : {-20.0, 0.0, 5.0, 33.0}) {
    const auto centers = vertical_chain_centers(8, a, a / 18.75, L, H, tilt_deg * M_PI / 180);
    EXPECT_NEAR(chain_tilt_deg(centers), tilt_deg, 1e-10) << tilt_deg;
  }
}
