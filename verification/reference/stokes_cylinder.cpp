// One rigid cylinder in a periodic Couette channel or in a concentric annulus: the meshes and
// the solves (see stokes_cylinder.h for the problem, conventions and torque forms; the
// Taylor-Hood solver is stokes_solver.h).
#include "verification/reference/stokes_cylinder.h"

#include "verification/reference/stokes_solver.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace magchain::reference {
namespace {

using namespace dealii;

constexpr double pi = 3.14159265358979323846;

// Boundary ids of the fluid mesh.
constexpr types::boundary_id cylinder_id = 0; // the circle |x - c| = a
constexpr types::boundary_id bottom_id = 1;   // channel wall y = 0, or the annulus' outer circle
constexpr types::boundary_id top_id = 2;      // channel wall y = H
constexpr types::boundary_id left_id = 10;    // x = 0 (periodic with x = L)
constexpr types::boundary_id right_id = 11;   // x = L
constexpr types::manifold_id circle_manifold_id = 0, tfi_manifold_id = 1;

// Channel [0, L] x [0, H] minus the disc of radius a centred at (L/2, y_c): plate_with_a_hole,
// its square part of half-side s = min(L, H)/4 (transfinite interpolation towards the circle)
// and flat pads filling the rest (y_c - s below, H - y_c - s above: an off-centre cylinder
// needs min(y_c, H - y_c) > 1.1 s); boundary ids from the face positions. Where s > 2a the
// cells near the circle are refined round(log2((s - a)/a)) extra times in shrinking rings
// (hanging nodes), so that the first layer is about as thick (a / 2^refinements) as in the
// 2a/H = 0.25 mesh whatever the confinement; then everything is refined globally.
void make_channel_mesh(Triangulation<2>& triangulation, double a, double H, double L,
                       double center_y, unsigned int refinements) {
  const double half = 0.25 * std::min(H, L);
  if (!(half > a))
    throw std::invalid_argument("channel mesh: needs min(L, H) > 4 a");
  const double pad_bottom = center_y - half, pad_top = H - center_y - half, pad_x = 0.5 * L - half;
  // A pad thinner than a tenth of the square would give sliver cells.
  if (!(pad_bottom > 0.1 * half && pad_top > 0.1 * half))
    throw std::invalid_argument("channel mesh: the cylinder centre is too close to a wall "
                                "(needs min(y_c, H - y_c) > 1.1 min(L, H) / 4)");
  const Point<2> center(0.5 * L, center_y);
  GridGenerator::plate_with_a_hole(triangulation, a, half, pad_bottom, pad_top, pad_x, pad_x,
                                   center, circle_manifold_id, tfi_manifold_id);
  const double tolerance = 1e-9 * std::max(H, L);
  for (const auto& face : triangulation.active_face_iterators())
    if (face->at_boundary()) {
      const Point<2> m = face->center();
      if (std::abs(m[1]) < tolerance)
        face->set_boundary_id(bottom_id);
      else if (std::abs(m[1] - H) < tolerance)
        face->set_boundary_id(top_id);
      else if (std::abs(m[0]) < tolerance)
        face->set_boundary_id(left_id);
      else if (std::abs(m[0] - L) < tolerance)
        face->set_boundary_id(right_id);
      else
        face->set_boundary_id(cylinder_id);
    }
  // The circle is carried by a SphericalManifold; the transfinite interpolation between it
  // and the square is rebuilt on top of it.
  triangulation.set_manifold(circle_manifold_id, SphericalManifold<2>(center));
  TransfiniteInterpolationManifold<2> tfi;
  tfi.initialize(triangulation);
  triangulation.set_manifold(tfi_manifold_id, tfi);
  // A long period (L > 2H) leaves the side pads as cells much longer than high: cut them
  // along x (anisotropic refinement) until no cell is more than three times as long as it
  // is high, so that the disturbance decaying like exp(-4.2 |x| / H) away from the cylinder
  // is resolved. None qualifies for L <= 2H (the meshes of the free-rotation table).
  for (int pass = 0; pass < 16; ++pass) {
    bool any = false;
    for (const auto& cell : triangulation.active_cell_iterators()) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const auto v : cell->vertex_indices()) {
        x0 = std::min(x0, cell->vertex(v)[0]);
        x1 = std::max(x1, cell->vertex(v)[0]);
        y0 = std::min(y0, cell->vertex(v)[1]);
        y1 = std::max(y1, cell->vertex(v)[1]);
      }
      if (x1 - x0 > 3.0001 * (y1 - y0)) {
        cell->set_refine_flag(RefinementCase<2>::cut_x);
        any = true;
      }
    }
    if (!any)
      break;
    triangulation.execute_coarsening_and_refinement();
  }
  const int rings = std::max(0, static_cast<int>(std::lround(std::log2((half - a) / a))));
  for (int k = 0; k < rings; ++k) {
    const double reach = a + (half - a) * std::pow(0.5, k);
    for (const auto& cell : triangulation.active_cell_iterators())
      if ((cell->center() - center).norm() < reach)
        cell->set_refine_flag();
    triangulation.execute_coarsening_and_refinement();
  }
  triangulation.refine_global(refinements);
}

// The channel's rigid boundaries, in this order: the cylinder (index 0), the bottom (1) and
// the top (2) wall; periodic in x.
StokesSolver channel_solver(Triangulation<2>& triangulation, const Point<2>& center,
                            double viscosity, const StokesOptions& options) {
  return StokesSolver(triangulation, {{cylinder_id, center}, {bottom_id, center}, {top_id, center}},
                      viscosity, options, std::make_pair(left_id, right_id));
}

// The cylinder's motion and the walls sliding at (u_bottom, 0) and (u_top, 0).
BoundaryMotion channel_motion(const RigidMotion& cylinder, double u_bottom, double u_top) {
  return BoundaryMotion{{cylinder, {u_bottom, 0, 0}, {u_top, 0, 0}}, 0};
}

} // namespace

StokesCylinderResult solve_channel_cylinder(double radius, double height, double length,
                                            double viscosity, const StokesOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!(4 * radius < height && 4 * radius < length))
    throw std::invalid_argument("solve_channel_cylinder: needs H, L > 4 a");
  Triangulation<2> triangulation;
  make_channel_mesh(triangulation, radius, height, length, 0.5 * height, options.refinements);
  const Point<2> center(0.5 * length, 0.5 * height);
  StokesSolver solver = channel_solver(triangulation, center, viscosity, options);
  const double gdot = 1, U = 0.5 * gdot * height;
  const BoundaryMotion walls = channel_motion({}, -U, U), turning = channel_motion({0, 0, 1}, 0, 0);
  const auto solved = solver.solve({walls, turning});
  StokesCylinderResult r;
  r.walls_moving = solver.load(solved[0], 0).torque;
  r.cylinder_turning = solver.load(solved[1], 0).torque;
  r.ratio = (-r.walls_moving.volume / r.cylinder_turning.volume) / (-0.5 * gdot);
  r.ratio_boundary = (-r.walls_moving.boundary / r.cylinder_turning.boundary) / (-0.5 * gdot);
  r.cells = triangulation.n_active_cells();
  r.dofs = solver.n_dofs();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

FixedCylinderResult solve_fixed_cylinder(double radius, double height, double length,
                                         double center_y, double viscosity,
                                         const StokesOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!(4 * radius < height && 4 * radius < length))
    throw std::invalid_argument("solve_fixed_cylinder: needs H, L > 4 a");
  Triangulation<2> triangulation;
  make_channel_mesh(triangulation, radius, height, length, center_y, options.refinements);
  const Point<2> center(0.5 * length, center_y);
  StokesSolver solver = channel_solver(triangulation, center, viscosity, options);
  const double gdot = 1, U = 0.5 * gdot * height;
  const BoundaryMotion shear = channel_motion({}, -U, U), towed = channel_motion({1, 0, 0}, 0, 0);
  BoundaryMotion poiseuille = channel_motion({}, 0, 0);
  poiseuille.body_force_x = 1;
  const auto solved = solver.solve({shear, poiseuille, towed});
  FixedCylinderResult r;
  r.shear = solver.load(solved[0], 0);
  r.poiseuille = solver.load(solved[1], 0, poiseuille.body_force_x);
  r.poiseuille_flux = solver.flux(solved[1]);
  r.towed = solver.load(solved[2], 0);
  r.towed_flux = solver.flux(solved[2]);
  // sigma_xy = -F_top,x / L: the fluid drags the top wall (moving at +U) backwards.
  const StokesIntegral top = solver.load(solved[0], 2).force_x;
  r.shear_sigma_star = {-top.boundary / (length * viscosity * gdot),
                        -top.volume / (length * viscosity * gdot)};
  r.cells = triangulation.n_active_cells();
  r.dofs = solver.n_dofs();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double faxen_towed_cylinder_drag(double radius, double height, double viscosity, double speed) {
  const double k = 2 * radius / height, k2 = k * k;
  const double denominator = std::log(1 / k) - 0.9157 + 1.7244 * k2 - 1.7302 * k2 * k2 +
                             2.4056 * k2 * k2 * k2 - 4.5913 * k2 * k2 * k2 * k2;
  return -4 * pi * viscosity * speed / denominator;
}

TowedCylinderDrag towed_cylinder_drag(const FixedCylinderResult& r, double radius, double length) {
  // Two solves in the periodic cell: A, the cylinder towed at U = 1 with a periodic
  // pressure; B, the cylinder fixed and a body force f = 1 on the fluid. Both fields are
  // extended rigidly into the disc (u = U e_x in it), divergence-free over the whole
  // cell, so the flux through a section is Q_all = (int_fluid u_x + U pi a^2) / L. Faxen's
  // problem has the fluid at rest far from the cylinder: zero flux in the lab frame. The
  // combination A + alpha B with Q_all(A) + alpha Q_all(B) = 0 has no flux, so no
  // far-field flow and no far-field pressure gradient once the images (which decay like
  // exp(-4.2 |x| / H)) are negligible. Its body force alpha f stands for a pressure
  // p_bf = p + alpha f x of the pressure-driven problem, whose extra stress -alpha f x I
  // pushes the disc by -alpha f pi a^2: F_Faxen = F_A + alpha (F_B + f pi a^2).
  const double area = pi * radius * radius;
  const double q_towed = r.towed_flux + area / length; // U = 1
  const double q_body = r.poiseuille_flux;
  const double alpha = -q_towed / q_body;
  TowedCylinderDrag d;
  d.periodic = r.towed.force_x.volume;
  d.zero_flux = r.towed.force_x.volume + alpha * (r.poiseuille.force_x.volume + area);
  return d;
}

double free_rotation_ratio(double confinement_2a_over_H, double length_over_H,
                           unsigned int refinements, unsigned int degree) {
  const double a = 0.00125, H = 2 * a / confinement_2a_over_H;
  StokesOptions options;
  options.degree = degree;
  options.refinements = refinements;
  return solve_channel_cylinder(a, H, length_over_H * H, 1.0, options).ratio;
}

AnnulusResult solve_annulus(double inner_radius, double outer_radius, double viscosity,
                            double omega_inner, double omega_outer, const StokesOptions& options) {
  Triangulation<2> triangulation;
  const Point<2> center(0, 0);
  GridGenerator::hyper_shell(triangulation, center, inner_radius, outer_radius, 0, true);
  for (const auto& face : triangulation.active_face_iterators())
    if (face->at_boundary())
      face->set_boundary_id(
          face->center().norm() < 0.5 * (inner_radius + outer_radius) ? cylinder_id : bottom_id);
  triangulation.set_all_manifold_ids(0);
  triangulation.set_manifold(0, SphericalManifold<2>(center));
  triangulation.refine_global(options.refinements);
  StokesSolver solver(triangulation, {{cylinder_id, center}, {bottom_id, center}}, viscosity,
                      options, std::nullopt);
  const BoundaryMotion motion{{{0, 0, omega_inner}, {0, 0, omega_outer}}, 0};
  AnnulusResult r;
  r.torque = solver.load(solver.solve({motion})[0], 0).torque;
  r.cells = triangulation.n_active_cells();
  r.dofs = solver.n_dofs();
  return r;
}

double annulus_exact_torque(double inner_radius, double outer_radius, double viscosity,
                            double omega_inner, double omega_outer) {
  const double a2 = inner_radius * inner_radius, R2 = outer_radius * outer_radius;
  return -4 * pi * viscosity * a2 * R2 * (omega_inner - omega_outer) / (R2 - a2);
}

double unbounded_rotlet_torque(double radius, double viscosity, double omega) {
  return -4 * pi * viscosity * radius * radius * omega;
}

} // namespace magchain::reference
