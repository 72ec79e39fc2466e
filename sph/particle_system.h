// Structure-of-arrays storage of all SPH particles: fluid, channel walls and the
// particles filling rigid bodies. Boundary particles ("wall" and "solid") belong to a
// rigid boundary body (the two walls first, then the cylinders).
//
// Two kinds of array: ParticleState is what the time integration carries from one step to
// the next (the leap-frog's half-step velocity and density, and the last rates it kicks
// with); it travels with the particles when they are re-sorted and is what a checkpoint
// needs. StepFields are the values one evaluation computes at t_n and the next one
// recomputes (rho^n against the half-step rho, v^n against the half-step v, the pair sums).
#pragma once

#include <cstdint>
#include <vector>

namespace magchain::sph {

enum class ParticleKind : std::uint8_t { fluid = 0, boundary = 1 };

/// Integrated in time and reordered with the particles (leap-frog: velocity and density at
/// half steps).
struct ParticleState {
  std::vector<double> x, y;       // position [m]
  std::vector<double> vx, vy;     // fluid: velocity v^{n+1/2}; boundary: rigid-body velocity
  std::vector<double> rho;        // density rho^{n+1/2} [kg/m^3]
  std::vector<double> mass;       // [kg/m]; boundary: rho_w V (updated each step)
  std::vector<double> volume;     // reference volume dp^2 [m^2]
  std::vector<std::uint8_t> kind; // ParticleKind
  std::vector<std::int32_t> body; // boundary body index, -1 for fluid
  std::vector<std::int64_t> id;   // identity, stable under reordering
  std::vector<double>
      inverse_viscous_moment; // 1/K_i of the corrected viscous operator (fluid_forces.h)
  std::vector<double> shift_vx, shift_vy; // transport-velocity correction v~ - v (fluid_forces.h)
  std::vector<double> ax, ay, drho_dt;    // the rates at t_n, which the next step's kick uses

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  bool is_fluid(std::size_t i) const {
    return kind[i] == static_cast<std::uint8_t>(ParticleKind::fluid);
  }
};

/// Computed by each evaluation at t_n from the state, not reordered.
struct StepFields {
  std::vector<double> density;                // rho^n (boundary: extrapolated)
  std::vector<double> velocity_x, velocity_y; // v^n (boundary: rigid-body velocity)
  std::vector<double> pressure;
  std::vector<double> viscous_vx, viscous_vy;      // velocity seen by the viscous term
  std::vector<double> inverse_viscous_moment_next; // 1/K_i at the current positions, used next step
  std::vector<double> current_volume;              // V = m / rho at t_n (boundary: dp^2)
  // Pair sums of the symmetric rate evaluation (fluid_forces.h).
  std::vector<double> force_x, force_y; // sum of pair forces on the particle [N/m]
  std::vector<double> continuity_sum;   // sum_j V_j (v_i - v_j) . grad W_ij
  std::vector<double> moment_sum;       // sum_j V_j r_ij^2 G_ij
  std::vector<double> lever_torque;     // boundary: sum over fluid j of (r_j - r_i)/2 x F_i,j
  std::vector<double> transport_ax, transport_ay; // background-pressure acceleration b_i
  std::vector<double> viscous_coupling;           // boundary: sum of fluid pair coefficients
};

struct ParticleArrays : ParticleState, StepFields {
  void resize(std::size_t n);
  /// Appends one particle; the step fields get zeros.
  void push_back(double x, double y, double vx, double vy, double rho, double volume,
                 ParticleKind kind, std::int32_t body, std::int64_t id);

  /// Reorders the state by `order` (new index k takes old index order[k]), using `scratch` as
  /// the buffer (no allocation once sized). The step fields are recomputed, not reordered.
  void permute(const std::vector<std::uint32_t>& order, ParticleState& scratch);
};

} // namespace magchain::sph
