#include "lab/measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/sphere_hash.hpp"

namespace augur::lab {

double Vessel::volume_m3() const { return std::numbers::pi * radius_m * radius_m * height_m; }

void frame_about(const Vec3& axis, Vec3& e1, Vec3& e2) {
  // e1 = y x axis, or z x axis when the axis is near y
  const Vec3 ref = std::fabs(axis.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  e1 = normalized(cross(ref, axis));
  e2 = cross(axis, e1);
}

VesselFill measure_vessel(const Vessel& v, std::span<const Vec3> x, std::span<const double> radius_m,
                          std::span<const double> mass_kg) {
  VesselFill f;
  const double R = v.radius_m, H = v.height_m;
  double below_kg = 0, d_sum = 0, solid_m3 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 rel = x[i] - v.base_centre_m;
    const double s = dot(rel, v.axis);
    if (s < 0 || norm2(rel - s * v.axis) > R * R) continue;
    ++f.in_vessel;
    const double r = radius_m[i], rho = mass_kg[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const double h = std::clamp(H - (s - r), 0.0, 2 * r);  // the height of the sphere's part below the rim
    below_kg += rho * std::numbers::pi * h * h * (3 * r - h) / 3;
    if (s >= H) continue;
    ++f.below_rim;
    f.mass_kg += mass_kg[i];
    d_sum += 2 * r;
    solid_m3 += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double V = v.volume_m3();
  f.bulk_density_kg_m3 = f.mass_kg / V;
  f.bulk_density_by_volume_kg_m3 = below_kg / V;
  if (f.below_rim == 0) return f;
  f.particle_density_kg_m3 = f.mass_kg / solid_m3;
  f.solid_fraction = f.bulk_density_kg_m3 / f.particle_density_kg_m3;
  f.mean_diameter_m = d_sum / static_cast<double>(f.below_rim);
  // interior: the share of a point grid inside a sphere (cells of the largest diameter)
  const double d = f.mean_diameter_m;
  double d_max = 0;
  for (double r : radius_m) d_max = std::max(d_max, 2 * r);
  dem::SphereHash spheres(d_max);
  for (std::size_t i = 0; i < x.size(); ++i) spheres.add(x[i], radius_m[i]);
  Vec3 e1, e2;
  frame_about(v.axis, e1, e2);
  const double step = 0.1 * d, ri = R - 2 * d, s0 = 2 * d, s1 = H - 2 * d;
  std::int64_t total = 0, solid = 0;
  for (double s = s0 + 0.5 * step; s < s1; s += step)
    for (double b = -ri + 0.5 * step; b < ri; b += step)
      for (double a = -ri + 0.5 * step; a < ri; a += step) {
        if (a * a + b * b > ri * ri) continue;
        ++total;
        solid += spheres.overlaps(v.base_centre_m + a * e1 + b * e2 + s * v.axis, 0);
      }
  f.interior_solid_fraction = total > 0 ? static_cast<double>(solid) / static_cast<double>(total) : 0;
  return f;
}

HeapFit fit_heap(const HeapBase& b, std::span<const Vec3> x, std::span<const double> radius_m) {
  HeapFit fit;
  double r_max = 0;
  for (double r : radius_m) r_max = std::max(r_max, r);
  Vec3 e1, e2;
  frame_about(b.up, e1, e2);
  // the spheres on the base: above it (a millimetre's tolerance for the contact overlap) and over it
  struct OnBase {
    double r, azimuth, top;
  };
  std::vector<OnBase> on;
  double d_sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 rel = x[i] - b.centre_m;
    const double h = dot(rel, b.up), a = dot(rel, e1), c = dot(rel, e2);
    const double r = std::hypot(a, c);
    if (h <= -1e-3 || r >= b.radius_m + 2 * r_max) continue;
    on.push_back({r, std::atan2(c, a), h + radius_m[i]});
    d_sum += 2 * radius_m[i];
    fit.top_m = std::max(fit.top_m, h + radius_m[i]);
  }
  fit.on_base = static_cast<std::int64_t>(on.size());
  if (on.empty()) return fit;
  const double d = d_sum / static_cast<double>(on.size());
  fit.mean_diameter_m = d;
  // radial bins of one mean diameter over the fitted band
  const double lo = b.fit_from * b.radius_m, hi = b.fit_to * b.radius_m;
  std::vector<double> edges;
  for (int k = 0; lo + k * d <= hi + 1e-12; ++k) edges.push_back(lo + k * d);
  const double width = 2 * std::numbers::pi / b.sectors;
  // the sector of an azimuth in [-pi, pi]: by index, so that rounding loses no sphere at pi
  auto sector_of = [&](double az) { return std::clamp(static_cast<int>((az + std::numbers::pi) / width), 0, b.sectors - 1); };
  double sum = 0;
  for (int s = 0; s < b.sectors; ++s) {
    HeapSector sec;
    sec.azimuth_from_rad = -std::numbers::pi + width * s;
    sec.azimuth_to_rad = sec.azimuth_from_rad + width;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
      double top = -INFINITY;
      for (const OnBase& p : on)
        if (sector_of(p.azimuth) == s && p.r >= edges[k] && p.r < edges[k + 1]) top = std::max(top, p.top);
      if (std::isfinite(top)) {
        sec.r_m.push_back(0.5 * (edges[k] + edges[k + 1]));
        sec.top_m.push_back(top);
      }
    }
    const std::size_t n = sec.r_m.size();
    if (n >= 4) {  // least squares: top = intercept + slope r
      double mr = 0, mt = 0;
      for (std::size_t k = 0; k < n; ++k) mr += sec.r_m[k], mt += sec.top_m[k];
      mr /= static_cast<double>(n);
      mt /= static_cast<double>(n);
      double srr = 0, srt = 0;
      for (std::size_t k = 0; k < n; ++k) {
        srr += (sec.r_m[k] - mr) * (sec.r_m[k] - mr);
        srt += (sec.r_m[k] - mr) * (sec.top_m[k] - mt);
      }
      sec.fitted = true;
      sec.slope = srt / srr;
      sec.intercept_m = mt - sec.slope * mr;
      sec.angle_deg = std::atan(-sec.slope) * 180 / std::numbers::pi;
      ++fit.sectors_fitted;
      sum += sec.angle_deg;
    }
    fit.sectors.push_back(std::move(sec));
  }
  const double n = fit.sectors_fitted;
  fit.angle_deg = n > 0 ? sum / n : NAN;  // no sector fitted: no angle (never a 0 deg mean)
  double ss = 0;
  for (const HeapSector& sec : fit.sectors)
    if (sec.fitted) ss += (sec.angle_deg - fit.angle_deg) * (sec.angle_deg - fit.angle_deg);
  if (n > 1) fit.spread_deg = std::sqrt(ss / (n - 1));
  return fit;
}

ShearCurve measure_shear(const ShearBox& b, std::span<const double> t_s, std::span<const Vec3> plate_force_N) {
  ShearCurve c;
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    if (t_s[k] <= b.start_s) continue;
    c.displacement_m.push_back(b.speed_m_s * (t_s[k] - b.start_s));
    c.shear_force_N.push_back(-dot(plate_force_N[k], b.direction));  // the sample holds the plate back
    c.normal_force_N.push_back(-dot(plate_force_N[k], b.normal));    // and presses it down
  }
  const std::size_t n = c.displacement_m.size();
  if (n == 0) {
    c.phi_at = NAN;
    return c;
  }
  // the moving mean of F_S and F_N over smooth_m of displacement centred on each row
  std::size_t lo = 0, hi = 0;
  double fs = 0, fn = 0, sn = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = c.displacement_m[k];
    while (hi < n && c.displacement_m[hi] <= u + 0.5 * b.smooth_m) fs += c.shear_force_N[hi], fn += c.normal_force_N[hi++];
    while (c.displacement_m[lo] < u - 0.5 * b.smooth_m) fs -= c.shear_force_N[lo], fn -= c.normal_force_N[lo++];
    c.phi.push_back(fn > 0 ? fs / fn : 0.0);
    sn += c.normal_force_N[k];
  }
  c.normal_stress_Pa = b.area_m2 > 0 ? sn / static_cast<double>(n) / b.area_m2 : 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (c.phi[k] > c.peak_phi) c.peak_phi = c.phi[k], c.peak_at_m = c.displacement_m[k];
  c.phi_at = NAN;
  if (c.displacement_m.front() >= b.at_m) c.phi_at = c.phi.front();  // the first row is past it: no extrapolation
  for (std::size_t k = 1; k < n && std::isnan(c.phi_at); ++k)
    if (c.displacement_m[k] >= b.at_m) {
      const double u0 = c.displacement_m[k - 1], u1 = c.displacement_m[k];
      const double w = u1 > u0 ? (b.at_m - u0) / (u1 - u0) : 1.0;
      c.phi_at = (1 - w) * c.phi[k - 1] + w * c.phi[k];
      break;
    }
  return c;
}

}  // namespace augur::lab
