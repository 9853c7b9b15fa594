#include "dem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/simulation.hpp"
#include "dem/sphere_hash.hpp"

namespace augur::dem {

// ---- size distributions ----

double SizeDistribution::max_diameter() const {
  switch (kind) {
    case Kind::fixed: return diameter_m;
    case Kind::uniform:
    case Kind::normal: return max_m;
    case Kind::list: return values_m.empty() ? 0 : *std::max_element(values_m.begin(), values_m.end());
  }
  return 0;
}

double SizeDistribution::min_diameter() const {
  switch (kind) {
    case Kind::fixed: return diameter_m;
    case Kind::uniform:
    case Kind::normal: return min_m;
    case Kind::list: return values_m.empty() ? 0 : *std::min_element(values_m.begin(), values_m.end());
  }
  return 0;
}

double SizeDistribution::sample_diameter(Rng& rng) const {
  switch (kind) {
    case Kind::fixed: return diameter_m;
    case Kind::uniform: return rng.uniform(min_m, max_m);
    case Kind::normal:
      for (int k = 0; k < 1000; ++k) {  // truncated normal by rejection
        const double d = mean_m + std_m * rng.normal();
        if (d >= min_m && d <= max_m) return d;
      }
      return std::clamp(mean_m, min_m, max_m);
    case Kind::list: {
      const double u = rng.uniform();
      double c = 0;
      for (std::size_t k = 0; k < values_m.size(); ++k) {
        c += fractions[k];
        if (u < c) return values_m[k];
      }
      return values_m.back();
    }
  }
  return diameter_m;
}

double SizeDistribution::mean_volume() const {
  const double k = std::numbers::pi / 6.0;
  switch (kind) {
    case Kind::fixed: return k * std::pow(diameter_m, 3);
    case Kind::uniform: return k * (std::pow(max_m, 4) - std::pow(min_m, 4)) / (4 * (max_m - min_m));
    case Kind::normal: {
      // numerical mean of d^3 over the truncated normal
      const int n = 400;
      double num = 0, den = 0;
      for (int q = 0; q <= n; ++q) {
        const double d = min_m + (max_m - min_m) * q / n;
        const double w = std::exp(-0.5 * std::pow((d - mean_m) / std_m, 2));
        num += w * d * d * d;
        den += w;
      }
      return k * num / den;
    }
    case Kind::list: {
      double v = 0;
      for (std::size_t q = 0; q < values_m.size(); ++q) v += fractions[q] * k * std::pow(values_m[q], 3);
      return v;
    }
  }
  return 0;
}

std::vector<double> SizeDistribution::mass_to_number_fractions(const std::vector<double>& d,
                                                               const std::vector<double>& mass) {
  std::vector<double> f(d.size());
  double s = 0;
  for (std::size_t k = 0; k < d.size(); ++k) s += f[k] = mass[k] / (d[k] * d[k] * d[k]);
  for (auto& x : f) x /= s;
  return f;
}

// ---- placement ----

namespace {

// true if a sphere at c of radius r is clear of every wall, on its particles' side
bool clear_of_walls(const Model& m, const State& s, const Vec3& c, double r) {
  std::vector<int> tris;
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const Wall& wall = m.walls[w];
    if (wall.kind == Wall::Kind::mesh) {
      tris.clear();
      const Vec3 c_B = s.walls[w].X_WB.to_body(c);
      wall.mesh->triangles_near(c_B, r, tris);
      if (!tris.empty() || wall.mesh->in_solid(c_B)) return false;  // touching, or in a closed mesh's solid
    } else if (touch_analytic(wall, s.walls[w], c).gap < r) {
      return false;
    }
  }
  return true;
}

// the periodic images of c that a sphere of reach `reach` can touch
std::vector<Vec3> images(const Domain& D, const Vec3& c, double reach) {
  std::vector<Vec3> out{c};
  for (int d = 0; d < 3; ++d) {
    if (!D.periodic[d]) continue;
    const std::size_t n = out.size();
    for (std::size_t k = 0; k < n; ++k) {
      Vec3 p = out[k];
      if (c[d] - D.lo[d] < reach) { p[d] += D.length()[d]; out.push_back(p); }
      else if (D.hi[d] - c[d] < reach) { p[d] -= D.length()[d]; out.push_back(p); }
    }
  }
  return out;
}

double sphere_mass(double density, double d) { return density * std::numbers::pi / 6.0 * d * d * d; }

Vec3 jittered(Rng& rng, const Vec3& v, double j) {
  if (j <= 0) return v;
  return v + Vec3{rng.uniform(-j, j), rng.uniform(-j, j), rng.uniform(-j, j)};
}

}  // namespace

void Simulation::fill(const Fill& spec) {
  Rng& rng = state_.rng;
  const Particles& P = state_.particles;
  const double dmax = spec.size.max_diameter();
  double rmax_all = 0.5 * dmax;
  for (double r : P.radius) rmax_all = std::max(rmax_all, r);
  SphereHash hash(2 * rmax_all);
  for (std::size_t i = 0; i < P.size(); ++i) hash.add(P.x[i], P.radius[i]);
  const double rho = model_.materials.material(spec.material).density_kg_m3;
  const bool by_count = spec.count > 0;
  std::int64_t placed = 0;
  double placed_kg = 0;
  auto want_more = [&](double d_next) {
    return by_count ? placed < spec.count : placed_kg + 0.5 * sphere_mass(rho, d_next) < spec.mass_kg;
  };
  auto free_at = [&](const Vec3& c, double r) {
    for (const Vec3& p : images(model_.domain, c, r + rmax_all))
      if (hash.overlaps(p, r)) return false;
    return clear_of_walls(model_, state_, c, r);
  };
  auto put = [&](const Vec3& c, double d) {
    add_particle(spec.material, 0.5 * d, c, jittered(rng, spec.velocity_m_s, spec.velocity_jitter_m_s));
    hash.add(c, 0.5 * d);
    ++placed;
    placed_kg += sphere_mass(rho, d);
  };
  const std::string what = "fill '" + spec.name + "'";
  const auto target = [&] {
    return by_count ? std::to_string(spec.count) + " particles" : std::to_string(spec.mass_kg) + " kg";
  };

  if (spec.pattern == Fill::Pattern::lattice) {
    const double s = dmax + 2 * spec.lattice_jitter_m + 1e-9 * dmax;
    const double margin = 0.5 * dmax + spec.lattice_jitter_m;
    Vec3 lo, hi;
    spec.region.bounds(lo, hi);
    int n[3];
    for (int d = 0; d < 3; ++d) n[d] = std::max(0, static_cast<int>(std::floor((hi[d] - lo[d] - 2 * margin) / s)) + 1);
    double d_next = spec.size.sample_diameter(rng);
    for (int z = 0; z < n[2] && want_more(d_next); ++z)
      for (int y = 0; y < n[1] && want_more(d_next); ++y)
        for (int x = 0; x < n[0] && want_more(d_next); ++x) {
          const Vec3 site{lo.x + margin + x * s, lo.y + margin + y * s, lo.z + margin + z * s};
          if (!spec.region.contains(site, margin)) continue;
          const Vec3 c = jittered(rng, site, spec.lattice_jitter_m);
          if (!free_at(c, 0.5 * d_next)) continue;
          put(c, d_next);
          d_next = spec.size.sample_diameter(rng);
        }
    if (want_more(d_next))
      throw InsertionError(what + ": the lattice (spacing " + std::to_string(s) + " m) holds only " +
                           std::to_string(placed) + " particles clear of walls and other particles, " + target() +
                           " were asked for; enlarge the region, reduce the jitter or ask for fewer");
    return;
  }

  // random sequential addition
  constexpr int kAttempts = 2000;
  for (;;) {
    const double d = spec.size.sample_diameter(rng);
    if (!want_more(d)) break;
    const double r = 0.5 * d;
    bool ok = false;
    for (int a = 0; a < kAttempts && !ok; ++a) {
      const Vec3 c = spec.region.sample(rng, r);
      if (!spec.region.contains(c, r) || !free_at(c, r)) continue;
      put(c, d);
      ok = true;
    }
    if (!ok) {
      const double phi = placed_kg / rho / spec.region.volume();
      throw InsertionError(what + ": placed only " + std::to_string(placed) + " of " + target() + " (solid fraction " +
                           std::to_string(phi) + " of the region) before " + std::to_string(kAttempts) +
                           " random tries failed in a row; random placement jams near 0.3: use pattern: lattice, "
                           "enlarge the region, or insert fewer");
    }
  }
}

// An inlet particle's velocity at c: v, or with fall_from_top its component along
// gravity as after a fall from the region's top (the bounding box's highest corner)
Vec3 Simulation::inlet_velocity(const Inlet& in, const Vec3& c, const Vec3& v) const {
  const Vec3& g = model_.gravity_m_s2;
  const double gn = norm(g);
  if (!in.fall_from_top || gn == 0.0) return v;
  const Vec3 down = (1.0 / gn) * g;
  Vec3 lo, hi;
  in.region.bounds(lo, hi);
  double top = -1e300;  // the highest point's height, -down . x
  for (int k = 0; k < 8; ++k)
    top = std::max(top, -dot(down, Vec3{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z}));
  const double h = std::max(0.0, top + dot(down, c));
  const double vg = dot(v, down);
  return v + (std::sqrt(vg * vg + 2.0 * gn * h) - vg) * down;
}

void Simulation::feed_inlets() {
  MassLedger& M = state_.ledger;
  const double dt = model_.dt_s, t = state_.time_s;
  for (std::size_t k = 0; k < model_.inlets.size(); ++k) {
    const Inlet& in = model_.inlets[k];
    if (t < in.start_s || t >= in.stop_s) continue;
    const double left = in.total_mass_kg - M.inlet_kg[k] - M.inlet_debt_kg[k];
    M.inlet_debt_kg[k] += std::max(0.0, std::min(in.mass_rate_kg_s * dt, left));
    const std::int64_t every =
        in.interval_s > 0 ? std::max<std::int64_t>(1, std::llround(in.interval_s / dt)) : 100;
    if (state_.step % every != 0) continue;
    const double rho = model_.materials.material(in.material).density_kg_m3;
    if (M.inlet_next_diameter_m[k] == 0) M.inlet_next_diameter_m[k] = in.size.sample_diameter(state_.rng);
    if (M.inlet_debt_kg[k] < sphere_mass(rho, M.inlet_next_diameter_m[k])) continue;
    // particles that could touch the inlet region
    const Particles& P = state_.particles;
    double rmax = 0.5 * in.size.max_diameter();
    for (double r : P.radius) rmax = std::max(rmax, r);
    Vec3 lo, hi;
    in.region.bounds(lo, hi);
    const Vec3 pad{2 * rmax, 2 * rmax, 2 * rmax};
    lo -= pad;
    hi += pad;
    SphereHash hash(2 * rmax);
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec3& x = P.x[i];
      if (x.x >= lo.x && x.y >= lo.y && x.z >= lo.z && x.x <= hi.x && x.y <= hi.y && x.z <= hi.z) hash.add(x, P.radius[i]);
    }
    for (;;) {
      const double d = M.inlet_next_diameter_m[k];
      const double m = sphere_mass(rho, d);
      if (M.inlet_debt_kg[k] < m) break;
      bool ok = false;
      for (int a = 0; a < 50 && !ok; ++a) {
        const Vec3 c = in.region.sample(state_.rng, 0.5 * d);
        if (!in.region.contains(c, 0.5 * d) || hash.overlaps(c, 0.5 * d) || !clear_of_walls(model_, state_, c, 0.5 * d))
          continue;
        add_particle(in.material, 0.5 * d, c, inlet_velocity(in, c, jittered(state_.rng, in.velocity_m_s, in.velocity_jitter_m_s)));
        hash.add(c, 0.5 * d);
        ok = true;
      }
      if (!ok) break;  // inlet blocked: the mass stays due
      M.inlet_debt_kg[k] -= m;
      M.inlet_kg[k] += m;
      M.inlet_next_diameter_m[k] = in.size.sample_diameter(state_.rng);
    }
  }
}

}  // namespace augur::dem
