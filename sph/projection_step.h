// Pressure projection (incompressible SPH) for SPH/pressure step = projection: an incremental
// projection (Cummins & Rudman 1999, J. Comput. Phys. 152; Shao & Lo 2003, Adv. Water
// Resour. 26) with the implicit viscous predictor of implicit_viscosity.h (docs/method.md,
// "Projection step"). The fluid has its rest density rho0 and volume V_i = m_i / rho0; p^n is
// the last step's pressure. Per step, with k the kick (dt; dt/2 in the first step):
//   a*_i  = g + b-terms - (1/m_i) sum_j V_i V_j (p^n_i + p^n_j) grad_i W_ij + viscous at u*,
//   u*_i  = v_i + k a*_i                                         (the implicit viscous solve)
//   (1/rho0) lap(dp)_i = (div(u*)_i - alpha (n_i / n_0 - 1) / k) / k,
//   div(u*)_i = sum_j V_j (u*_j - u*_i) . grad_i W_ij,
//   u_i   = u*_i - (k/m_i) sum_j V_i V_j (dp_i + dp_j) grad_i W_ij,   p^{n+1} = p^n + dp.
// - n_i = sum_j V_j W_ij against its value n_0 on the initial lattice: the density-invariance
//   term of Asai et al. (2012, J. Appl. Mech. 15), relaxation alpha, which keeps the
//   positions' errors from accumulating (the divergence condition alone does not).
// - grad_i W_ij is scaled by (1/M_i + 1/M_j)/2, M_i = -1/2 sum_j V_j r_ij . grad_i W_ij, so
//   that gradient and divergence are exact for linear fields on the lattice.
// - lap is the corrected Morris operator of the viscous term (fluid_forces.h):
//   V_i lap(p)_i = -sum_j c_ij (p_i - p_j), c_ij = -V_i V_j 2 G_ij (1/K_i + 1/K_j)/2, over
//   fluid pairs. A boundary particle takes p_j = p_i in the Laplacian (mirror: dp/dn = 0,
//   symmetric system), the Shepard average of its fluid neighbours in the gradient (Adami
//   et al. 2012), and its rigid velocity in the divergence (no penetration).
// - Each row gains V_i dp_i / (c^2 k^2): the weakly compressible equation of state taken
//   implicitly (p^{n+1} = p^n - rho0 c^2 k div(u^{n+1})), so that the density varies as in
//   the weakly compressible run while dt is no longer bound to c.
// - The system is symmetric positive semi-definite, singular by one constant per connected
//   fluid region (periodic in x, Neumann at every boundary): every vector is kept mean-free
//   per region, and conjugate gradients (Jacobi, two-level of coarse_correction.h, or
//   incomplete Cholesky) solve it from the last dp.
// - Free bodies of the monolithic viscous step are in the system: dp changes their velocity
//   by dQ = k B F(dp), F_s = 2 sum_i V_i dp_i G_is (G_is: the divergence at i of body s's
//   unit rigid velocities), B = (M + k (R + D))^-1 with the contact and film resistance R
//   and the traction correction D of their viscous rows, so that (A + 2 rho0 W B W^T) dp = b,
//   W_is = V_i G_is, stays symmetric (rank 3 per body, matrix-free). Leaving dQ out (the
//   body updated after the fluid) is unstable for a neutrally buoyant body (added mass).
// - The pressure pairs are antisymmetric (fluid momentum conserved); their fluid-boundary
//   reactions are the bodies' pressure loads. The density is not integrated.
// Known limits (docs/limitations.md, "The projection step"): the incremental scheme feeds
// p^n's spurious modes back, and the free Table 1 chain comes apart.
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
