#include "fem/flux_jump_estimator.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_interface_values.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>

namespace magchain::fem {

dealii::Vector<float> flux_jump_estimate(const dealii::Mapping<2>& mapping,
                                         const dealii::DoFHandler<2>& dof_handler,
                                         const dealii::Vector<double>& solution,
                                         const std::vector<double>& mu_relative) {
  using dealii::numbers::invalid_unsigned_int;
  const auto& fe = dof_handler.get_fe();
  const auto& tria = dof_handler.get_triangulation();
  std::vector<double> eta2(tria.n_active_cells(), 0.0);

  const dealii::QGauss<2> cell_quadrature(fe.degree + 1);
  const dealii::QGauss<1> face_quadrature(fe.degree + 1);
  dealii::FEValues<2> fe_values(mapping, fe, cell_quadrature,
                                dealii::update_hessians | dealii::update_JxW_values);
  dealii::FEInterfaceValues<2> fe_interface(
      mapping, fe, face_quadrature,
      dealii::update_gradients | dealii::update_normal_vectors | dealii::update_JxW_values);
  std::vector<dealii::Tensor<2, 2>> hessians(cell_quadrature.size());
  std::vector<dealii::Tensor<1, 2>> grad0(face_quadrature.size()), grad1(face_quadrature.size());

  for (const auto& cell : dof_handler.active_cell_iterators()) {
    const double mu = mu_relative[cell->material_id()];
    // cell residual mu lap(phi) (zero for Q1 on affine cells)
    if (fe.degree > 1) {
      fe_values.reinit(cell);
      fe_values.get_function_hessians(solution, hessians);
      double residual = 0;
      for (unsigned int q = 0; q < cell_quadrature.size(); ++q) {
        const double r = mu * dealii::trace(hessians[q]);
        residual += r * r * fe_values.JxW(q);
      }
      const double h = cell->diameter();
      eta2[cell->active_cell_index()] += h * h / mu * residual;
    }
    for (const unsigned int f : cell->face_indices()) {
      if (cell->at_boundary(f))
        continue; // Dirichlet, Robin and periodic sides: no flux-jump term
      if (cell->face(f)->has_children())
        continue; // handled from the finer side
      const auto neighbor = cell->neighbor(f);
      if (neighbor->level() == cell->level()) {
        if (neighbor->active_cell_index() < cell->active_cell_index())
          continue; // each regular face once
        fe_interface.reinit(cell, f, invalid_unsigned_int, neighbor, cell->neighbor_of_neighbor(f),
                            invalid_unsigned_int);
      } else {
        const auto [nf, nsf] = cell->neighbor_of_coarser_neighbor(f);
        fe_interface.reinit(cell, f, invalid_unsigned_int, neighbor, nf, nsf);
      }
      fe_interface.get_fe_face_values(0).get_function_gradients(solution, grad0);
      fe_interface.get_fe_face_values(1).get_function_gradients(solution, grad1);
      const double mu1 = mu_relative[neighbor->material_id()];
      double jump = 0;
      for (unsigned int q = 0; q < face_quadrature.size(); ++q) {
        const auto& n = fe_interface.normal(q);
        const double j = mu * (grad0[q] * n) - mu1 * (grad1[q] * n);
        jump += j * j * fe_interface.JxW(q);
      }
      const double h = cell->face(f)->diameter();
      const double term = 0.5 * h * jump / std::max(mu, mu1);
      eta2[cell->active_cell_index()] += term;
      eta2[neighbor->active_cell_index()] += term;
    }
  }
  dealii::Vector<float> eta(eta2.size());
  for (std::size_t k = 0; k < eta2.size(); ++k)
    eta[k] = static_cast<float>(std::sqrt(eta2[k]));
  return eta;
}

} // namespace magchain::fem
