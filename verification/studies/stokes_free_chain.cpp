// ./magchain verify stokes-free-chain: the steady free chain of Table 1 in Stokes flow, with
// the scene's FE magnetics and contact model and no SPH: the answer that the coupled runs
// converge to as a/dp grows (the contact range a/18.75 is physical in the scene, not a
// multiple of dp).
//
// A steady free chain's centres rest and its cylinders turn freely, so on every cylinder
//   F_stokes(x) + F_magnetic(x) + F_contact(x) = 0,                                     (1)
// F_stokes: the torque-free Stokes force with the centres x held (reference/stokes_chain.h,
// scaled to the scene's eta and gdot; Re_p = 0.00625 leaves inertia out), F_magnetic: the FE
// Maxwell-stress force at the scene's Mason number (src/magnetics), F_contact: the scene's
// repulsion (sph/contact_force.h). Both the shear flow and the vertical field are invariant
// under the point reflection r -> -r about the channel centre, so the chain is too: cylinder
// N + 1 - i sits at (L, H) - x_i, and (1) is solved for the lower half, 2 N / 2 unknowns,
// by Newton's method (a Jacobian by differences, Broyden's updates). The solution is
// continued in the Mason number from the stiff, nearly vertical chain at Mn = 0.016 upwards;
// beyond the last Mn that converges the end cylinders' magnetic hold falls short of the
// Stokes pull, and the branch of steady chains of N = 8 ends (a fold). sigma*: the torque-free
// Stokes wall stress of the solution.
#include "sph/contact_force.h"
#include "src/input/scene.h"
#include "src/magnetics/fe_magnetic_solver.h"
#include "verification/reference/stokes_chain.h"
#include "verification/results_table.h"
#include "verification/study.h"
#include "verification/table1_scene.h"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace magchain::verification {
namespace {

using Centers = std::vector<std::array<double, 2>>;

// The whole chain from the lower half's centres u (x_0, y_0, x_1, ... [m]): cylinder
// N - 1 - k at (L, H) - x_k.
Centers mirrored(const Eigen::VectorXd& u, double length, double height) {
  const std::size_t half = u.size() / 2;
  Centers c(2 * half);
  for (std::size_t k = 0; k < half; ++k) {
    c[k] = {{u[2 * k], u[2 * k + 1]}};
    c[2 * half - 1 - k] = {{length - u[2 * k], height - u[2 * k + 1]}};
  }
  return c;
}

// The loads of (1) at one configuration.
struct ChainBalance {
  Centers centers;
  std::vector<sph::Load> stokes, magnetic, contact; // [N/m, N m/m]
  std::vector<double> rotation_rates;               // torque-free Omega_i [1/s] at the scene's gdot
  double sigma_star = 0;                            // torque-free Stokes wall stress
  unsigned int dofs = 0;
  // the residual of (1) on the lower half, (F_x, F_y) per cylinder, over `force_unit`
  Eigen::VectorXd residual(double force_unit) const {
    return smooth_residual(force_unit) + lower_half(contact, force_unit);
  }
  // its Stokes and magnetic part
  Eigen::VectorXd smooth_residual(double force_unit) const {
    return lower_half(stokes, force_unit) + lower_half(magnetic, force_unit);
  }
  static Eigen::VectorXd lower_half(const std::vector<sph::Load>& loads, double force_unit) {
    const std::size_t half = loads.size() / 2;
    Eigen::VectorXd r(2 * half);
    for (std::size_t k = 0; k < half; ++k) {
      r[2 * k] = loads[k].force_x / force_unit;
      r[2 * k + 1] = loads[k].force_y / force_unit;
    }
    return r;
  }
};

// u1 + f (u1 - u0) for each centre's radius and angle about (L/2, H/2).
Eigen::VectorXd polar_secant(const Eigen::VectorXd& u0, const Eigen::VectorXd& u1, double f,
                             double length, double height) {
  Eigen::VectorXd u = u1;
  for (Eigen::Index k = 0; k + 1 < u.size(); k += 2) {
    const double x0 = u0[k] - length / 2, y0 = u0[k + 1] - height / 2;
    const double x1 = u1[k] - length / 2, y1 = u1[k + 1] - height / 2;
    const double r0 = std::hypot(x0, y0), r1 = std::hypot(x1, y1);
    const double p0 = std::atan2(y0, x0), p1 = std::atan2(y1, x1);
    const double r = r1 + f * (r1 - r0), p = p1 + f * (p1 - p0);
    u[k] = length / 2 + r * std::cos(p);
    u[k + 1] = height / 2 + r * std::sin(p);
  }
  return u;
}

// No two cylinders overlap, and every neighbour gap is inside the contact range (beyond it
// the magnetic hold falls as the gap opens, so an equilibrium there is unstable: a broken
// chain).
bool intact_chain(const Centers& c, double radius, double contact_range) {
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (std::hypot(c[i][0] - c[j][0], c[i][1] - c[j][1]) < 2 * radius)
        return false;
  for (std::size_t k = 0; k + 1 < c.size(); ++k)
    if (std::hypot(c[k + 1][0] - c[k][0], c[k + 1][1] - c[k][1]) - 2 * radius >= contact_range)
      return false;
  return true;
}

class FreeChainProblem {
public:
  // The residual on `refinements` global refinements of the Stokes mesh; the Jacobian's
  // differences on `jacobian_refinements` (coarser and cheaper: its error only slows Newton).
  FreeChainProblem(const Scene& scene, unsigned int refinements, unsigned int jacobian_refinements)
      : scene_(scene), fe_(scene) {
    fe_.set_report(false);
    channel_.radius = scene.particles.radius;
    channel_.height = scene.domain.height;
    channel_.length = scene.domain.length;
    channel_.viscosity = scene.fluid.viscosity;
    stokes_options_.stokes.degree = 2;
    stokes_options_.stokes.refinements = refinements;
    jacobian_options_ = stokes_options_;
    jacobian_options_.stokes.refinements = jacobian_refinements;
    contact_.range = scene.contact_range();
    contact_.force_scale = scene.contact_force_scale();
    contact_.walls = scene.contact.walls;
  }
  double radius() const { return channel_.radius; }
  double contact_range() const { return contact_.range; }

  Centers mirrored(const Eigen::VectorXd& u) const {
    return verification::mirrored(u, channel_.length, channel_.height);
  }

  ChainBalance balance(const Centers& centers, bool for_jacobian = false) {
    ChainBalance b;
    b.centers = centers;
    channel_.centers = centers;
    const auto flow = reference::solve_channel_chain(channel_, for_jacobian ? jacobian_options_
                                                                            : stokes_options_);
    const double gdot = scene_.flow.shear_rate_amplitude; // the reference runs at 1 1/s
    for (std::size_t k = 0; k < centers.size(); ++k) {
      const auto& l = flow.torque_free.cylinder_loads[k];
      b.stokes.push_back({gdot * l.force_x.volume, gdot * l.force_y.volume, 0.0});
      b.rotation_rates.push_back(gdot * flow.torque_free.rotation_rates[k]);
    }
    b.sigma_star = flow.torque_free.sigma_star.volume;
    b.dofs = flow.dofs;
    b.magnetic = fe_.compute(centers).loads;
    b.contact = contact_loads(centers);
    ++evaluations_;
    return b;
  }
  std::vector<sph::Load> contact_loads(const Centers& centers) const {
    std::vector<std::array<double, 2>> forces;
    sph::contact_forces(centers, channel_.radius, channel_.length, channel_.height, contact_,
                        forces);
    std::vector<sph::Load> loads;
    for (const auto& f : forces)
      loads.push_back({f[0], f[1], 0.0});
    return loads;
  }
  unsigned int evaluations() const { return evaluations_; }

private:
  Scene scene_;
  FEMagneticSolver fe_;
  reference::ChainChannel channel_;
  reference::StokesChainOptions stokes_options_, jacobian_options_;
  sph::ContactModel contact_;
  unsigned int evaluations_ = 0;
};

struct NewtonResult {
  ChainBalance balance;
  bool converged = false;
  unsigned int iterations = 0;
  double residual = 0; // largest |F| of (1) over the force unit
};

// Newton's method on (1) from the lower half's centres u. The Jacobian comes from
// differences (the Stokes part on the coarse mesh), then from Broyden's rank-one updates
// (one solve per step) while each step halves the residual; where one does not, from
// differences again. Each step is limited to `max_step` per coordinate and halved until the
// residual's 2-norm falls and the chain stays intact.
NewtonResult solve_free_chain(FreeChainProblem& problem, Eigen::VectorXd u, double force_unit,
                              double tolerance, unsigned int max_iterations) {
  const double a = problem.radius();
  const double max_step = 0.25 * a, smooth_step = 5e-3 * a, contact_step = 1e-7 * a;
  NewtonResult result;
  result.balance = problem.balance(problem.mirrored(u));
  Eigen::VectorXd r = result.balance.residual(force_unit);
  // the Stokes and magnetic columns by central differences (step 5e-3 a, above the noise of
  // regenerated meshes), the contact's by a step 1e-7 a of its closed form
  auto difference_jacobian = [&] {
    Eigen::MatrixXd jacobian(u.size(), u.size());
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      Eigen::VectorXd plus = u, minus = u;
      plus[j] += smooth_step;
      minus[j] -= smooth_step;
      jacobian.col(j) =
          (problem.balance(problem.mirrored(plus), true).smooth_residual(force_unit) -
           problem.balance(problem.mirrored(minus), true).smooth_residual(force_unit)) /
          (2 * smooth_step);
      plus = u;
      plus[j] += contact_step;
      jacobian.col(j) +=
          (ChainBalance::lower_half(problem.contact_loads(problem.mirrored(plus)), force_unit) -
           ChainBalance::lower_half(problem.contact_loads(problem.mirrored(u)), force_unit)) /
          contact_step;
    }
    return jacobian;
  };
  Eigen::MatrixXd jacobian = difference_jacobian();
  bool fresh = true; // the Jacobian is the differences' at u
  while (result.iterations < max_iterations) {
    result.residual = r.lpNorm<Eigen::Infinity>();
    std::cerr << "stokes-free-chain:   step " << result.iterations << ": residual "
              << result.residual << "\n";
    if (result.residual < tolerance)
      break;
    Eigen::VectorXd step = -jacobian.partialPivLu().solve(r);
    const double largest = step.lpNorm<Eigen::Infinity>();
    if (largest > max_step)
      step *= max_step / largest;
    bool accepted = false, slow = false;
    for (int halving = 0; halving < 6 && !accepted; ++halving, step *= 0.5) {
      const Centers trial = problem.mirrored(u + step);
      if (!intact_chain(trial, a, problem.contact_range()))
        continue;
      ChainBalance b = problem.balance(trial);
      const Eigen::VectorXd trial_r = b.residual(force_unit);
      if (trial_r.norm() < r.norm()) {
        slow = trial_r.norm() > 0.5 * r.norm();
        // Broyden: J += (dr - J s) s^T / (s^T s)
        jacobian += (trial_r - r - jacobian * step) * step.transpose() / step.squaredNorm();
        u += step;
        r = trial_r;
        result.balance = std::move(b);
        accepted = true;
      }
    }
    if (accepted)
      ++result.iterations;
    else if (fresh)
      break; // no descent along Newton's own direction: no equilibrium nearby
    fresh = false;
    if (!accepted || slow) { // the update has lost the Jacobian: differences again
      jacobian = difference_jacobian();
      fresh = true;
    }
  }
  result.residual = r.lpNorm<Eigen::Infinity>();
  result.converged = result.residual < tolerance;
  return result;
}

double axis_angle_deg(const std::array<double, 2>& lower, const std::array<double, 2>& upper) {
  return std::atan2(upper[0] - lower[0], upper[1] - lower[1]) * 180 / M_PI; // from +y, to +x
}

// The continuation in Mn: the last two solutions (lower halves) and their Mason numbers.
struct Continuation {
  Eigen::VectorXd last, previous;
  double last_mason = 0, previous_mason = 0;

  // Newton's start at `mason`: a straight chain tilted 3 deg with its gaps inside the contact
  // range (at the range itself the contact's stiffness vanishes) before any solution; the
  // last solution; or, after two, the secant through them in polar coordinates about the
  // channel centre (the chain mostly turns as Mn grows), if that leaves the chain intact.
  Eigen::VectorXd start(double mason, const Scene& scene) const {
    const double a = scene.particles.radius, L = scene.domain.length, H = scene.domain.height;
    if (last.size() == 0) {
      const Centers c =
          reference::vertical_chain_centers(8, a, 0.75 * scene.contact_range(), L, H, 0.05);
      Eigen::VectorXd u(8);
      for (int k = 0; k < 4; ++k)
        u.segment<2>(2 * k) << c[k][0], c[k][1];
      return u;
    }
    if (previous.size() == 0)
      return last;
    const Eigen::VectorXd predicted =
        polar_secant(previous, last, (mason - last_mason) / (last_mason - previous_mason), L, H);
    return intact_chain(mirrored(predicted, L, H), a, scene.contact_range()) ? predicted : last;
  }
  void accept(double mason, const Centers& centers) {
    previous = last;
    previous_mason = last_mason;
    last.resize(8);
    for (int k = 0; k < 4; ++k)
      last.segment<2>(2 * k) << centers[k][0], centers[k][1];
    last_mason = mason;
  }
};

// One row of the table for the solve at `mason`.
std::vector<std::string> free_chain_row(double mason, const NewtonResult& n, unsigned int solves,
                                        const Scene& scene, double wall_time_s, bool quick) {
  const ChainBalance& b = n.balance;
  const double a = scene.particles.radius;
  // loads on cylinder 1 along the end pair's axis e (from cylinder 2 towards 1)
  const double ex = b.centers[0][0] - b.centers[1][0], ey = b.centers[0][1] - b.centers[1][1];
  const double d = std::hypot(ex, ey);
  auto along = [&](const sph::Load& l) { return (l.force_x * ex + l.force_y * ey) / d; };
  const double pull = along(b.stokes[0]), hold = -along(b.magnetic[0]),
               contact = along(b.contact[0]);
  double smallest_gap = 1e300;
  for (std::size_t k = 0; k + 1 < b.centers.size(); ++k)
    smallest_gap = std::min(smallest_gap, std::hypot(b.centers[k + 1][0] - b.centers[k][0],
                                                     b.centers[k + 1][1] - b.centers[k][1]) -
                                              2 * a);
  // the magnetic torque that (1) leaves out, over a times the largest magnetic force
  double torque = 0, force = 0;
  for (const auto& l : b.magnetic) {
    torque = std::max(torque, std::abs(l.torque));
    force = std::max(force, std::hypot(l.force_x, l.force_y));
  }
  const double kang = scene.reference_sigma_star(); // Kang et al.'s, at 0.016 and 0.16 only
  using N = ResultsTable;
  return {N::number(scene.contact_range() / a, 4),
          N::number(mason),
          n.converged ? "yes" : "no",
          std::to_string(n.iterations),
          std::to_string(solves),
          N::number(n.residual, 3),
          N::number(reference::chain_tilt_deg(b.centers), 6),
          N::number(axis_angle_deg(b.centers[0], b.centers[1]), 5),
          N::number((d - 2 * a) / a, 4),
          N::number(smallest_gap / a, 4),
          N::number(1e3 * pull, 5),
          N::number(1e3 * hold, 5),
          N::number(1e3 * contact, 5),
          N::number(pull / hold, 4),
          N::number(b.rotation_rates[0] / (-0.5 * scene.flow.shear_rate_amplitude), 4),
          n.converged ? N::number(b.sigma_star, 6) : "",
          std::isnan(kang) ? "" : N::number(kang, 4),
          std::isnan(kang) || !n.converged ? "" : N::number(100 * (b.sigma_star / kang - 1), 3),
          N::number(torque / (a * force), 3),
          std::to_string(b.dofs),
          N::number(wall_time_s, 4),
          quick ? "1" : "0"};
}

struct FreeChainSeries {
  std::string contact_range; // a Contact/range setting, or empty: the scene's
  std::vector<double> masons;
  unsigned int refinements;
  double tolerance;
  unsigned int max_bisections;
  bool quick;
};

// Solves (1) at each Mn of the series in turn, from the previous solutions; a Mn that does
// not converge is retried after a halved step, up to max_bisections times, then the series
// stops. Each row goes to `write_row` as it is done.
void continue_in_mason(const FreeChainSeries& series,
                       const std::function<void(const std::vector<std::string>&)>& write_row) {
  Continuation continuation;
  std::vector<double> pending(series.masons.rbegin(), series.masons.rend()); // next at the back
  unsigned int bisections = 0;
  while (!pending.empty()) {
    const double mason = pending.back();
    pending.pop_back();
    const auto row_start = std::chrono::steady_clock::now();
    std::vector<std::string> settings = {"Magnetics/Mason number=" + ResultsTable::number(mason)};
    if (!series.contact_range.empty())
      settings.push_back(series.contact_range);
    const Scene base = read_table1_scene(settings);
    const Eigen::VectorXd u = continuation.start(mason, base);
    settings.push_back("Particles/chain cylinders=0");
    settings.push_back("Particles/centers=" +
                       centers_setting(mirrored(u, base.domain.length, base.domain.height)));
    const Scene scene = read_table1_scene(settings);
    FreeChainProblem problem(scene, series.refinements, 0);
    const double force_unit =
        scene.fluid.viscosity * scene.flow.shear_rate_amplitude * scene.particles.radius / mason;
    std::cerr << "stokes-free-chain: Mn = " << mason << ", contact range "
              << scene.contact_range() / scene.particles.radius << " a\n";
    const NewtonResult n = solve_free_chain(problem, u, force_unit, series.tolerance, 30);
    const double row_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - row_start).count();
    write_row(free_chain_row(mason, n, problem.evaluations(), scene, row_wall, series.quick));
    std::cerr << "stokes-free-chain: Mn = " << mason << (n.converged ? "" : " NOT converged")
              << ": sigma* " << n.balance.sigma_star << ", tilt "
              << reference::chain_tilt_deg(n.balance.centers) << " deg, " << row_wall << " s\n";
    if (n.converged) {
      continuation.accept(mason, n.balance.centers);
    } else {
      // near the fold the step in Mn may be too long: halve it a few times, then stop
      if (continuation.last.size() == 0 || ++bisections > series.max_bisections)
        break;
      pending.push_back(mason);
      pending.push_back(0.5 * (continuation.last_mason + mason));
    }
  }
}

int run_stokes_free_chain(const StudyOptions& options) {
  const std::vector<double> masons =
      options.quick ? std::vector<double>{0.016, 0.03, 0.05, 0.08, 0.12, 0.16}
                    : std::vector<double>{0.016, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1,
                                          0.12,  0.14, 0.16, 0.18, 0.2,  0.25, 0.3,  0.4};
  // Q2/Q1: one refinement is within 2e-5 of the converged sigma* (verify stokes-chain); the
  // Jacobian on the unrefined mesh
  const unsigned int refinements = options.quick ? 0 : 1;
  const double tolerance = 1e-5; // largest force of (1) over the magnetic force scale
  const unsigned int max_bisections = options.quick ? 1 : 3;

  ResultsTable table("stokes-free-chain", {"contact_range_over_a",
                                           "mason",
                                           "converged",
                                           "newton_iterations",
                                           "solves",
                                           "residual",
                                           "tilt_deg",
                                           "end_pair_deg",
                                           "end_gap_over_a",
                                           "smallest_gap_over_a",
                                           "end_pull",
                                           "end_hold",
                                           "end_contact",
                                           "pull_over_hold",
                                           "end_rate_over_minus_half_gdot",
                                           "sigma_star",
                                           "kang_sigma_star",
                                           "error_percent",
                                           "magnetic_torque",
                                           "dofs",
                                           "wall_time_s",
                                           "quick"});
  const std::string command =
      std::string("./magchain verify stokes-free-chain") + (options.quick ? " --quick" : "");
  const std::string notes =
      "cases/table1_chain8.prm (N = 8, chi = 1, contact range a/18.75, strength 100; the full "
      "study also with half the range, contact_range_over_a) in Stokes "
      "flow: the centres where the torque-free Stokes force (Taylor-Hood Q2/Q1, " +
      std::to_string(refinements) +
      " global refinement(s), verification/reference/stokes_chain.h), the FE magnetic force "
      "and the contact force cancel on every cylinder, the chain point-symmetric about the "
      "channel centre; Newton-Broyden (Jacobian by differences: Stokes and magnetic central, "
      "step 5e-3 a, on the unrefined mesh; contact forward, step 1e-7 a; then rank-one "
      "updates), continued in Mn from the previous rows. converged: the largest force "
      "imbalance (residual, over the magnetic force scale eta gdot a / Mn) below 1e-5. "
      "tilt_deg: the least-squares line through the centres from the field direction; "
      "end_pair_deg: the axis of cylinders 1-2. end_pull, end_hold, end_contact: on cylinder 1 "
      "along that axis [mN/m], away from cylinder 2: the Stokes force, minus the magnetic "
      "force, and the contact force (in equilibrium pull = hold - contact). end_rate: "
      "cylinder 1's turning rate over -gdot/2. sigma_star: the torque-free Stokes wall stress "
      "of the configuration; error_percent: against Kang et al. (2.704 at Mn = 0.16, 3.921 at "
      "Mn = 0.016). magnetic_torque: the largest FE magnetic torque over a times the largest "
      "magnetic force, which (1) leaves out (zero for a circular linear cylinder up to the FE "
      "error). A row that does not converge found no steady intact chain (every gap "
      "inside the contact range) near the previous row: its configuration and loads are "
      "Newton's last iterate, and it has no sigma*; the "
      "step in Mn is then halved, up to three times (once with --quick), so that the last "
      "converged row and the rows after it bracket the Mason number at which the steady chain "
      "of 8 ceases to exist.";

  const auto start = std::chrono::steady_clock::now();
  // the scene's contact range, then half of it (the full study): the fold's dependence on the
  // contact model, which sets the gaps and so the magnetic hold
  std::vector<std::string> ranges = {""};
  if (!options.quick)
    ranges.push_back("Contact/range=" +
                     ResultsTable::number(0.5 * 1e3 * read_table1_scene({}).contact_range(), 8) +
                     " mm");
  for (const auto& range : ranges) {
    const FreeChainSeries series{range,     masons,         refinements,
                                 tolerance, max_bisections, options.quick};
    continue_in_mason(series, [&](const std::vector<std::string>& row) {
      table.add_row(row);
      table.write(options.results_directory, "The steady free chain of Table 1 in Stokes flow",
                  command, notes);
    });
  }
  std::cerr << "wrote " << options.results_directory << "/stokes-free-chain.{csv,md} in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  return 0;
}

const StudyRegistration registration(
    "stokes-free-chain",
    "the steady free Table 1 chain in Stokes flow with FE magnetics and the contact model (no "
    "SPH), continued in the Mason number",
    run_stokes_free_chain);

} // namespace
} // namespace magchain::verification
