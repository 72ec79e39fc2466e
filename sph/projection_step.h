// Pressure projection (incompressible SPH) for SPH/pressure step = projection: an incremental
// projection in the form of Cummins & Rudman (1999, J. Comput. Phys. 152) and Shao & Lo
// (2003, Adv. Water Resour. 26) with the implicit viscous predictor of implicit_viscosity.h.
// The fluid has its rest density rho0 and volume V_i = m_i / rho0; p^n is the last step's
// pressure. Per step, with k the kick (dt; dt/2 in the first step):
//   a*_i  = g + b-terms - (1/m_i) sum_j V_i V_j (p^n_i + p^n_j) grad_i W_ij + viscous at u*,
//   u*_i  = v_i + k a*_i                                         (the implicit viscous solve)
//   (1/rho0) lap(dp)_i = (div(u*)_i - alpha (n_i / n_0 - 1) / k) / k,
//   div(u*)_i = sum_j V_j (u*_j - u*_i) . grad_i W_ij,
//   u_i   = u*_i - (k/m_i) sum_j V_i V_j (dp_i + dp_j) grad_i W_ij,   p^{n+1} = p^n + dp.
// n_i = sum_j V_j W_ij (boundary particles and i itself included) against its value n_0 on
// the initial lattice: the density-invariance term of Asai et al. (2012, J. Appl. Mech. 15)
// with relaxation alpha (FluidModel::projection_density_relaxation), which the divergence
// condition alone lacks: without it the positions' errors accumulate, and fluid particles
// drift into the cylinders (cases/table1_chain8.prm at a/dp = 18.75: inside one by 1.6 dp
// after 4 steps of 0.25 h/U).
// grad_i W_ij in the divergence and the gradient is scaled by (1/M_i + 1/M_j)/2, M_i =
// -1/2 sum_j V_j r_ij . grad_i W_ij (1 for the continuous kernel, 3 % off on the lattice at
// h = 1.3 dp): without it the lattice's gradient and divergence are both 3 % off and the
// projection leaves 6 % of a removed gradient field at any resolution (the test of it).
// lap is the Morris operator of the viscous term (fluid_forces.h) with its second-moment
// correction: V_i lap(p)_i = -sum_j c_ij (p_i - p_j), c_ij = -V_i V_j 2 G_ij (1/K_i + 1/K_j)/2,
// over fluid pairs only: a boundary particle j (wall or body) takes p_j = p_i there (mirror:
// homogeneous Neumann, dp/dn = 0), which keeps the system symmetric. In the pressure
// gradient it takes the Shepard average of its fluid neighbours, p_j = sum_f beta_jf p_f
// (Adami et al. 2012 without the hydrostatic term, wall_boundary.h), which keeps the
// tangential gradient beside a wall complete (with the mirror it lacks the wall side's
// pairs). In the divergence it has its rigid velocity (no penetration): the solved body
// velocity q^{n+1/2} of a body of the monolithic viscous step, else its prescribed motion at
// t_n. The projection is approximate (the Laplacian is not the divergence of the discrete
// gradient): what divergence it leaves enters the next step's right-hand side. The system
//   sum_j c_ij (dp_i - dp_j) = -rho0 V_i div(u*)_i / k
// is symmetric positive semi-definite, singular by the constant (periodic in x, Neumann at
// every boundary): it is solved on the mean-free subspace (right-hand side, iterates and
// preconditioned residuals made mean-free) by preconditioned conjugate gradients (Jacobi,
// Jacobi with the coarse correction of coarse_correction.h, or Eigen's incomplete Cholesky
// factor of the Laplacian), warm-started from the last step's dp.
// Each row gains V_i dp_i / (c^2 k^2): the equation of state of the weakly compressible
// step taken implicitly (p^{n+1} = p^n - rho0 c^2 k div(u^{n+1}) gives exactly this
// Helmholtz form), c the scene's speed of sound (FluidModel::speed_of_sound): the density
// varies by the weakly compressible run's 1 %, while dt is no longer bound to c. Without it
// (incompressible) the free Table 1 chain at a/dp = 18.75 lost a fluid particle at step 5;
// with it that run goes on (SPH/pressure step = projection is this form; the unit tests use
// c = 1000 m/s, incompressible in effect).
// Fluid pockets enclosed between bodies form components of their own, each with its own
// constant null vector: every vector is kept mean-free per connected component (with the
// global mean only, such a pocket's block is inconsistent and the iteration diverged: held
// Table 1 chain at a/dp = 18.75, step 4).
// Bodies solved with the fluid (the monolithic viscous step) are in the same system: dp
// changes a free body's velocity by dQ = k B F(dp), F the mirrored pressure's load
// F_s = 2 sum_i V_i dp_i G_is (force, torque about the centre), G_is the divergence at i of
// the body's unit rigid velocities, B = (M + k (R + D))^-1 the bodies' mobility at the
// backward-Euler contact and film resistance R and traction correction D of the viscous
// step's body rows (so that the contact resists the pressure's push within the step); that
// dQ enters the divergence, so the system becomes
//   (A + 2 rho0 W B W^T) dp = b,   W_is = V_i G_is,
// still symmetric (a term of rank 3 per body, applied matrix-free), and the bodies' solved
// velocities become q* + dQ, where the body update evaluates R and D. Leaving dQ out (the
// body updated after the fluid under the load of dp) is unstable for a neutrally buoyant
// cylinder (added mass; cases/free_cylinder_shear.prm stopped at step 571-613).
// The pressure pairs are antisymmetric (fluid momentum conserved); the fluid-boundary pairs'
// reactions are the bodies' pressure loads (torque with the pair-midpoint lever, as in
// fluid_forces.h). The density is not integrated; the transport velocity (fluid_forces.h)
// keeps the particles ordered.
// Limitations: with a white-noise velocity field on particles jittered by 0.2 dp the
// incremental scheme grows by about 3 times a step whatever dt (the compact Laplacian is not
// the divergence of the discrete gradient for such modes, and p^n feeds them back); the free
// cylinder of cases/free_cylinder_shear.prm at a/dp = 16 loses a fluid particle through a
// wall at step 1,001. The tests, verify newtonian, the free cylinder at a/dp = 4 and 6, the
// held Table 1 chain at a/dp = 6 and the free one at 18.75 over gdot t = 0.1 run.
#pragma once

#include "cell_list.h"
#include "coarse_correction.h"
#include "implicit_viscosity.h"
#include "particle_system.h"
#include "rigid_boundary.h"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace magchain::sph {

enum class PressurePreconditioner { jacobi, incomplete_cholesky, two_level };

struct ProjectionSummary {
  unsigned int iterations = 0;  // conjugate-gradient iterations of this step
  double relative_residual = 0; // |r| / |b| at the end
  bool converged = true;
  double divergence_before = 0; // max_i |div(u*)_i| k (dimensionless volume change)
  double max_acceleration = 0;  // max |a_i| with the correction [m/s^2]
};

class PressureProjection {
public:
  PressureProjection();
  ~PressureProjection();
  PressureProjection(PressureProjection&&) noexcept;
  PressureProjection& operator=(PressureProjection&&) noexcept;

  /// Carries p^n and dp through the particles' reordering (new index k takes old order[k]).
  void reorder(const std::vector<std::uint32_t>& order);
  /// Neighbour rows of the fluid particles: gradient weights V_j grad_i W_ij and the
  /// Laplacian's c_ij (uses current_volume and, if corrected, inverse_viscous_moment).
  template <typename Kernel>
  void assemble(const ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                bool corrected);
  /// Adds -(1/m_i) sum_j V_i V_j (p^n_i + p^n_j) grad_i W_ij to a and its reaction to loads.
  void add_old_pressure_gradient(ParticleArrays& p, const std::vector<RigidMotion>& motions,
                                 std::vector<BodyLoad>& loads) const;
  /// Solves for dp from u* = v + k a (fluid), corrects a and the loads, p^{n+1} = p^n + dp,
  /// and writes p^{n+1} into p.pressure of the fluid particles.
  ProjectionSummary project(ParticleArrays& p, double kick, double rest_density,
                            const std::vector<RigidMotion>& motions, ImplicitBodySystem* bodies,
                            std::vector<BodyLoad>& loads, double tolerance,
                            unsigned int max_iterations);
  /// p^n of every particle (boundary particles: 0), in the particles' current order.
  const std::vector<double>& pressure() const { return pressure_; }
  /// The last dp (the next solve's first guess), in the same order.
  const std::vector<double>& increment() const { return increment_; }
  /// Restores p^n and dp (checkpoints), in the particles' current order.
  void restore(std::vector<double> pressure, std::vector<double> increment) {
    pressure_ = std::move(pressure);
    increment_ = std::move(increment);
  }
  void set_preconditioner(PressurePreconditioner preconditioner) {
    preconditioner_ = preconditioner;
  }
  /// Side of the two-level preconditioner's aggregates, in particle spacings.
  void set_aggregate_spacings(double spacings) { aggregate_spacings_ = spacings; }
  void set_density_relaxation(double alpha) { density_relaxation_ = alpha; }
  /// Incremental (p^n in the predictor, dp solved) or not (no pressure in the predictor, the
  /// whole p^{n+1} solved: first order in time, no feedback of p^n's spurious modes).
  void set_incremental(bool incremental) { incremental_ = incremental; }
  /// c of the implicit equation of state (0: incompressible).
  void set_compressibility_speed(double c) { compressibility_speed_ = c; }

private:
  // The stages of assemble().
  template <typename Kernel>
  void gather_pairs(const ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                    bool corrected);
  void scale_by_first_moment(const ParticleArrays& p);
  void build_laplacian(const ParticleArrays& p);
  // Adds the pressure-gradient pair forces of `field` to a and their reactions to loads;
  // returns max |a|^2.
  double add_gradient(ParticleArrays& p, const std::vector<double>& field,
                      const std::vector<RigidMotion>& motions, std::vector<BodyLoad>& loads) const;

  void setup_coarse_correction(const ParticleArrays& p);
  // The monolithic bodies' rows of the pressure system (see the top of this file).
  void setup_body_coupling(const ParticleArrays& p, const std::vector<RigidMotion>& motions,
                           const ImplicitBodySystem* bodies, double rest_density, double kick);
  void set_body_mobility(const ImplicitBodySystem& bodies, double kick);

  std::size_t stride_ = 64;
  std::vector<std::int32_t> slot_of_body_; // body -> its slot in the bodies' system, -1: none
  double length_ = 0;
  double support_ = 0; // the kernel's
  PressurePreconditioner preconditioner_ = PressurePreconditioner::jacobi;
  double aggregate_spacings_ = 4; // two-level: the aggregates' side in particle spacings
  std::vector<std::uint32_t> count_, column_;     // ELLPACK rows (fluid particles)
  std::vector<double> weight_x_, weight_y_;       // V_j grad_i W_ij
  std::vector<double> laplacian_;                 // c_ij (0 for boundary j); boundary rows: beta
  std::vector<double> first_moment_;              // 1/M_i of the gradient (see assemble)
  std::vector<double> number_density_;            // sum_j V_j W_ij, boundary included
  double lattice_density_ = 0;                    // its value on the initial square lattice
  double density_relaxation_ = 0;                 // alpha (see the top of this file)
  bool incremental_ = true;
  double compressibility_speed_ = 0;              // c of V_i dp_i / (c^2 k^2)
  std::vector<double> row_diagonal_;              // the Laplacian's diagonal per unknown
  std::vector<double> pressure_, increment_;      // p^n, the last dp (warm start)
  std::vector<double> scratch_;                   // reorder buffer
  std::vector<std::int64_t> fluid_index_;         // particle -> unknown, -1: boundary
  std::vector<double> boundary_vx_, boundary_vy_; // u* (fluid), rigid velocity (boundary)
  std::vector<RigidMotion> body_velocity_;        // per body, in the divergence
  mutable std::vector<BodyLoad> load_scratch_;
  mutable std::vector<double> boundary_field_; // the boundary particles' pressure
  struct Linear; // the CSR matrix and Eigen's solver (kept out of this header, see CMakeLists)
  std::unique_ptr<Linear> linear_;
};

} // namespace magchain::sph
