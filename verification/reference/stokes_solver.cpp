// Taylor-Hood Stokes solver with rigid boundaries (see stokes_solver.h for the problem, the
// conventions and both load forms).
#include "verification/reference/stokes_solver.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

namespace magchain::reference {

using namespace dealii;

namespace {

// u = (u_x, u_y) + omega e_z x (x - c), p component 0 (masked out anyway).
class RigidVelocity : public Function<2> {
public:
  RigidVelocity(const Point<2>& center, const RigidMotion& motion)
      : Function<2>(3), center_(center), motion_(motion) {}
  double value(const Point<2>& x, const unsigned int component) const override {
    if (component == 0)
      return motion_.u_x - motion_.omega * (x[1] - center_[1]);
    if (component == 1)
      return motion_.u_y + motion_.omega * (x[0] - center_[0]);
    return 0;
  }

private:
  Point<2> center_;
  RigidMotion motion_;
};

} // namespace

StokesSolver::StokesSolver(
    Triangulation<2>& triangulation, std::vector<RigidBoundary> boundaries, double viscosity,
    const StokesOptions& options,
    std::optional<std::pair<types::boundary_id, types::boundary_id>> periodic_x)
    : boundaries_(std::move(boundaries)), viscosity_(viscosity),
      fe_(FE_Q<2>(options.degree), 2, FE_Q<2>(options.degree - 1), 1),
      mapping_(options.mapping_degree == 0 ? options.degree : std::max(2u, options.mapping_degree)),
      dof_handler_(triangulation), periodic_x_(periodic_x),
      pinned_pressure_dof_(numbers::invalid_dof_index) {
  if (options.degree < 2)
    throw std::invalid_argument("StokesOptions::degree must be >= 2 (Taylor-Hood)");
}

std::vector<Vector<double>> StokesSolver::solve(const std::vector<BoundaryMotion>& motions) {
  for (const auto& motion : motions)
    if (motion.rigid.size() != boundaries_.size())
      throw std::invalid_argument("StokesSolver::solve: one rigid motion per rigid boundary");
  dof_handler_.distribute_dofs(fe_);
  DoFRenumbering::Cuthill_McKee(dof_handler_);
  const auto n = dof_handler_.n_dofs();

  // Homogeneous constraints fix the sparsity pattern and the pinned pressure DoF.
  AffineConstraints<double> homogeneous;
  pinned_pressure_dof_ = numbers::invalid_dof_index;
  make_constraints(BoundaryMotion{std::vector<RigidMotion>(boundaries_.size()), 0}, homogeneous);
  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, homogeneous, false);
  SparsityPattern sparsity;
  sparsity.copy_from(dsp);
  SparseMatrix<double> matrix(sparsity);

  std::vector<AffineConstraints<double>> constraints(motions.size());
  std::vector<Vector<double>> rhs(motions.size(), Vector<double>(n));
  for (std::size_t k = 0; k < motions.size(); ++k)
    make_constraints(motions[k], constraints[k]);

  const QGauss<2> quadrature(fe_.degree + 2);
  FEValues<2> fe_values(mapping_, fe_, quadrature,
                        update_gradients | update_values | update_JxW_values);
  const FEValuesExtractors::Vector velocity(0);
  const FEValuesExtractors::Scalar pressure(2);
  const unsigned int dofs_per_cell = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
  Vector<double> cell_rhs(dofs_per_cell), cell_force(dofs_per_cell);
  std::vector<types::global_dof_index> local_dofs(dofs_per_cell);
  std::vector<SymmetricTensor<2, 2>> eps(dofs_per_cell);
  std::vector<double> div(dofs_per_cell), psi(dofs_per_cell);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    cell_matrix = 0;
    cell_force = 0;
    for (unsigned int q = 0; q < quadrature.size(); ++q) {
      // MappingQ does not check the Jacobian in a Release build: an inverted cell (det J <= 0
      // at a quadrature point) would silently spoil the system.
      if (!(fe_values.JxW(q) > 0))
        throw std::runtime_error("StokesSolver: a cell of the mapped mesh is inverted (det J <= 0 "
                                 "at a quadrature point, cell centre " +
                                 std::to_string(cell->center()[0]) + ", " +
                                 std::to_string(cell->center()[1]) + ")");
      for (unsigned int i = 0; i < dofs_per_cell; ++i) {
        eps[i] = fe_values[velocity].symmetric_gradient(i, q);
        div[i] = fe_values[velocity].divergence(i, q);
        psi[i] = fe_values[pressure].value(i, q);
        // int e_x . phi_i: the load vector of a unit body force along x
        cell_force(i) += fe_values[velocity].value(i, q)[0] * fe_values.JxW(q);
      }
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        for (unsigned int j = 0; j < dofs_per_cell; ++j)
          cell_matrix(i, j) +=
              (2 * viscosity_ * (eps[i] * eps[j]) - div[i] * psi[j] - psi[i] * div[j]) *
              fe_values.JxW(q);
    }
    cell->get_dof_indices(local_dofs);
    // The matrix does not depend on the Dirichlet values: assemble it with the first
    // motion's constraints, the other right-hand sides from the same cell matrices.
    cell_rhs.equ(motions[0].body_force_x, cell_force);
    constraints[0].distribute_local_to_global(cell_matrix, cell_rhs, local_dofs, matrix, rhs[0]);
    for (std::size_t k = 1; k < motions.size(); ++k) {
      cell_rhs.equ(motions[k].body_force_x, cell_force);
      constraints[k].distribute_local_to_global(cell_rhs, local_dofs, rhs[k], cell_matrix);
    }
  }

  SparseDirectUMFPACK direct;
  direct.initialize(matrix);
  std::vector<Vector<double>> solutions;
  relative_residual_ = 0;
  Vector<double> residual(n), correction(n);
  for (std::size_t k = 0; k < motions.size(); ++k) {
    Vector<double> solution = rhs[k];
    direct.solve(solution);
    // The saddle-point matrix is badly scaled in SI units (velocity block ~ eta, divergence
    // block ~ h): check |b - A x| / |b| and refine iteratively (one back-substitution a
    // step) where the factorisation lost accuracy.
    const double rhs_norm = rhs[k].l2_norm();
    double relative = matrix.residual(residual, solution, rhs[k]) / rhs_norm;
    for (int step = 0; step < 5 && relative > residual_tolerance; ++step) {
      correction = residual;
      direct.solve(correction);
      solution += correction;
      relative = matrix.residual(residual, solution, rhs[k]) / rhs_norm;
    }
    if (!(relative <= 1e3 * residual_tolerance))
      throw std::runtime_error("StokesSolver: the direct solve left a relative residual of " +
                               std::to_string(relative));
    relative_residual_ = std::max(relative_residual_, relative);
    constraints[k].distribute(solution);
    solutions.push_back(std::move(solution));
  }
  return solutions;
}

void StokesSolver::make_constraints(const BoundaryMotion& motion,
                                    AffineConstraints<double>& constraints) {
  constraints.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints);
  if (periodic_x_)
    DoFTools::make_periodicity_constraints(dof_handler_, periodic_x_->first, periodic_x_->second, 0,
                                           constraints);
  const ComponentMask velocity_mask = fe_.component_mask(FEValuesExtractors::Vector(0));
  for (std::size_t b = 0; b < boundaries_.size(); ++b)
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, boundaries_[b].id,
                                             RigidVelocity(boundaries_[b].center, motion.rigid[b]),
                                             constraints, velocity_mask);
  // Velocity is prescribed on every non-periodic boundary, so p is fixed up to a constant
  // (which exerts no force or torque): pin one pressure DoF that nothing else constrains.
  if (pinned_pressure_dof_ == numbers::invalid_dof_index) {
    std::vector<types::global_dof_index> local_dofs(fe_.n_dofs_per_cell());
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      cell->get_dof_indices(local_dofs);
      for (unsigned int i = 0; i < local_dofs.size(); ++i)
        if (fe_.system_to_component_index(i).first == 2 &&
            !constraints.is_constrained(local_dofs[i])) {
          pinned_pressure_dof_ = local_dofs[i];
          break;
        }
      if (pinned_pressure_dof_ != numbers::invalid_dof_index)
        break;
    }
  }
  constraints.add_line(pinned_pressure_dof_);
  constraints.close();
}

// The volume (reaction) form of a rigid test motion v_h (at b's velocity DoFs, 0 at all
// others) follows from the weak form int sigma : grad v = int f . v + oint (sigma n_fluid) . v
// over the fluid, with n_b = -n_fluid on b:
//   oint (sigma n_b) . v_h ds = -int sigma(u_h, p_h) : grad v_h dx + int f . v_h dx.
StokesLoad StokesSolver::load(const Vector<double>& solution, std::size_t b,
                              double body_force_x) const {
  StokesLoad l;
  const FEValuesExtractors::Vector velocity(0);
  const FEValuesExtractors::Scalar pressure(2);
  const RigidBoundary& boundary = boundaries_.at(b);

  // Boundary form: oint sigma n_b ds and oint r x (sigma n_b) ds.
  const QGauss<1> face_quadrature(fe_.degree + 2);
  FEFaceValues<2> face_values(mapping_, fe_, face_quadrature,
                              update_values | update_gradients | update_quadrature_points |
                                  update_normal_vectors | update_JxW_values);
  std::vector<Tensor<2, 2>> grad_u(face_quadrature.size());
  std::vector<double> p(face_quadrature.size());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == boundary.id) {
        face_values.reinit(cell, f);
        face_values[velocity].get_function_gradients(solution, grad_u);
        face_values[pressure].get_function_values(solution, p);
        for (unsigned int q = 0; q < face_quadrature.size(); ++q) {
          Tensor<2, 2> sigma = viscosity_ * (grad_u[q] + transpose(grad_u[q]));
          sigma[0][0] -= p[q];
          sigma[1][1] -= p[q];
          const Tensor<1, 2> traction = -(sigma * face_values.normal_vector(q));
          const Tensor<1, 2> r = face_values.quadrature_point(q) - boundary.center;
          const double ds = face_values.JxW(q);
          l.force_x.boundary += traction[0] * ds;
          l.force_y.boundary += traction[1] * ds;
          l.torque.boundary += (r[0] * traction[1] - r[1] * traction[0]) * ds;
        }
      }

  // Volume (reaction) form, one rigid test motion per component; only cells touching the
  // boundary contribute.
  const QGauss<2> quadrature(fe_.degree + 2);
  FEValues<2> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_JxW_values);
  std::vector<Tensor<2, 2>> grad_uh(quadrature.size()), grad_v(quadrature.size());
  std::vector<Tensor<1, 2>> v(quadrature.size());
  std::vector<double> ph(quadrature.size());
  Vector<double> local_test(fe_.n_dofs_per_cell());
  auto reaction = [&](const RigidMotion& test_motion) {
    std::map<types::global_dof_index, double> values;
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, boundary.id,
                                             RigidVelocity(boundary.center, test_motion), values,
                                             fe_.component_mask(velocity));
    Vector<double> test(dof_handler_.n_dofs());
    for (const auto& [dof, value] : values)
      test[dof] = value;
    double sum = 0;
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      cell->get_dof_values(test, local_test);
      if (local_test.linfty_norm() == 0)
        continue;
      fe_values.reinit(cell);
      fe_values[velocity].get_function_gradients(solution, grad_uh);
      fe_values[pressure].get_function_values(solution, ph);
      fe_values[velocity].get_function_gradients(test, grad_v);
      fe_values[velocity].get_function_values(test, v);
      for (unsigned int q = 0; q < quadrature.size(); ++q) {
        const Tensor<2, 2> sym = viscosity_ * (grad_uh[q] + transpose(grad_uh[q]));
        sum += (-(scalar_product(sym, grad_v[q]) - ph[q] * trace(grad_v[q])) +
                body_force_x * v[q][0]) *
               fe_values.JxW(q);
      }
    }
    return sum;
  };
  l.force_x.volume = reaction({1, 0, 0});
  l.force_y.volume = reaction({0, 1, 0});
  l.torque.volume = reaction({0, 0, 1});
  return l;
}

// For rigid boundaries at rest in x (no flow through walls or circles) the flux through
// every section x = const is the same (div u = 0), so this is that flux.
double StokesSolver::flux(const Vector<double>& solution) const {
  const FEValuesExtractors::Vector velocity(0);
  const QGauss<2> quadrature(fe_.degree + 2);
  FEValues<2> fe_values(mapping_, fe_, quadrature, update_values | update_JxW_values);
  std::vector<Tensor<1, 2>> u(quadrature.size());
  double sum = 0, x_min = 1e300, x_max = -1e300;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    fe_values[velocity].get_function_values(solution, u);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      sum += u[q][0] * fe_values.JxW(q);
    for (const auto vertex : cell->vertex_indices()) {
      x_min = std::min(x_min, cell->vertex(vertex)[0]);
      x_max = std::max(x_max, cell->vertex(vertex)[0]);
    }
  }
  return sum / (x_max - x_min);
}

double StokesSolver::dissipation(const Vector<double>& solution) const {
  const FEValuesExtractors::Vector velocity(0);
  const QGauss<2> quadrature(fe_.degree + 2);
  FEValues<2> fe_values(mapping_, fe_, quadrature, update_gradients | update_JxW_values);
  std::vector<SymmetricTensor<2, 2>> strain_rate(quadrature.size());
  double sum = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    fe_values[velocity].get_function_symmetric_gradients(solution, strain_rate);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      sum += 2 * viscosity_ * (strain_rate[q] * strain_rate[q]) * fe_values.JxW(q);
  }
  return sum;
}

} // namespace magchain::reference
