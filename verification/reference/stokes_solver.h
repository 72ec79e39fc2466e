#pragma once
// Taylor-Hood (Q_k/Q_{k-1}) Stokes solver for a fluid bounded by rigid boundaries: cylinders,
// channel walls, an annulus' outer circle. deal.II types; the plain-data interfaces are
// stokes_cylinder.h (one cylinder) and stokes_chain.h (N cylinders). It solves
//   -div sigma = f,  div u = 0,  sigma = -p I + eta (grad u + grad u^T)
// on the triangulation's cells, with velocity Dirichlet data on every rigid boundary b
// (the rigid motion u = (u_x, u_y) + Omega_b e_z x (x - c_b) about its centre c_b),
// optionally periodic in x between two boundary ids, one pressure DoF pinned (no imposed
// pressure drop), MappingQ(k) (the caller attaches the manifolds), SparseDirectUMFPACK: one
// factorisation, one back-substitution per set of boundary motions.
//
// Load on a rigid boundary b (per unit depth; force on the body from the fluid, torque
// about c_b, counter-clockwise positive), with n_b = -n_fluid the body's outward normal:
//   boundary form  F = oint sigma n_b ds,  T = oint (x - c_b) x (sigma n_b) ds;
//   volume form    F . e = -int_fluid sigma(u_h, p_h) : grad v_h dx + int f . v_h dx,
//                  v_h the FE function equal to the rigid test motion e (e_x, e_y, or
//                  e_z x (x - c_b)) at b's velocity DoFs and 0 at all others (the weak
//                  residual, or reaction, form; it converges like h^(2k), the boundary
//                  form like h^k).
#include "verification/reference/stokes_cylinder.h"

#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <optional>
#include <utility>
#include <vector>

namespace magchain::reference {

/// A boundary that moves rigidly: its boundary id and the centre of its rotation and torque.
struct RigidBoundary {
  dealii::types::boundary_id id;
  dealii::Point<2> center;
};

/// u = (u_x, u_y) + omega e_z x (x - c).
struct RigidMotion {
  double u_x = 0, u_y = 0, omega = 0;
};

/// Data of one solve: the motion of every rigid boundary (in the solver's order) and a
/// body force f = rho g along x on the fluid [N/m^3].
struct BoundaryMotion {
  std::vector<RigidMotion> rigid;
  double body_force_x = 0;
};

class StokesSolver {
public:
  /// periodic_x: the boundary ids of x = x0 and x = x0 + L (matched by translation in x).
  StokesSolver(
      dealii::Triangulation<2>& triangulation, std::vector<RigidBoundary> boundaries,
      double viscosity, const StokesOptions& options,
      std::optional<std::pair<dealii::types::boundary_id, dealii::types::boundary_id>> periodic_x);

  /// Assembles and factorises once; returns the solution (u, p) of each motion.
  std::vector<dealii::Vector<double>> solve(const std::vector<BoundaryMotion>& motions);

  /// Force and torque on rigid boundary `b` (index into the constructor's list), both forms;
  /// body_force_x must be the one `solution` was computed with (volume form).
  StokesLoad load(const dealii::Vector<double>& solution, std::size_t b,
                  double body_force_x = 0) const;

  /// (1/L) int_fluid u_x dx, L the x extent of the mesh [m^2/s].
  double flux(const dealii::Vector<double>& solution) const;

  /// Viscous dissipation per unit depth int_fluid 2 eta D(u):D(u) dx [W/m], D = sym grad u.
  double dissipation(const dealii::Vector<double>& solution) const;

  unsigned int n_dofs() const { return dof_handler_.n_dofs(); }

  /// Largest |b - A x| / |b| of the last solve's systems, after iterative refinement.
  double relative_residual() const { return relative_residual_; }

  /// Iterative refinement runs while |b - A x| / |b| exceeds this.
  static constexpr double residual_tolerance = 1e-11;

private:
  void make_constraints(const BoundaryMotion& motion,
                        dealii::AffineConstraints<double>& constraints);

  std::vector<RigidBoundary> boundaries_;
  double viscosity_;
  dealii::FESystem<2> fe_;
  dealii::MappingQ<2> mapping_;
  dealii::DoFHandler<2> dof_handler_;
  std::optional<std::pair<dealii::types::boundary_id, dealii::types::boundary_id>> periodic_x_;
  dealii::types::global_dof_index pinned_pressure_dof_;
  double relative_residual_ = 0;
};

} // namespace magchain::reference
