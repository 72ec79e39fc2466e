// Implicit viscous step (optional): the theta method, SPH/viscous step = implicit (backward
// Euler, theta = 1) or crank-nicolson (theta = 1/2).
//
// The explicit step needs dt <= f h^2 / nu (f = 0.125, 0.0625 beside narrow gaps), far below
// the acoustic CFL limit at the Table 1 resolutions. Here the Morris
// viscous term (fluid_forces.h) of every fluid particle i is taken at the theta-weighted
// velocity ubar = theta u + (1 - theta) v^{n-1/2} of the new half-step velocity u = v^{n+1/2}
// and the old one, the other rates at t_n as before:
//   m_i (u_i - v_i^{n-1/2}) / k = m_i a_rest,i + sum_j c_ij (ubar_j - ubar_i),     k = dt
//   (k = dt/2 in the first, half, kick).
// Leap-frog evaluates the explicit viscous term at v^n; theta = 1/2 replaces v^n by the mean
// of v^{n-1/2} and v^{n+1/2}, an O(dt^2) change, so the step stays second order in time
// (theta = 1: first order, error O(dt) in every transient and in a flow whose particles
// accelerate along their paths, as past the cylinders of a chain). Both are A-stable; theta =
// 1 also damps the stiffest modes (amplification -> 0 as dt c/m -> infinity), theta = 1/2
// keeps them at |amplification| < 1 but close to 1 for dt far beyond the explicit limit.
// The pair coefficient is
//   c_ij = -V_i V_j 2 eta G_ij (1/K_i + 1/K_j)/2 >= 0,  G_ij = r_ij.grad_i W_ij/(r_ij^2 + 0.01 h^2)
// (1/K_i towards a boundary particle, as in the explicit form). For a boundary neighbour j,
// u_j is its no-slip ghost velocity (wall_boundary.cpp) taken at the same velocity,
//   w_j(u) = g_j - sum_f beta_jf u_f,   beta_jf = W_jf / sum_f' W_jf'   (Shepard weights),
// with g_j the body's rigid-velocity part: held at t_n, a ghost that mirrors an oscillating
// fluid velocity (the leap-frog prediction doubles it) drives particles in narrow gaps,
// whose neighbours are mostly body particles, unstable. The linear system
//   (m_i / k + sum_j c_ij) u_i - sum_{j fluid} c_ij u_j + sum_{j boundary} c_ij sum_f beta_jf u_f
//       = m_i / k (v_i^{n-1/2} + k a_rest,i) + sum_{j boundary} c_ij g_j
// (c_ij scaled by theta on the left, the old-velocity part (1 - theta) sum_j c_ij (w_j(v) -
// v_i) added on the right) is strictly diagonally dominant (each row's diagonal exceeds the
// sum of its off-diagonal magnitudes by m_i/k + 2 theta sum_j c_ij beta_ji) but not symmetric; it
// is solved with BiCGSTAB preconditioned by Jacobi or by Jacobi with the coarse correction of
// coarse_correction.h (SPH/implicit viscous preconditioner = two-level: at dt nu / h^2 >> 1
// the diffusion's long waves set Jacobi's iteration count), both velocity components in one
// pass, on the
// pair coefficients stored per row (ELLPACK), in single precision since the matrix-vector
// products are limited by memory traffic (docs/performance.md). c_ij and beta_jf are rounded
// once, at assembly, and every sum (diagonal, right-hand side, the final pair forces) uses
// the rounded values: the discrete operator is an SPH operator with coefficients within float
// rounding of the double ones, and c_ij, c_ji round the same double, so the pairs stay
// antisymmetric.
// The viscous acceleration is then evaluated from the pair terms at ubar and w(ubar), so that the
// fluid pairs conserve momentum and the body loads are the exact reaction of the fluid-boundary
// pairs whatever the solver tolerance; each fluid particle's v^{n+1/2} is u up to the residual. The
// old-velocity ghosts w(v^{n-1/2}) use the body velocity g_j at t_n, like the new ones. The torque
// takes the pair midpoint as the lever (fluid_forces.h). A steady state is the same as the explicit
// scheme's: only transients differ, by O(k) (theta = 1) or O(k^2) (theta = 1/2).
//
// Monolithic body coupling (SPH/body coupling = monolithic, ImplicitBodySystem): the free
// bodies' velocities q = (V, omega) are unknowns of the same system. A ghost's rigid part is
// linear in them, g_j = (1 + sum_f beta_jf) V + omega x rho_j, rho_j = (r_j - c) + sum_f
// beta_jf (r_f - c) (wall_boundary.cpp), and each free body adds Newton-Euler rows
//   M (q - q^{n-1/2}) / k = F_ext + F_p + sum_{i, j in body} -c_ij (w_j(ubar, qbar) - ubar_i)
//                           - D omegabar + drive - R q
// (force, and torque with the pair-midpoint lever; F_p the pressure load of this step, D = 2 pi
// eta a^2 the traction correction of rigid_cylinders.h, drive - R q the film and linearised
// contact of rigid_cylinders.h at backward Euler). Fluid and bodies then share the theta
// method, so the body update is as stable as the fluid's (the partitioned update needs
// dt 2 K a^2 / I < 2 for the rotation, BodyLoad::viscous_coupling K) and Crank-Nicolson applies
// to free bodies. The rotation unknown is a omega and the torque row is divided by a, so that
// all rows are forces per unit length in the residual. Rotation couples the x and y components:
// with bodies the BiCGSTAB runs as one iteration over all unknowns.
#pragma once

#include "cell_list.h"
#include "coarse_correction.h"
#include "fluid_forces.h"
#include "particle_system.h"
#include "rigid_boundary.h"
#include "rigid_cylinders.h"

#include <array>
#include <cstdint>
#include <vector>

namespace magchain::sph {

/// A body whose velocity is solved with the fluid's (monolithic coupling, see above).
struct ImplicitBody {
  std::size_t body = 0;                            // index into motions and loads
  std::array<bool, 3> free{{false, false, false}}; // v_x, v_y, omega solved (else prescribed)
  std::array<double, 3> inertia{{0, 0, 0}};        // m, m, I [kg/m, kg/m, kg m]
  std::array<double, 3> velocity{{0, 0, 0}};       // q^{n-1/2} (free), the prescribed value (else)
  std::array<double, 3> external_load{{0, 0, 0}};  // loads at t_n besides the fluid's and R's
  double rotational_damping = 0; // D of the torque -D omega (traction correction) [N s]
  double radius = 1;             // a [m]: unknown a omega, torque row / a
};

struct ImplicitBodySystem {
  std::vector<ImplicitBody> bodies;
  const LinearResistance* resistance = nullptr; // f = drive - R q (3 per body), backward Euler
  std::vector<double> new_velocity;             // out: q^{n+1/2}, 3 per body
};

struct ImplicitViscousSummary {
  unsigned int iterations = 0;  // BiCGSTAB iterations of this step (both components at once)
  double relative_residual = 0; // |r| / |b| at the end (the larger of the two components)
  double max_viscous_rate = 0;  // max_i sum_j c_ij / m_i (boundary pairs twice) [1/s]
  double max_acceleration = 0;  // max |a_i| with the viscous part [m/s^2]
  bool converged = true;
};

class ImplicitViscousStep {
public:
  /// Adds the implicit viscous acceleration to p.ax, p.ay of the fluid particles (which
  /// hold a_rest on entry: compute_fluid_rates_symmetric() with zero viscosity) and the
  /// viscous loads to `loads`. Uses p.vx, p.vy (v^{n-1/2}), p.velocity_x/y (v^n, first
  /// guess), p.viscous_vx/vy (boundary: ghost velocities), p.current_volume and
  /// p.inverse_viscous_moment. `kick` is the step that advance() will apply to v. The
  /// boundary particles' viscous_vx/vy become the ghost velocities w(ubar). `theta` in
  /// [1/2, 1]: 1 backward Euler, 1/2 Crank-Nicolson. `bodies` (optional): bodies solved with
  /// the fluid; `loads` must then hold the fluid's pressure load of this step on entry, and
  /// bodies->new_velocity receives their q^{n+1/2}.
  template <typename Kernel>
  ImplicitViscousSummary
  apply(ParticleArrays& p, const CellList& cells, const Kernel& kernel, const ViscousModel& viscous,
        double kick, double theta, const std::vector<RigidMotion>& motions,
        std::vector<BodyLoad>& loads, double tolerance, unsigned int max_iterations = 1000,
        ImplicitBodySystem* bodies = nullptr);

  /// Jacobi (false) or Jacobi with the coarse correction of coarse_correction.h (true), whose
  /// aggregates have a side of `aggregate_spacings` particle spacings.
  void set_two_level(bool two_level, double aggregate_spacings = 4) {
    two_level_ = two_level;
    aggregate_spacings_ = aggregate_spacings;
  }

private:
  template <typename Kernel>
  bool assemble(const ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                const ViscousModel& viscous);
  // The stages of apply(), in order.
  template <typename Kernel>
  void size_and_assemble(const ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                         const ViscousModel& viscous);
  void setup_body_unknowns(const ParticleArrays& p, const std::vector<RigidMotion>& motions,
                           double kick, int threads);
  void rigid_ghost_parts(const ParticleArrays& p, const std::vector<RigidMotion>& motions);
  void old_viscous_part(const ParticleArrays& p);
  void setup_coarse_correction(const ParticleArrays& p);
  double fluid_rows(const ParticleArrays& p, double kick, double theta, bool old_part);
  void body_rows(const ParticleArrays& p, const std::vector<RigidMotion>& motions,
                 const std::vector<BodyLoad>& loads, double theta, bool old_part, int threads);
  void theta_velocities(ParticleArrays& p, double theta, bool old_part);
  double viscous_pair_forces(ParticleArrays& p, const std::vector<RigidMotion>& motions,
                             std::vector<BodyLoad>& loads, int threads);
  // A body unknown's scale l_c (1 for V, a for omega), whether it is solved, its old value.
  double unknown_scale(std::size_t row) const;
  bool unknown_is_free(std::size_t row) const;
  double old_body_unknown(std::size_t row) const;
  // out[2 j], out[2 j + 1] = -sum_f beta_jf u_f for every boundary particle j (u interleaved),
  // plus its body's part (1 + sum beta) V + omega x rho_j if the body is solved for; out = u
  // at the fluid particles
  void ghost_linear_part(const ParticleArrays& p, const std::vector<double>& u,
                         std::vector<double>& out) const;
  // out = (m/k) u + scale V(u) for both velocity components (interleaved; boundary entries
  // 0), V(u)_i = sum_j c_ij (u_i - u_j) with a boundary j's u_j its ghosts' linear part; A u
  // with scale = theta. Body rows (after the 2n particle entries): mass_scale (M/k + R) q +
  // viscous_scale (sum of the body's pair terms + D omega), scaled as described above;
  // prescribed components: the identity.
  void apply_matrix(const ParticleArrays& p, const std::vector<double>& u, std::vector<double>& out,
                    double mass_scale, double viscous_scale);
  // Per particle of a solved body: its slot and the rigid basis of its ghost (called by
  // apply(), which has set bodies_ and body_count_)
  void setup_bodies(const ParticleArrays& p, const std::vector<RigidMotion>& motions,
                    const ImplicitBodySystem& bodies);
  // The pair-midpoint lever (r_j - c) + (r_i - r_j)/2 of fluid particle i and a particle j of a
  // solved body (nearest periodic image)
  std::array<double, 2> pair_lever(const ParticleArrays& p, std::size_t i, std::size_t j) const;
  // BiCGSTAB for A u = b (both components), u holding the first guess; returns the iterations
  unsigned int solve(const ParticleArrays& p, const std::vector<double>& b, std::vector<double>& u,
                     double tolerance, unsigned int max_iterations, double& relative_residual,
                     bool& converged);

  // Rows (ELLPACK layout, `stride` slots each): a fluid particle's neighbours with c_ij; a
  // boundary particle's fluid neighbours with beta_jf (single precision, see above).
  std::size_t stride_ = 48;
  double inverse_kick_ = 0;
  double theta_ = 1;
  std::vector<std::uint32_t> count_, column_;
  std::vector<float> coefficient_;
  std::vector<double> row_sum_;           // sum_j c_ij
  std::vector<double> diagonal_;          // m_i / k + theta (sum_j c_ij + sum_j c_ij beta_ji)
  std::vector<double> coupling_sum_;      // sum_j c_ij (boundary pairs twice), for the rate
  std::vector<double> ghost_x_, ghost_y_; // g_j of the boundary particles
  // two entries per particle (x, y interleaved): the ghosts' linear part in apply_matrix,
  // the solution, the right-hand side and the BiCGSTAB vectors
  std::vector<double> ghost_work_, u_, b_, r_, r0_, p_, v_, s_, t_, y_, z_;
  std::vector<double> jacobi_; // the preconditioner's diagonal, one per unknown
  bool two_level_ = false;     // the coarse correction on top of Jacobi
  double aggregate_spacings_ = 4;
  CoarseCorrection coarse_;
  std::vector<BodyLoad> scratch_;
  // Monolithic body coupling: 3 unknowns per solved body after the 2n particle entries.
  std::size_t particle_entries_ = 0, body_count_ = 0;
  double length_ = 0;
  double support_ = 0; // the kernel's
  const ImplicitBodySystem* bodies_ = nullptr;
  std::vector<std::int32_t> slot_of_body_; // body index -> its slot in bodies_, -1: none
  std::vector<std::int32_t> body_slot_;    // per boundary particle: its body's slot, -1: none
  std::vector<std::uint8_t> touches_body_; // per particle: a fluid row with a body neighbour
  std::vector<double> translation_factor_; // 1 + sum_f beta_jf
  std::vector<double> lever_x_, lever_y_;  // r_j - c (nearest periodic image)
  std::vector<double> arm_x_, arm_y_;      // rho_j
  std::vector<double> body_mass_;          // M_c / (l_c^2 k) per body unknown
  std::vector<double> body_resistance_;    // R / (l_c l_d), free components only (3nb x 3nb)
  std::vector<double> body_scratch_;       // per-thread sums of the body rows
};

} // namespace magchain::sph
