#include "dem/particles.hpp"

#include <numbers>

namespace augur::dem {

std::size_t Particles::add(std::int64_t pid, int mat, double r, double density_kg_m3, const Vec3& pos,
                           const Vec3& vel, const Vec3& w) {
  const double m = density_kg_m3 * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  id.push_back(pid);
  material.push_back(mat);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  x.push_back(pos);
  v.push_back(vel);
  omega.push_back(w);
  f.push_back({});
  torque.push_back({});
  x_build.push_back(pos);
  build_slot.push_back(-1);
  return size() - 1;
}

void Particles::permute(const std::vector<std::int32_t>& order) {
  for_each_field([&](const char*, auto& field) {
    auto old = field;
    for (std::size_t k = 0; k < order.size(); ++k) field[k] = old[static_cast<std::size_t>(order[k])];
  });
}

void Particles::compact(const std::vector<std::uint8_t>& keep) {
  for_each_field([&](const char*, auto& field) {
    std::size_t w = 0;
    for (std::size_t k = 0; k < field.size(); ++k)
      if (keep[k]) field[w++] = field[k];
    field.resize(w);
  });
}

}  // namespace augur::dem
