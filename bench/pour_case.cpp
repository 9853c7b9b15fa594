#include "bench/pour_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem/rng.hpp"
#include "lab/measure.hpp"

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
  lab::Vessel v;  // the lab's vessel (lab/measure.hpp): the wall's radius, the rim's height
  v.radius_m = c.cylinder_radius_m;
  v.height_m = c.rim_height_m;
  const lab::VesselFill f = lab::measure_vessel(v, x, std::vector<double>(x.size(), 0.5 * c.diameter_m),
                                                std::vector<double>(x.size(), c.particle_mass_kg()));
  PourBed b;
  b.bulk_density_kg_m3 = f.bulk_density_kg_m3;
  b.bulk_density_by_volume_kg_m3 = f.bulk_density_by_volume_kg_m3;
  b.bulk_solid_fraction = f.solid_fraction;
  b.interior_solid_fraction = f.interior_solid_fraction;
  b.below_rim = f.below_rim;
  b.in_cylinder = f.in_vessel;
  return b;
}

}  // namespace augur::bench
