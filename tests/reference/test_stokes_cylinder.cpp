// Stokes-flow cylinder reference (verification/reference/stokes_cylinder.h): exact annulus
// torques (concentric circles), zero torque in rigid co-rotation, the unbounded rotlet and
// the unbounded free rotation as the channel grows, scaling, and the regression value of
// the free rotation ratio at 2a/H = 0.25 (the free-cylinder study's confinement).
#include "verification/reference/stokes_cylinder.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace magchain::reference;

namespace {

constexpr double radius = 0.00125; // a [m]

StokesOptions q(unsigned int degree, unsigned int refinements) {
  StokesOptions o;
  o.degree = degree;
  o.refinements = refinements;
  return o;
}

// Annulus a < r < 2a, inner cylinder turning, outer circle fixed: u_theta = A r + B / r is not
// in the FE space, so this checks both torque forms against the exact value and their rates
// (volume form ~h^4, boundary form ~h^2 for Q2).
TEST(StokesCylinder, AnnulusTorqueMatchesExactSolution) {
  const double R = 2 * radius, eta = 0.7, omega = 1.3;
  const double exact = annulus_exact_torque(radius, R, eta, omega, 0);
  EXPECT_LT(exact, 0); // the fluid brakes the turning cylinder
  double previous_volume = 0, previous_boundary = 0;
  for (unsigned int r = 2; r <= 3; ++r) {
    const auto result = solve_annulus(radius, R, eta, omega, 0, q(2, r));
    const double volume = std::abs(result.torque.volume / exact - 1);
    const double boundary = std::abs(result.torque.boundary / exact - 1);
    if (r == 3) {
      EXPECT_LT(volume, 3e-6);
      EXPECT_LT(boundary, 1e-2);
      EXPECT_GT(previous_volume / volume, 8);       // h^4 (observed 15)
      EXPECT_GT(previous_boundary / boundary, 2.5); // h^2 (observed 3.4)
    }
    previous_volume = volume;
    previous_boundary = boundary;
  }
}

// Q3 on a wider annulus, and the outer circle turning instead: the torque changes sign, and
// the free inner cylinder (-T0/T1) co-rotates with the outer one.
TEST(StokesCylinder, AnnulusOuterRotationAndFreeCylinder) {
  const double R = 4 * radius, eta = 1;
  const auto t0 = solve_annulus(radius, R, eta, 0, 1, q(3, 2)).torque;
  const auto t1 = solve_annulus(radius, R, eta, 1, 0, q(3, 2)).torque;
  EXPECT_NEAR(t0.volume / annulus_exact_torque(radius, R, eta, 0, 1), 1, 1e-4); // observed 3e-5
  EXPECT_NEAR(t1.volume / annulus_exact_torque(radius, R, eta, 1, 0), 1, 1e-4);
  EXPECT_GT(t0.volume, 0);
  // Linearity: (0, 1) = rigid rotation - (1, 0), and rigid rotation is exact.
  EXPECT_NEAR(-t0.volume / t1.volume, 1, 1e-10);
}

// Rigid rotation of the whole annulus is a discrete solution (linear velocity, p = 0, exact
// in the isoparametric space): no torque in either form.
TEST(StokesCylinder, RigidCoRotationExertsNoTorque) {
  const double R = 3 * radius;
  const auto t = solve_annulus(radius, R, 1, 1, 1, q(2, 1)).torque;
  const double scale = std::abs(annulus_exact_torque(radius, R, 1, 1, 0));
  EXPECT_LT(std::abs(t.volume), 1e-9 * scale);
  EXPECT_LT(std::abs(t.boundary), 1e-9 * scale);
}

// As H = L grows the torque on a turning cylinder tends to the unbounded 2D rotlet
// -4 pi eta a^2 Omega, with a domain-size error ~ c (2a/H)^2 (c about 0.9 here; compare
// a^2/(R^2 - a^2) for the concentric annulus), and the free rotation to -gdot/2, with
// 1 - ratio ~ 0.46 (2a/H)^2.
TEST(StokesCylinder, LargeChannelApproachesUnboundedRotletAndFreeRotation) {
  double previous_torque_error = 0, previous_ratio_error = 0;
  for (double confinement : {0.125, 0.0625}) {
    const double H = 2 * radius / confinement;
    const auto r = solve_channel_cylinder(radius, H, H, 1, q(2, 1));
    const double torque_error =
        r.cylinder_turning.volume / unbounded_rotlet_torque(radius, 1, 1) - 1;
    const double ratio_error = 1 - r.ratio;
    EXPECT_GT(torque_error, 0); // walls add drag
    EXPECT_GT(ratio_error, 0);  // and slow the free cylinder
    EXPECT_LT(torque_error, 1.2 * confinement * confinement);
    EXPECT_LT(ratio_error, 0.6 * confinement * confinement);
    if (previous_torque_error > 0) {
      EXPECT_NEAR(previous_torque_error / torque_error, 4, 0.4); // ~ (2a/H)^2
      EXPECT_NEAR(previous_ratio_error / ratio_error, 4, 0.4);
    }
    previous_torque_error = torque_error;
    previous_ratio_error = ratio_error;
  }
}

// The ratio is dimensionless: independent of a and eta at fixed 2a/H and L/H.
TEST(StokesCylinder, RatioIndependentOfRadiusAndViscosity) {
  const auto base = solve_channel_cylinder(radius, 8 * radius, 8 * radius, 1, q(2, 1));
  const auto scaled = solve_channel_cylinder(3 * radius, 24 * radius, 24 * radius, 5, q(2, 1));
  EXPECT_NEAR(scaled.ratio, base.ratio, 1e-10);
  EXPECT_NEAR(scaled.cylinder_turning.volume / base.cylinder_turning.volume, 5 * 9, 1e-7);
}

// 2a/H = 0.25, L = H (cases/free_cylinder_shear.prm): Q3 converged value 0.9711283 (see
// verification/results/stokes-cylinder.md); both torque forms agree.
TEST(StokesCylinder, FreeRotationRatioAtQuarterConfinement) {
  const double ratio = free_rotation_ratio(0.25, 1.0);
  EXPECT_NEAR(ratio, 0.9711283, 5e-6);
  const auto r = solve_channel_cylinder(radius, 8 * radius, 8 * radius, 1, q(2, 2));
  EXPECT_NEAR(r.ratio, 0.9711283, 5e-5);
  EXPECT_NEAR(r.ratio_boundary, r.ratio, 2e-3);
}

} // namespace

namespace {

// Lorentz reciprocal theorem between the Poiseuille solve B (u = 0 on walls and circle, body
// force f) and the towed solve A (u = e_x on the circle, 0 on the walls, no body force), with
// the periodic sides cancelling: oint_circle e_x . sigma_B n_fluid = -int f u_A,x, i.e. the
// drag on the fixed cylinder is F_B = f int_fluid u_A,x = f L Q_A. The Galerkin solution
// with the reaction-form force satisfies it to round-off (symmetric saddle-point form), so
// this checks the body-force load vector, the reaction form with f and the flux together.
TEST(StokesFixedCylinder, PoiseuilleDragEqualsTowedFluxByReciprocity) {
  const double H = 8 * radius, L = H;
  for (double offset : {0.0, 1.0}) {
    const auto r = solve_fixed_cylinder(radius, H, L, 0.5 * H - offset * radius, 1.3, q(2, 1));
    EXPECT_GT(r.poiseuille.force_x.volume, 0); // dragged along with the flow
    EXPECT_NEAR(r.poiseuille.force_x.volume / (L * r.towed_flux), 1, 1e-9) << offset;
    // The boundary form converges to the same drag, more slowly (h^k): 1.8 % here (Q2, one
    // refinement).
    EXPECT_NEAR(r.poiseuille.force_x.boundary / r.poiseuille.force_x.volume, 1, 3e-2);
  }
}

// Centred: by symmetry no torque or lift in Poiseuille flow and no force in shear; the shear
// torque is the T0 of the free-rotation problem. Off-centre (closer to the bottom wall): the
// faster Poiseuille flow above turns it clockwise (T < 0), the shear flow there moves in -x,
// and Stokes reversibility with the fore-aft symmetry still forbids a lift.
TEST(StokesFixedCylinder, SymmetriesAndTheFreeRotationTorque) {
  const double H = 8 * radius, L = H;
  const auto centerd = solve_fixed_cylinder(radius, H, L, 0.5 * H, 1, q(3, 1));
  const auto free = solve_channel_cylinder(radius, H, L, 1, q(3, 1));
  const double F = centerd.poiseuille.force_x.volume, T = std::abs(free.walls_moving.volume);
  EXPECT_NEAR(centerd.shear.torque.volume / free.walls_moving.volume, 1, 1e-12);
  EXPECT_LT(std::abs(centerd.poiseuille.torque.volume), 1e-9 * F * radius);
  EXPECT_LT(std::abs(centerd.poiseuille.force_y.volume), 1e-9 * F);
  EXPECT_LT(std::abs(centerd.shear.force_x.volume), 1e-9 * T / radius);
  const auto off = solve_fixed_cylinder(radius, H, L, 0.5 * H - radius, 1, q(3, 1));
  EXPECT_LT(off.poiseuille.torque.volume, 0);
  EXPECT_LT(std::abs(off.poiseuille.force_y.volume), 1e-6 * F);
  EXPECT_LT(off.shear.force_x.volume, 0); // below the centre the fluid moves in -x
}

// Faxen's drag of a cylinder towed midway between two walls, fluid at rest far away: the
// periodic cell approaches it as L/H grows once the net flux is cancelled.
TEST(StokesFixedCylinder, TowedCylinderApproachesFaxen) {
  const double H = 8 * radius;
  const double faxen = faxen_towed_cylinder_drag(radius, H, 1, 1);
  EXPECT_NEAR(faxen / (-4 * M_PI), 1 / 0.572128, 1e-6); // k = 1/4, the series by hand
  const double L = 4 * H;
  const auto r = solve_fixed_cylinder(radius, H, L, 0.5 * H, 1, q(3, 1));
  const auto drag = towed_cylinder_drag(r, radius, L);
  EXPECT_NEAR(drag.zero_flux / faxen, 1, 3e-4); // observed 9.4e-5 (Q3, one refinement)
  // With the periodic pressure instead (no flux condition) the drag is far from Faxen's.
  EXPECT_GT(std::abs(drag.periodic / faxen - 1), 0.1);
}

} // namespace
