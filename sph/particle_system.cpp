#include "particle_system.h"
#include "parallel.h"

#include <utility>

namespace magchain::sph {

void ParticleState::resize(std::size_t n) {
  for (auto* a : {&x, &y, &vx, &vy, &rho, &mass, &volume, &shift_vx, &shift_vy, &ax, &ay, &drho_dt})
    a->resize(n, 0.0);
  inverse_viscous_moment.resize(n, 1.0);
  kind.resize(n, 0);
  body.resize(n, -1);
  id.resize(n, 0);
}

void ParticleArrays::resize(std::size_t n) {
  ParticleState::resize(n);
  for (auto* a : {&density, &velocity_x, &velocity_y, &pressure, &viscous_vx, &viscous_vy,
                  &inverse_viscous_moment_next, &transport_ax, &transport_ay, &viscous_coupling,
                  &current_volume, &force_x, &force_y, &continuity_sum, &moment_sum, &lever_torque})
    a->resize(n, 0.0);
}

void ParticleArrays::push_back(double px, double py, double pvx, double pvy, double prho,
                               double pvolume, ParticleKind pkind, std::int32_t pbody,
                               std::int64_t pid) {
  x.push_back(px);
  y.push_back(py);
  vx.push_back(pvx);
  vy.push_back(pvy);
  rho.push_back(prho);
  volume.push_back(pvolume);
  mass.push_back(prho * pvolume);
  kind.push_back(static_cast<std::uint8_t>(pkind));
  body.push_back(pbody);
  id.push_back(pid);
  inverse_viscous_moment.push_back(1.0);
  inverse_viscous_moment_next.push_back(1.0);
  current_volume.push_back(pvolume);
  for (auto* a : {&force_x, &force_y, &continuity_sum, &moment_sum, &lever_torque, &shift_vx,
                  &shift_vy, &transport_ax, &transport_ay, &viscous_coupling})
    a->push_back(0.0);
  for (auto* a : {&density, &velocity_x, &velocity_y, &pressure, &viscous_vx, &viscous_vy, &ax, &ay,
                  &drho_dt})
    a->push_back(0.0);
}

namespace {
template <typename T>
void permute_array(std::vector<T>& data, std::vector<T>& buffer,
                   const std::vector<std::uint32_t>& order) {
  buffer.resize(data.size());
  const std::size_t n = order.size();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t k = 0; k < n; ++k)
    buffer[k] = data[order[k]];
  std::swap(data, buffer);
}
} // namespace

void ParticleArrays::permute(const std::vector<std::uint32_t>& order, ParticleState& scratch) {
  permute_array(x, scratch.x, order);
  permute_array(y, scratch.y, order);
  permute_array(vx, scratch.vx, order);
  permute_array(vy, scratch.vy, order);
  permute_array(rho, scratch.rho, order);
  permute_array(mass, scratch.mass, order);
  permute_array(volume, scratch.volume, order);
  permute_array(kind, scratch.kind, order);
  permute_array(body, scratch.body, order);
  permute_array(id, scratch.id, order);
  permute_array(inverse_viscous_moment, scratch.inverse_viscous_moment, order);
  permute_array(shift_vx, scratch.shift_vx, order);
  permute_array(shift_vy, scratch.shift_vy, order);
  // the leap-frog's last rates
  permute_array(ax, scratch.ax, order);
  permute_array(ay, scratch.ay, order);
  permute_array(drho_dt, scratch.drho_dt, order);
}

} // namespace magchain::sph
