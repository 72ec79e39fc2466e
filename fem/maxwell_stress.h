// Force and torque per unit depth on each cylinder from the Maxwell stress of the fluid,
//   T = mu0 (H (x) H - |H|^2/2 I),  H = grad phi,
// by two formulas:
//   surface : F_i = int_{dC_i} T n ds, n out of the cylinder, traces from the fluid side;
//   volume  : F_i = -int_fluid T grad(g_i) dx, tau_i = -int_fluid (x - c_i) x (T grad g_i) dx,
// which follows from div T = 0 in the fluid for any g_i = 1 on dC_i, 0 on every other
// surface: it is a smooth (superconvergent, ~h^{2p}) functional of the FE field.
// The volume formula integrates T(H) - T(H0), H0 the applied uniform field: for constant
// T0, -int_fluid T0 grad g_i dx = T0 oint_{dC_i} n ds = 0 and the torque's
// -int (x - c_i) x (T0 grad g_i) dx = oint (x - c_i) x (T0 n) ds = 0 (T0 symmetric), so the
// subtraction changes nothing exactly, but it removes the quadrature error of that term,
// which is of order mu0 H0^2 a whatever chi is; the force it would spoil is of order
// chi^2 mu0 H0^2 a at small chi.
// The volume FORCE keeps only the part quadratic in the disturbance h = H - H0,
//   F_i = -int_fluid T(h) grad g_i dx,  T(h) = mu0 (h (x) h - |h|^2/2 I),
// because the linear part T(H) - T(H0) - T(h) = mu0 (H0 (x) h + h (x) H0 - (H0 . h) I)
// exerts no force exactly: its component k is -int [H0_k h . grad g_i + H0_j (d_k phi'
// d_j g_i - d_j phi' d_k g_i)] dx, phi' = phi - H0 . x. The first term is H0_k times the
// flux oint_{dC_i} h . n ds (div h = 0 in the fluid, g_i = 0 on the other boundaries),
// which vanishes because B . n is continuous and the cylinder holds no source; the
// second is a Jacobian d(phi', g_i)/d(x_k, x_j), whose integral reduces to oint phi'
// dg_i/ds ds = 0 (g_i is constant along every boundary of its support). The linear part
// is of order chi mu0 H0^2 a and its discretisation error of order chi times the FE
// error, against a force of order chi^2: keeping it made the relative force error grow
// like 1/chi at small chi (verify fem-forces, chi = 0.1). The torque keeps T(H) - T(H0):
// a uniform field does turn an induced dipole (m x H0, of order chi^2), which the
// quadratic part balances; the exact torque on an isotropic circle is zero and the
// computed one measures the error.
#pragma once

#include "fem/magnetostatics.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace magchain::fem {

/// The smooth cut-off g_i, shared out between neighbouring cylinders,
///   g_i = S(s_i / w_i) * s_i^-2 / sum_{k in K_i} s_k^-2,  s_k = |x - c_k| - a (surface
/// distance), with S a C^2 step (1 at 0, 0 at 1), w_i the shell width, shrunk to keep
/// clear of the channel walls, and K_i the cylinders whose shells overlap that of i,
/// |c_k - c_i| - 2a < w_i + w_k (i included). g_i = 1 on dC_i and 0 on the other circles
/// (those outside K_i lie outside its shell) and the walls, which is all the force
/// formula needs; and sum_i g_i <= 1 everywhere (every cylinder whose shell holds x is in
/// the K_i of every other one whose shell holds x), which keeps the mesh motion
/// u = sum_i d_i g_i a blend of the cylinders' displacements. Summing over K_i instead of
/// all cylinders costs O(neighbours) per point. Distances are periodic (minimum image) in
/// a channel.
class CutoffFunction {
public:
  CutoffFunction(const std::vector<std::array<double, 2>>& centers, double radius,
                 double shell_width, bool periodic, double length, double height);
  /// g_i(x) and grad g_i(x).
  double value(unsigned int i, const dealii::Point<2>& x, dealii::Tensor<1, 2>& gradient) const;
  /// grad g_i(x) for every i in `cylinders` (gradients[k] for cylinders[k]), as value().
  void gradients(const dealii::Point<2>& x, const std::vector<unsigned int>& cylinders,
                 std::vector<dealii::Tensor<1, 2>>& gradients) const;
  /// x - c_i (minimum image).
  dealii::Tensor<1, 2> offset(unsigned int i, const dealii::Point<2>& x) const;
  double support_radius(unsigned int i) const { return radius + width[i]; }

private:
  std::vector<std::array<double, 2>> centers;
  double radius;
  std::vector<double> width;
  std::vector<std::vector<unsigned int>> neighbours; // K_i
  bool periodic;
  double length;
};

struct ForceIntegrals {
  std::vector<Load> volume, surface;
};

/// Both force formulas; `mu_relative[i]` is 1 + chi_i (material i + 1), fluid material 0.
ForceIntegrals maxwell_stress_forces(const dealii::Mapping<2>& mapping,
                                     const dealii::DoFHandler<2>& dof_handler,
                                     const dealii::Vector<double>& solution,
                                     const CutoffFunction& cutoff, double mu0,
                                     unsigned int n_cylinders,
                                     const dealii::Tensor<1, 2>& applied_field);

} // namespace magchain::fem
