#include "bench/settle_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace augur::bench {

double SettleCase::side_m() const {
  // lattice columns per side: 16 for 4096 particles in 16 layers
  const double cols = std::ceil(16.0 * std::sqrt(static_cast<double>(count) / 4096.0) - 1e-9);
  return 0.04 * cols / 16.0;
}

double SettleCase::particle_volume_m3() const { return std::numbers::pi / 6.0 * diameter_m * diameter_m * diameter_m; }

dem::Model settle_model(const SettleCase& c) {
  dem::Model m;
  m.energy_tally = c.energy_tally;
  dem::Material mat{"settle", c.youngs_modulus_Pa, c.poisson_ratio, c.density_kg_m3};
  dem::Interaction in;
  in.friction = c.friction;
  in.restitution = c.restitution;
  m.materials.add(mat, in);
  m.contact = {"hertz", "restitution", "mindlin", "none"};
  const double L = c.side_m(), H = c.height_m;
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {L, L, H};
  m.gravity_m_s2 = {0, 0, -9.81};
  m.dt_s = c.dt_s;
  m.skin_m = c.skin_m;
  m.max_radius_m = 0.5 * c.diameter_m;
  m.walls.push_back(dem::Wall::plane("x-", {0, 0, 0}, {1, 0, 0}, 0));
  m.walls.push_back(dem::Wall::plane("x+", {L, 0, 0}, {-1, 0, 0}, 0));
  m.walls.push_back(dem::Wall::plane("y-", {0, 0, 0}, {0, 1, 0}, 0));
  m.walls.push_back(dem::Wall::plane("y+", {0, L, 0}, {0, -1, 0}, 0));
  m.walls.push_back(dem::Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  m.walls.push_back(dem::Wall::plane("lid", {0, 0, H}, {0, 0, -1}, 0));
  return m;
}

dem::Fill settle_fill(const SettleCase& c) {
  dem::Fill f;
  f.name = "settle";
  f.region = dem::Region::box({0, 0, 0}, {c.side_m(), c.side_m(), c.height_m});
  f.count = c.count;
  f.size.kind = dem::SizeDistribution::Kind::fixed;
  f.size.diameter_m = c.diameter_m;
  f.pattern = dem::Fill::Pattern::lattice;
  f.lattice_jitter_m = c.lattice_jitter_m;
  f.velocity_jitter_m_s = c.velocity_jitter_m_s;
  return f;
}

double solid_fraction(const SettleCase& c, const std::vector<Vec3>& x) {
  const double L = c.side_m(), r = 0.5 * c.diameter_m;
  const int m = std::max(1, static_cast<int>(std::floor(L / (2.5 * c.diameter_m))));
  std::vector<double> top(static_cast<std::size_t>(m * m), 0.0);
  for (const Vec3& p : x) {
    const int ix = std::clamp(static_cast<int>(p.x / L * m), 0, m - 1);
    const int iy = std::clamp(static_cast<int>(p.y / L * m), 0, m - 1);
    double& t = top[static_cast<std::size_t>(ix + m * iy)];
    t = std::max(t, p.z + r);
  }
  double h = 0;
  for (double t : top) h += t;
  h /= static_cast<double>(top.size());
  return static_cast<double>(x.size()) * c.particle_volume_m3() / (L * L * h);
}

}  // namespace augur::bench
