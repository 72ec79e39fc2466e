// Sub-grid lubrication between cylinders, and between a cylinder and a channel wall, in
// gaps narrower than the SPH resolves.
//
// Physics. A gap h << a between two rigid surfaces holds a thin film whose flow is
// Reynolds' lubrication flow. Per unit depth, for a gap h(x) = h0 + x^2 / (2 R) between
// surfaces of reduced radius R (1/R = 1/a + 1/a for two cylinders of radius a, R = a for a
// cylinder and a plane wall), the leading-order resistances are (Reynolds' equation
// integrated with I_n = int h^-n dx: I_1 = pi sqrt(2R/h0), h0 I_2 = I_1 / 2,
// h0^2 I_3 = 3 I_1 / 8):
//   squeeze:    F_n = -c_n V_n,   c_n = 3 sqrt(2) pi eta (R/h0)^(3/2)             (1)
//               (V_n the rate of opening of the gap);
//   tangential: in the frame in which the gap is steady (the film's mid-point), with U_1,
//               U_2 the tangential velocities of the two surfaces at the gap, the film
//               dissipates  P = 2 c_t (U_1^2 + U_2^2),  c_t = pi eta sqrt(2R/h0)      (2)
//               (pressure and shear together; the net tangential force on surface 1 is
//               -c_t (U_1 - U_2), its torque -2 l c_t U_1, l the arm to the gap).
// The film thus adds to the bodies' equations of motion the linear resistance
//   f = drive - R q,    q = (v_x, v_y, omega) of every cylinder,                   (3)
//   R = sum over gaps [ c_n g_n g_n^T + 2 c_t (g_1 g_1^T + g_2 g_2^T) ],
// where g_n . q = V_n and g_1 . q, g_2 . q are U_1, U_2 relative to the gap's mid-point,
// with the arm l = a + h0/2 from each centre (the film's mid-plane: R is symmetric, positive
// semi-definite, and the pair's forces and torques conserve linear and angular momentum
// exactly). A moving wall enters through `drive` (its velocity in U_2).
//
// Sub-grid. The SPH carries the hydrodynamic interaction of two surfaces as long as fluid
// particles sit between them; a gap narrower than the particle spacing dp holds none, and
// its film is missing. The film force is added only below a cut-off gap h_c (about dp):
// c(h) = c_Reynolds(max(h, h_min)) - c_Reynolds(h_c) for h < h_c, 0 above, so that it
// rises continuously from zero where the SPH stops resolving the gap (the form used for SPH
// suspensions by Bian & Ellero, Comput. Phys. Commun. 185 (2014) 53, and Vazquez-Quesada &
// Ellero, J. Non-Newton. Fluid Mech. 233 (2016) 37). h_min stands for surface roughness: the
// coefficients stop growing below it (the contact force keeps the gap open anyway).
//
// The resistance is stiff (c_n dt / m of order one at the gaps the contact force holds), so
// the bodies' update treats (3) implicitly (RigidCylinderDynamics::advance).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace magchain::sph {

struct LubricationModel {
  double viscosity = 0;   // eta [Pa s]
  double cutoff_gap = 0;  // h_c [m]; 0: no lubrication
  double minimum_gap = 0; // h_min [m]
  bool walls = true;      // also between cylinders and the walls y = 0, y = H
  bool active() const { return cutoff_gap > 0 && viscosity > 0; }
};

/// Leading-order Reynolds resistances (1), (2) of a gap h0 between surfaces of reduced
/// radius R, per unit depth: normal c_n [N s/m^2] and tangential c_t [N s/m^2].
struct GapResistance {
  double normal = 0, tangential = 0;
};
GapResistance reynolds_gap_resistance(double viscosity, double reduced_radius, double gap);

/// The sub-grid part: Reynolds' resistance at max(gap, h_min) less that at h_c, below h_c.
GapResistance subgrid_gap_resistance(const LubricationModel& model, double reduced_radius,
                                     double gap);

/// One lubricated gap: cylinders `first` and `second`, or cylinder `first` and a wall.
struct LubricatedGap {
  enum class Partner { cylinder, bottom_wall, top_wall };
  std::size_t first = 0, second = 0; // cylinder indices (second: cylinders only)
  Partner partner = Partner::cylinder;
  double normal_x = 0, normal_y = 0; // unit normal from the partner towards `first`
  double gap = 0;                    // h0 [m]
  double arm = 0;                    // l = a + h0/2 [m]
  GapResistance resistance;          // sub-grid c_n, c_t
};

/// The gaps narrower than h_c among cylinders of radius a at `centres` (x periodic with
/// `length`, walls at y = 0 and y = height), written into `gaps` (cleared first).
void find_lubricated_gaps(const std::vector<std::array<double, 2>>& centers, double radius,
                          double length, double height, const LubricationModel& model,
                          std::vector<LubricatedGap>& gaps);

/// The resistance form (3) for `cylinder_count` cylinders: resistance (3N x 3N, row r at
/// resistance[r * 3N]) and drive (3N), unknowns ordered (v_x, v_y, omega) per cylinder; the
/// walls move along x at `bottom_wall_velocity` and `top_wall_velocity` [m/s]. Plain
/// vectors: sph/ is built with -march=native, the rest of the program is not, and Eigen
/// 3.4 aligns heap blocks differently in the two (sph/CMakeLists.txt), so no Eigen-owned
/// memory crosses the library's interface.
void assemble_lubrication(const std::vector<LubricatedGap>& gaps, std::size_t cylinder_count,
                          double bottom_wall_velocity, double top_wall_velocity,
                          std::vector<double>& resistance, std::vector<double>& drive);

/// x force of the films on the two walls [N/m] (the reaction of the cylinders' wall-gap
/// forces) for cylinder velocities `velocities` (3N, as above).
std::array<double, 2> wall_lubrication_forces(const std::vector<LubricatedGap>& gaps,
                                              const std::vector<double>& velocities,
                                              double bottom_wall_velocity,
                                              double top_wall_velocity);

} // namespace magchain::sph
