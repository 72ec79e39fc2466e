// Free-space Rayleigh multipole reference (verification/reference/multipole.h): single-cylinder
// closed forms, the two-cylinder table of shared/reference/magnetics_references.md, an
// independent image-dipole solution, symmetries, interface conditions and convergence.
#include "fem/physical_constants.h"
#include "verification/reference/multipole.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

using namespace magchain::reference;
using magchain::vacuum_permeability;

namespace {

constexpr double pi = 3.14159265358979323846;
// Paper-like physical scales, so that unit handling is exercised too.
constexpr double radius = 0.00125;      // a [m]
constexpr double applied_field = 2.5e4; // H0 [A/m]

double contrast_factor(double chi) {
  return chi / (chi + 2);
}
double force_unit() {
  return vacuum_permeability * applied_field * applied_field * radius;
}

// Two equal cylinders at +-D/2 along y (par) or x (perp); returns F* on the one at +D/2.
std::vector<MultipoleCylinder> pair(double center_distance_over_radius, bool along_field,
                                    double chi) {
  const double half = 0.5 * center_distance_over_radius * radius;
  if (along_field)
    return {{0, -half, chi}, {0, half, chi}};
  return {{-half, 0, chi}, {half, 0, chi}};
}

// Independent solution for two equal cylinders: the method of images. The reflection of an
// exterior line dipole p / (z - s) in a cylinder (centre zc, radius 1, contrast K) is the line
// dipole K conj(p) / conj(s - zc)^2 at the inverse point zc + 1 / conj(s - zc) (plus a constant);
// the uniform field -i z gives -i K / (z - zc). Chains of images are generated until the strength
// is negligible; the force then follows from the Maxwell stress on |z - z_B| = 1 (units a = 1,
// H0 = 1, mu0 = 1). Returns F_x - i F_y on cylinder B.
std::complex<double> image_dipole_force(std::complex<double> center_a,
                                        std::complex<double> center_b, double contrast) {
  using complex = std::complex<double>;
  std::vector<complex> strengths{complex(0, -contrast), complex(0, -contrast)};
  std::vector<complex> positions{center_a, center_b};
  complex last_in_a = strengths[0], last_in_b = strengths[1];
  complex last_position_a = center_a, last_position_b = center_b;
  for (int generation = 0; generation < 100000; ++generation) {
    const complex offset_in_b = std::conj(last_position_a - center_b);
    const complex offset_in_a = std::conj(last_position_b - center_a);
    const complex new_in_b = contrast * std::conj(last_in_a) / (offset_in_b * offset_in_b);
    const complex new_in_a = contrast * std::conj(last_in_b) / (offset_in_a * offset_in_a);
    last_position_b = center_b + 1.0 / offset_in_b;
    last_position_a = center_a + 1.0 / offset_in_a;
    last_in_a = new_in_a;
    last_in_b = new_in_b;
    strengths.push_back(new_in_a);
    positions.push_back(last_position_a);
    strengths.push_back(new_in_b);
    positions.push_back(last_position_b);
    if (std::abs(new_in_a) + std::abs(new_in_b) < 1e-19)
      break;
  }
  const int points = 1024;
  complex conjugate_force = 0;
  for (int q = 0; q < points; ++q) {
    const complex normal = std::polar(1.0, 2 * pi * q / points);
    const complex z = center_b + normal;
    complex derivative(0, -1);
    for (std::size_t i = 0; i < strengths.size(); ++i)
      derivative -= strengths[i] / ((z - positions[i]) * (z - positions[i]));
    conjugate_force += derivative * derivative * normal;
  }
  return 0.5 * (2 * pi / points) * conjugate_force;
}

struct TableEntry {
  double chi, center_distance_over_radius;
  bool along_field;
  double force_star; // |F*_y| (par) or F*_x (perp), as tabulated
  double half_unit;  // half a unit of the last tabulated digit
};

// shared/reference/magnetics_references.md, two-cylinder table and the extra line.
const std::vector<TableEntry> two_cylinder_table = {
    {1, 2.1, true, 0.217888, 5e-7},    {1, 2.1, false, 0.112194, 5e-7},
    {1, 3, true, 0.057616, 5e-7},      {1, 3, false, 0.046652, 5e-7},
    {1, 4, true, 0.022962, 5e-7},      {1, 4, false, 0.020753, 5e-7},
    {10, 2.1, true, 2.991450, 5e-7},   {10, 2.1, false, 0.491880, 5e-7},
    {10, 3, true, 0.428017, 5e-7},     {10, 3, false, 0.251984, 5e-7},
    {10, 4, true, 0.155318, 5e-7},     {10, 4, false, 0.120584, 5e-7},
    {100, 2.1, true, 5.709551, 5e-7},  {100, 2.1, false, 0.622441, 5e-7},
    {100, 3, true, 0.624968, 5e-7},    {100, 3, false, 0.334717, 5e-7},
    {100, 4, true, 0.220152, 5e-7},    {100, 4, false, 0.163431, 5e-7},
    {1000, 2.1, true, 6.173520, 5e-7}, {1000, 2.1, false, 0.638352, 5e-7},
    {1, 2.5, true, 0.1078935, 5e-8},   {1, 2.5, false, 0.0752165, 5e-8},
    {1, 6, true, 0.00659641, 5e-9},
};
// The chi = 1000, D/a = 3 and 4 entries of the table disagree with this solver AND with the
// independent image-dipole solution (which agree with each other to 1e-10) by 2e-6 to 1.8e-5
// relative; each would match a different chi (about 999, 996, 1002, 995). They are checked
// against the image-dipole solution instead, and the tabulated values are kept here.
const std::vector<TableEntry> disputed_table_entries = {
    {1000, 3, true, 0.651840, 5e-7},
    {1000, 3, false, 0.345160, 5e-7},
    {1000, 4, true, 0.228790, 5e-7},
    {1000, 4, false, 0.168930, 5e-7},
};

double force_star(const TableEntry& entry, const MultipoleOptions& options = {}) {
  const auto loads =
      free_space_loads(pair(entry.center_distance_over_radius, entry.along_field, entry.chi),
                       radius, applied_field, vacuum_permeability, options);
  return entry.along_field ? -loads[1].force_y / force_unit() : loads[1].force_x / force_unit();
}

double image_force_star(const TableEntry& entry) {
  const double half = 0.5 * entry.center_distance_over_radius;
  const std::complex<double> a = entry.along_field ? std::complex<double>(0, -half) : -half;
  const std::complex<double> b = entry.along_field ? std::complex<double>(0, half) : half;
  const std::complex<double> conjugate_force = image_dipole_force(a, b, contrast_factor(entry.chi));
  return entry.along_field ? conjugate_force.imag() : conjugate_force.real(); // -F_y or F_x
}

} // namespace

TEST(SingleCylinder, ExteriorPotentialIsUniformFieldMinusInducedDipole) {
  // With H = grad(phi): phi = H0 y (1 - K a^2 / r^2) outside (the induced 2D dipole reinforces
  // the field at the poles, H_y(0, a+) = H0 (1 + K)), and phi = (1 - K) H0 y inside.
  const double center_x = 0.003, center_y = -0.002;
  for (double chi : {0.5, 1.0, 1000.0}) {
    const double contrast = contrast_factor(chi);
    const FreeSpaceMultipoleSolution solution({{center_x, center_y, chi}}, radius, applied_field,
                                              8);
    for (double r_over_a : {1.0 + 1e-9, 1.3, 2.0, 5.0})
      for (double angle : {0.1, 0.9, 2.0, 4.0}) {
        const double x = r_over_a * radius * std::cos(angle);
        const double y = r_over_a * radius * std::sin(angle);
        const double expected =
            applied_field * (center_y + y) - contrast * applied_field * y / (r_over_a * r_over_a);
        EXPECT_NEAR(solution.potential(center_x + x, center_y + y), expected,
                    1e-13 * applied_field * radius * (1 + std::abs(center_y) / radius));
      }
    // Pole and equator of the cylinder, fluid side.
    const auto pole = solution.field(center_x, center_y + radius * (1 + 1e-12));
    const auto equator = solution.field(center_x + radius * (1 + 1e-12), center_y);
    EXPECT_NEAR(pole[1], applied_field * (1 + contrast), 1e-9 * applied_field);
    EXPECT_NEAR(equator[1], applied_field * (1 - contrast), 1e-9 * applied_field);
    EXPECT_GT(pole[1], applied_field);
  }
}

TEST(SingleCylinder, InteriorFieldIsUniformAndForceVanishes) {
  for (double chi : {1.0, 10.0, 1000.0}) {
    const double beta = 1 + chi;
    const std::vector<MultipoleCylinder> cylinder{{0.001, 0.002, chi}};
    const FreeSpaceMultipoleSolution solution =
        FreeSpaceMultipoleSolution::converged(cylinder, radius, applied_field);
    for (double fraction : {0.0, 0.3, 0.99})
      for (double angle : {0.0, 1.0, 2.5}) {
        const auto field = solution.field(0.001 + fraction * radius * std::cos(angle),
                                          0.002 + fraction * radius * std::sin(angle));
        EXPECT_NEAR(field[0], 0, 1e-13 * applied_field);
        EXPECT_NEAR(field[1], 2 * applied_field / (1 + beta), 1e-13 * applied_field);
      }
    const auto loads = solution.loads(vacuum_permeability);
    EXPECT_LT(std::hypot(loads[0].force_x, loads[0].force_y), 1e-13 * force_unit());
    EXPECT_LT(std::abs(loads[0].torque_z), 1e-13 * force_unit() * radius);
  }
}

TEST(TwoCylinders, ReproducesReferenceTable) {
  // The computed F*, rounded to the tabulated digits, must equal the table: |error| <= half a
  // unit in the last place. That is 8e-8 relative for 6.173520 and 2.4e-5 for 0.020753, so the
  // small entries cannot resolve 1e-6; the image-dipole test below checks all to 1e-10.
  double max_relative_error = 0, max_in_half_units = 0;
  for (const TableEntry& entry : two_cylinder_table) {
    const double computed = force_star(entry);
    const double deviation = std::abs(computed - entry.force_star);
    EXPECT_LE(deviation, entry.half_unit * (1 + 1e-9))
        << "chi " << entry.chi << " D/a " << entry.center_distance_over_radius
        << (entry.along_field ? " par" : " perp") << " computed " << computed;
    max_relative_error = std::max(max_relative_error, deviation / entry.force_star);
    max_in_half_units = std::max(max_in_half_units, deviation / entry.half_unit);
  }
  std::printf("[two-cylinder table] %zu entries, max relative deviation from the rounded "
              "table %.2e, max deviation %.2f half-units of the last digit\n",
              two_cylinder_table.size(), max_relative_error, max_in_half_units);
}

TEST(TwoCylinders, AgreesWithIndependentImageDipoleSolution) {
  // Every table configuration, including the disputed chi = 1000, D/a = 3, 4 entries.
  std::vector<TableEntry> entries = two_cylinder_table;
  entries.insert(entries.end(), disputed_table_entries.begin(), disputed_table_entries.end());
  double max_relative_error = 0;
  for (const TableEntry& entry : entries) {
    const double computed = force_star(entry);
    const double images = image_force_star(entry);
    EXPECT_NEAR(computed, images, 1e-10 * images)
        << "chi " << entry.chi << " D/a " << entry.center_distance_over_radius;
    max_relative_error = std::max(max_relative_error, std::abs(computed / images - 1));
  }
  for (const TableEntry& entry : disputed_table_entries) {
    const double computed = force_star(entry);
    std::printf("[disputed entry] chi %g D/a %g %s: table %.6f, multipole %.9f, images %.9f\n",
                entry.chi, entry.center_distance_over_radius, entry.along_field ? "par" : "perp",
                entry.force_star, computed, image_force_star(entry));
  }
  std::printf("[image dipoles] max relative difference %.2e\n", max_relative_error);
}

TEST(TwoCylinders, PointDipoleLimit) {
  // F* -> 4 pi K^2 (a/D)^3 for D >> a, attraction along the field, repulsion across it.
  for (double chi : {1.0, 1000.0}) {
    const double contrast = contrast_factor(chi);
    double previous_error = 1;
    for (double distance : {10.0, 20.0, 40.0}) {
      const double dipole = 4 * pi * contrast * contrast / (distance * distance * distance);
      const double par = force_star({chi, distance, true, 0, 0});
      const double perp = force_star({chi, distance, false, 0, 0});
      EXPECT_GT(par, 0); // attractive: F_y < 0 on the upper cylinder
      EXPECT_GT(perp, 0);
      const double error = std::max(std::abs(par / dipole - 1), std::abs(perp / dipole - 1));
      EXPECT_LT(error, previous_error); // approaches the limit as D grows
      previous_error = error;
      if (distance == 40.0) {
        EXPECT_LT(error, 0.01);
      }
    }
  }
}

TEST(TwoCylinders, NewtonThirdLawMirrorSymmetryAndTranslationInvariance) {
  // An oblique, unequal pair: chi 5 at the origin, chi 200 at distance 2.3 a, angle 0.7 rad.
  const double offset_x = 2.3 * radius * std::cos(0.7), offset_y = 2.3 * radius * std::sin(0.7);
  const std::vector<MultipoleCylinder> base{{0, 0, 5}, {offset_x, offset_y, 200}};
  const auto loads = free_space_loads(base, radius, applied_field, vacuum_permeability);
  const double scale = force_unit();
  EXPECT_NEAR(loads[0].force_x + loads[1].force_x, 0, 1e-11 * scale);
  EXPECT_NEAR(loads[0].force_y + loads[1].force_y, 0, 1e-11 * scale);
  EXPECT_NEAR(loads[0].torque_z, 0, 1e-11 * scale * radius);
  EXPECT_NEAR(loads[1].torque_z, 0, 1e-11 * scale * radius);
  EXPECT_GT(std::hypot(loads[1].force_x, loads[1].force_y), 0.01 * scale);

  // Mirror x -> -x (H0 e_y is unchanged): F_x flips, F_y stays.
  const std::vector<MultipoleCylinder> mirrored{{0, 0, 5}, {-offset_x, offset_y, 200}};
  const auto mirrored_loads =
      free_space_loads(mirrored, radius, applied_field, vacuum_permeability);
  // Mirror y -> -y with H0 -> -H0 is the same physics; forces are quadratic in H0, so with the
  // same H0: F_y flips, F_x stays.
  const std::vector<MultipoleCylinder> flipped{{0, 0, 5}, {offset_x, -offset_y, 200}};
  const auto flipped_loads = free_space_loads(flipped, radius, applied_field, vacuum_permeability);
  // Translation by an arbitrary vector.
  std::vector<MultipoleCylinder> translated = base;
  for (auto& cylinder : translated) {
    cylinder.x += 0.0371;
    cylinder.y -= 0.0123;
  }
  const auto translated_loads =
      free_space_loads(translated, radius, applied_field, vacuum_permeability);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(mirrored_loads[k].force_x, -loads[k].force_x, 1e-11 * scale);
    EXPECT_NEAR(mirrored_loads[k].force_y, loads[k].force_y, 1e-11 * scale);
    EXPECT_NEAR(flipped_loads[k].force_x, loads[k].force_x, 1e-11 * scale);
    EXPECT_NEAR(flipped_loads[k].force_y, -loads[k].force_y, 1e-11 * scale);
    EXPECT_NEAR(translated_loads[k].force_x, loads[k].force_x, 1e-11 * scale);
    EXPECT_NEAR(translated_loads[k].force_y, loads[k].force_y, 1e-11 * scale);
  }
  // Field reversal H0 -> -H0 leaves the forces unchanged; doubling H0 multiplies them by 4.
  const auto reversed = free_space_loads(base, radius, -applied_field, vacuum_permeability);
  const auto doubled = free_space_loads(base, radius, 2 * applied_field, vacuum_permeability);
  EXPECT_NEAR(reversed[1].force_x, loads[1].force_x, 1e-11 * scale);
  EXPECT_NEAR(doubled[1].force_y, 4 * loads[1].force_y, 4e-11 * scale);
}

TEST(TwoCylinders, ForceIsIndependentOfTheStressContour) {
  // div T = 0 in the fluid: circles r = a, 1.03 a, 1.08 a (the neighbour is at 1.1 a) and the
  // residue-theorem form must all give the same force, chi = 1000, D/a = 2.1.
  const FreeSpaceMultipoleSolution solution =
      FreeSpaceMultipoleSolution::converged(pair(2.1, true, 1000), radius, applied_field);
  const double reference = solution.loads(vacuum_permeability)[1].force_y;
  for (double contour : {1.03, 1.08}) {
    const auto loads = solution.loads(vacuum_permeability, contour * radius);
    EXPECT_NEAR(loads[1].force_y, reference, 1e-12 * std::abs(reference));
    EXPECT_NEAR(loads[1].force_x, 0, 1e-12 * std::abs(reference));
  }
  // Doubling the quadrature points changes nothing (the rule is exact for the series).
  EXPECT_NEAR(solution.loads(vacuum_permeability, 0, 4 * solution.order() + 128)[1].force_y,
              reference, 1e-13 * std::abs(reference));
  EXPECT_NEAR(solution.loads_from_residues(vacuum_permeability)[1].force_y, reference,
              1e-12 * std::abs(reference));
  EXPECT_THROW(solution.loads(vacuum_permeability, 1.1 * radius), std::invalid_argument);
}

TEST(TwoCylinders, InterfaceConditionsHoldOnTheSurfaces) {
  // Near-touching, high contrast (gap a/18.75, chi = 1000): on r = a, H_t and mu H_n are
  // continuous; this checks the matching (R1) and the interior series directly.
  const double chi = 1000, beta = 1 + chi;
  const FreeSpaceMultipoleSolution solution =
      FreeSpaceMultipoleSolution::converged(pair(2 + 1 / 18.75, true, chi), radius, applied_field);
  double largest_field = 0, largest_jump = 0;
  const double center_y = 0.5 * (2 + 1 / 18.75) * radius;
  for (int q = 0; q < 97; ++q) {
    const double angle = 2 * pi * q / 97;
    const double normal_x = std::cos(angle), normal_y = std::sin(angle);
    const double x = radius * normal_x, y = center_y + radius * normal_y;
    const auto outside = solution.exterior_field(x, y);
    const auto inside = solution.interior_field(1, x, y);
    const double normal_jump = (outside[0] * normal_x + outside[1] * normal_y) -
                               beta * (inside[0] * normal_x + inside[1] * normal_y);
    const double tangential_jump = (outside[1] * normal_x - outside[0] * normal_y) -
                                   (inside[1] * normal_x - inside[0] * normal_y);
    largest_jump = std::max({largest_jump, std::abs(normal_jump), std::abs(tangential_jump)});
    largest_field = std::max(largest_field, std::hypot(outside[0], outside[1]));
  }
  EXPECT_GT(largest_field, 5 * applied_field); // strongly concentrated field in the gap
  EXPECT_LT(largest_jump, 1e-9 * largest_field);
  // The potential is continuous too.
  for (double angle : {-1.5, -1.0, 0.3, 2.0}) {
    const double x = radius * std::cos(angle), y = center_y + radius * std::sin(angle);
    const double inside =
        solution.potential(x * (1 - 1e-13), center_y + (y - center_y) * (1 - 1e-13));
    const double outside =
        solution.potential(x * (1 + 1e-13), center_y + (y - center_y) * (1 + 1e-13));
    EXPECT_NEAR(inside, outside, 1e-9 * applied_field * radius);
  }
}

TEST(TwoCylinders, ErrorDecreasesExponentiallyWithTruncationOrder) {
  // chi = 1000, D/a = 2.1: the error of F* against the converged value falls geometrically.
  const auto cylinders = pair(2.1, true, 1000);
  const double converged =
      FreeSpaceMultipoleSolution(cylinders, radius, applied_field, 200).loads(1.0)[1].force_y;
  std::vector<double> errors;
  for (int order = 10; order <= 50; order += 10) {
    const double force =
        FreeSpaceMultipoleSolution(cylinders, radius, applied_field, order).loads(1.0)[1].force_y;
    errors.push_back(std::abs(force / converged - 1));
  }
  for (std::size_t i = 1; i < errors.size(); ++i)
    EXPECT_LT(errors[i], 0.05 * errors[i - 1]) << "order " << 10 * (i + 1);
  // Least-squares slope of log(error) against order: at least a factor 10 per 10 orders.
  double sum_x = 0, sum_y = 0, sum_xx = 0, sum_xy = 0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double order = 10.0 * (i + 1), log_error = std::log(errors[i]);
    sum_x += order, sum_y += log_error, sum_xx += order * order, sum_xy += order * log_error;
  }
  const double count = errors.size();
  const double slope = (count * sum_xy - sum_x * sum_y) / (count * sum_xx - sum_x * sum_x);
  EXPECT_LT(slope, std::log(0.1) / 10);
  std::printf("[convergence chi=1000 D/a=2.1] errors at orders 10..50: %.1e %.1e %.1e %.1e %.1e,"
              " rate %.3f per order\n",
              errors[0], errors[1], errors[2], errors[3], errors[4], std::exp(slope));
}

TEST(TwoCylinders, NearTouchingHighContrastIsConverged) {
  // Gap a/18.75 (the paper's dp), chi = 1000: the automatic order agrees with order 300.
  for (bool along_field : {true, false}) {
    const auto cylinders = pair(2 + 1 / 18.75, along_field, 1000);
    const FreeSpaceMultipoleSolution automatic =
        FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field);
    const auto automatic_loads = automatic.loads(vacuum_permeability);
    const auto fixed = FreeSpaceMultipoleSolution(cylinders, radius, applied_field, 300)
                           .loads(vacuum_permeability);
    const double magnitude = std::hypot(fixed[1].force_x, fixed[1].force_y);
    EXPECT_NEAR(automatic_loads[1].force_x, fixed[1].force_x, 1e-11 * magnitude);
    EXPECT_NEAR(automatic_loads[1].force_y, fixed[1].force_y, 1e-11 * magnitude);
    EXPECT_LT(automatic.last_force_change(), 1e-12);
    std::printf("[gap a/18.75 chi=1000 %s] F* = %.12f, order %d\n", along_field ? "par" : "perp",
                (along_field ? -automatic_loads[1].force_y : automatic_loads[1].force_x) /
                    force_unit(),
                automatic.order());
  }
}

TEST(TwoCylinders, ChiThousandAtTwoPointOne) {
  const auto loads =
      free_space_loads(pair(2.1, true, 1000), radius, applied_field, vacuum_permeability);
  EXPECT_NEAR(-loads[1].force_y / force_unit(), 6.173520, 5e-7);
}

TEST(Chain, ForcesAreSymmetricAndBalanced) {
  // A vertical chain of 5 cylinders with gaps a/18.75, chi = 1000: total force 0, forces
  // antisymmetric about the middle, no x forces, the end cylinders pulled inward.
  std::vector<MultipoleCylinder> chain;
  const double spacing = (2 + 1 / 18.75) * radius;
  for (int i = 0; i < 5; ++i)
    chain.push_back({0.002, 0.001 + (i - 2) * spacing, 1000});
  const auto loads = free_space_loads(chain, radius, applied_field, vacuum_permeability);
  const double scale = std::abs(loads[4].force_y);
  double total_y = 0;
  for (int i = 0; i < 5; ++i) {
    total_y += loads[i].force_y;
    EXPECT_NEAR(loads[i].force_x, 0, 1e-11 * scale);
    EXPECT_NEAR(loads[i].force_y, -loads[4 - i].force_y, 1e-11 * scale);
  }
  EXPECT_NEAR(total_y, 0, 1e-11 * scale);
  EXPECT_LT(loads[4].force_y, 0);
  EXPECT_GT(scale, force_star({1000, 2 + 1 / 18.75, true, 0, 0}) * force_unit());
}

TEST(Api, WrappersAgreeWithTheSolvedConfiguration) {
  const auto cylinders = pair(2.5, false, 10);
  const FreeSpaceMultipoleSolution solution =
      FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field);
  const double x = 0.3 * radius, y = 1.7 * radius;
  const auto field = free_space_field(cylinders, radius, applied_field, x, y);
  EXPECT_NEAR(field[0], solution.field(x, y)[0], 1e-14 * applied_field);
  EXPECT_NEAR(field[1], solution.field(x, y)[1], 1e-14 * applied_field);
  // H = grad(phi): centred differences of the potential give the field.
  const double step = 1e-4 * radius;
  const double dphi_dx = (free_space_potential(cylinders, radius, applied_field, x + step, y) -
                          free_space_potential(cylinders, radius, applied_field, x - step, y)) /
                         (2 * step);
  const double dphi_dy =
      (solution.potential(x, y + step) - solution.potential(x, y - step)) / (2 * step);
  EXPECT_NEAR(dphi_dx, field[0], 1e-7 * applied_field);
  EXPECT_NEAR(dphi_dy, field[1], 1e-7 * applied_field);
  // Fixed order through the options.
  MultipoleOptions fixed;
  fixed.order = 12;
  EXPECT_EQ(FreeSpaceMultipoleSolution::converged(cylinders, radius, applied_field, fixed).order(),
            12);
}

TEST(Api, RejectsInvalidInput) {
  EXPECT_THROW(free_space_loads(pair(2.0, true, 1), radius, applied_field, vacuum_permeability),
               std::invalid_argument);
  EXPECT_THROW(free_space_loads(pair(1.5, true, 1), radius, applied_field, vacuum_permeability),
               std::invalid_argument);
  EXPECT_THROW(free_space_loads({{0, 0, 1}}, -radius, applied_field, vacuum_permeability),
               std::invalid_argument);
  EXPECT_THROW(free_space_loads({{0, 0, -1.5}}, radius, applied_field, vacuum_permeability),
               std::invalid_argument);
  // No applied field: no magnetisation, no force, no iteration.
  const auto unmagnetised = free_space_loads(pair(2.1, true, 1000), radius, 0, vacuum_permeability);
  EXPECT_EQ(unmagnetised[1].force_y, 0);
  MultipoleOptions negative;
  negative.order = -3;
  EXPECT_THROW(free_space_loads({{0, 0, 1}}, radius, applied_field, vacuum_permeability, negative),
               std::invalid_argument);
}
