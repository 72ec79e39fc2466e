// A posteriori error estimator for div(mu grad phi) = 0 that respects the permeability
// interfaces: the jump of the normal FLUX [mu d(phi)/dn] (continuous in the exact
// solution, also across the cylinder surfaces) and the cell residual div(mu grad phi),
//   eta_K^2 = h_K^2 / mu_K ||mu_K lap phi||_K^2 + sum_F h_F / (2 max mu) ||[mu dphi/dn]||_F^2,
// evaluated with FEInterfaceValues (also across hanging nodes). Kelly's estimator, which
// uses the jump of d(phi)/dn alone, mistakes the physical jump at the interface for error.
#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace magchain::fem {

/// eta_K per active cell (in active-cell index order); `mu_relative[m]` for material m.
dealii::Vector<float> flux_jump_estimate(const dealii::Mapping<2>& mapping,
                                         const dealii::DoFHandler<2>& dof_handler,
                                         const dealii::Vector<double>& solution,
                                         const std::vector<double>& mu_relative);

} // namespace magchain::fem
