#include "bench/pour_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem/rng.hpp"
#include "dem/sphere_hash.hpp"

namespace augur::bench {

namespace {
constexpr double kG = 9.81;
}

double PourCase::particle_volume_m3() const { return std::numbers::pi / 6.0 * diameter_m * diameter_m * diameter_m; }
double PourCase::particle_mass_kg() const { return density_kg_m3 * particle_volume_m3(); }
double PourCase::cylinder_volume_m3() const { return std::numbers::pi * cylinder_radius_m * cylinder_radius_m * rim_height_m; }

double PourCase::lammps_k_roll_N_m() const {
  const double e_star = youngs_modulus_Pa / (2 * (1 - poisson_ratio * poisson_ratio));
  const double r_star = 0.25 * diameter_m;
  const double f = 5 * particle_mass_kg() * kG;
  const double delta = std::pow(3 * f / (4 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
  const double s_n = 2 * e_star * std::sqrt(r_star * delta);
  return 2.25 * s_n * rolling_friction * rolling_friction;
}

std::vector<PouredParticle> pour_particles(const PourCase& c) {
  const double r = 0.5 * c.diameter_m, h = c.pour_hi_m - c.pour_lo_m, v0 = c.pour_speed_m_s;
  if (!(h > c.diameter_m) || !(c.pour_radius_m > c.diameter_m) || !(c.mass_rate_kg_s > 0) || c.count < 1)
    throw std::invalid_argument("pour case: the region must be wider and taller than a particle, the rate positive");
  // a batch every time a particle takes to fall through the region from its top: h = v0 T + g T^2 / 2
  const double T = (-v0 + std::sqrt(v0 * v0 + 2 * kG * h)) / kG;
  const std::int64_t every = std::max<std::int64_t>(1, std::llround(T / c.dt_s));
  const double t_batch = static_cast<double>(every) * c.dt_s;
  const std::int64_t per_batch = std::max<std::int64_t>(1, std::llround(c.mass_rate_kg_s * t_batch / c.particle_mass_kg()));
  Rng rng(c.seed);
  std::vector<PouredParticle> out;
  out.reserve(static_cast<std::size_t>(c.count));
  std::size_t previous = 0;  // first particle of the previous batch
  for (std::int64_t b = 0; static_cast<std::int64_t>(out.size()) < c.count; ++b) {
    const std::size_t first = out.size();
    // where the previous batch is now (free fall: no contact in the air)
    std::vector<Vec3> falling;
    for (std::size_t k = previous; k < first; ++k)
      falling.push_back(out[k].x + t_batch * out[k].v + Vec3{0, 0, -0.5 * kG * t_batch * t_batch});
    const std::int64_t n = std::min(per_batch, c.count - static_cast<std::int64_t>(first));
    for (std::int64_t q = 0; q < n; ++q) {
      bool placed = false;
      for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
        const double rho = (c.pour_radius_m - r) * std::sqrt(rng.uniform());
        const double phi = 2 * std::numbers::pi * rng.uniform();
        const Vec3 x{rho * std::cos(phi), rho * std::sin(phi), rng.uniform(c.pour_lo_m + r, c.pour_hi_m - r)};
        auto clear = [&](const Vec3& y) { return norm2(x - y) >= c.diameter_m * c.diameter_m; };
        bool ok = std::all_of(falling.begin(), falling.end(), clear);
        for (std::size_t k = first; ok && k < out.size(); ++k) ok = clear(out[k].x);
        if (!ok) continue;
        out.push_back({b * every, x, {0, 0, -std::sqrt(v0 * v0 + 2 * kG * (c.pour_hi_m - x.z))}});
        placed = true;
      }
      if (!placed)
        throw std::invalid_argument("pour case: a batch of " + std::to_string(n) +
                                    " particles does not fit the pour region; lower the mass rate or widen the region");
    }
    previous = first;
  }
  return out;
}

std::int64_t pour_steps(const PourCase& c, const std::vector<PouredParticle>& pour) {
  return (pour.empty() ? 0 : pour.back().step) + std::llround(c.settle_s / c.dt_s);
}

dem::Model pour_model(const PourCase& c) {
  dem::Model m;
  dem::Material mat{"pour", c.youngs_modulus_Pa, c.poisson_ratio, c.density_kg_m3};
  dem::Interaction in;
  in.friction = c.friction;
  in.restitution = c.restitution;
  in.rolling_friction = c.rolling_friction;
  in.rolling_damping = 0;  // LAMMPS's sds is given no dashpot either
  m.materials.add(mat, in);
  m.contact = {"hertz", "restitution", "mindlin", c.rolling_friction > 0 ? "epsd" : "none"};
  m.contact.coulomb_limit = c.coulomb_limit;
  const double R = c.cylinder_radius_m;
  m.domain.lo = {-R, -R, 0};
  m.domain.hi = {R, R, c.pour_hi_m + c.diameter_m};
  m.gravity_m_s2 = {0, 0, -kG};
  m.dt_s = c.dt_s;
  m.skin_m = c.skin_m;
  m.max_radius_m = 0.5 * c.diameter_m;
  m.walls.push_back(dem::Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  m.walls.push_back(dem::Wall::cylinder("cylinder", {0, 0, 0}, {0, 0, 1}, R, true, 0));
  return m;
}

PourBed measure_pour(const PourCase& c, const std::vector<Vec3>& x) {
  PourBed b;
  const double d = c.diameter_m, r = 0.5 * d, R = c.cylinder_radius_m;
  double below_m3 = 0;  // sphere volume below the rim
  for (const Vec3& p : x) {
    const bool inside = p.x * p.x + p.y * p.y <= R * R && p.z >= 0;
    b.in_cylinder += inside;
    b.below_rim += inside && p.z < c.rim_height_m;
    const double h = std::clamp(c.rim_height_m - (p.z - r), 0.0, d);  // the cap's height below the rim
    below_m3 += inside ? std::numbers::pi * h * h * (3 * r - h) / 3 : 0.0;
  }
  b.bulk_density_kg_m3 = static_cast<double>(b.below_rim) * c.particle_mass_kg() / c.cylinder_volume_m3();
  b.bulk_density_by_volume_kg_m3 = c.density_kg_m3 * below_m3 / c.cylinder_volume_m3();
  b.bulk_solid_fraction = b.bulk_density_kg_m3 / c.density_kg_m3;
  // interior: the share of a point grid inside a sphere
  dem::SphereHash spheres(d);
  for (const Vec3& p : x) spheres.add(p, r);
  const double h = 0.1 * d, ri = R - 2 * d, z0 = 2 * d, z1 = c.rim_height_m - 2 * d;
  std::int64_t total = 0, solid = 0;
  for (double z = z0 + 0.5 * h; z < z1; z += h)
    for (double y = -ri + 0.5 * h; y < ri; y += h)
      for (double xx = -ri + 0.5 * h; xx < ri; xx += h) {
        if (xx * xx + y * y > ri * ri) continue;
        ++total;
        solid += spheres.overlaps({xx, y, z}, 0);
      }
  b.interior_solid_fraction = total > 0 ? static_cast<double>(solid) / static_cast<double>(total) : 0;
  return b;
}

}  // namespace augur::bench
