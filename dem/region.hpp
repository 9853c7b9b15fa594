// Simulation domain and geometric regions (insertion, outlets, measurement).
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "dem/rng.hpp"
#include "dem/vec3.hpp"

namespace augur::dem {

// Axis-aligned simulation box.  Along a periodic axis particles wrap around;
// along the others a particle whose centre leaves the box is removed and its
// mass counted as lost.
struct Domain {
  Vec3 lo, hi;                                 // m
  std::array<bool, 3> periodic{false, false, false};
  Vec3 length() const { return hi - lo; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  // true if p is inside along every non-periodic axis
  bool contains(const Vec3& p) const {
    for (int d = 0; d < 3; ++d)
      if (!periodic[d] && (p[d] < lo[d] || p[d] > hi[d])) return false;
    return true;
  }
};

// A box or a finite cylinder.
struct Region {
  enum class Kind { box, cylinder };
  Kind kind = Kind::box;
  Vec3 lo, hi;           // box corners (m)
  Vec3 base_center;      // cylinder: centre of the base disc (m)
  Vec3 axis{0, 0, 1};    // cylinder: unit axis, base -> top
  double radius = 0;     // cylinder radius (m)
  double height = 0;     // cylinder height (m)

  static Region box(const Vec3& lo, const Vec3& hi) {
    Region r;
    r.kind = Kind::box;
    r.lo = lo;
    r.hi = hi;
    return r;
  }
  static Region cylinder(const Vec3& base, const Vec3& unit_axis, double radius, double height) {
    Region r;
    r.kind = Kind::cylinder;
    r.base_center = base;
    r.axis = unit_axis;
    r.radius = radius;
    r.height = height;
    return r;
  }

  double volume() const {
    if (kind == Kind::box) {
      const Vec3 l = hi - lo;
      return l.x * l.y * l.z;
    }
    return std::numbers::pi * radius * radius * height;
  }

  // inside, with the boundary shrunk by `margin` (m): a sphere of radius margin centred at p fits
  bool contains(const Vec3& p, double margin = 0) const {
    if (kind == Kind::box) {
      for (int d = 0; d < 3; ++d)
        if (p[d] < lo[d] + margin || p[d] > hi[d] - margin) return false;
      return true;
    }
    const Vec3 rel = p - base_center;
    const double s = dot(rel, axis);
    if (s < margin || s > height - margin) return false;
    const double rr = radius - margin;
    return rr >= 0 && norm2(rel - s * axis) <= rr * rr;
  }

  // uniform sample of a point where a sphere of radius margin fits
  Vec3 sample(Rng& rng, double margin = 0) const {
    if (kind == Kind::box)
      return {rng.uniform(lo.x + margin, hi.x - margin), rng.uniform(lo.y + margin, hi.y - margin),
              rng.uniform(lo.z + margin, hi.z - margin)};
    const double rr = radius - margin;
    const double rho = rr * std::sqrt(rng.uniform());
    const double phi = 2 * std::numbers::pi * rng.uniform();
    const double s = rng.uniform(margin, height - margin);
    Vec3 e1 = std::fabs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e1 = normalized(e1 - dot(e1, axis) * axis);
    const Vec3 e2 = cross(axis, e1);
    return base_center + s * axis + (rho * std::cos(phi)) * e1 + (rho * std::sin(phi)) * e2;
  }

  // axis-aligned bounds
  void bounds(Vec3& out_lo, Vec3& out_hi) const {
    if (kind == Kind::box) {
      out_lo = lo;
      out_hi = hi;
      return;
    }
    const Vec3 top = base_center + height * axis;
    for (int d = 0; d < 3; ++d) {
      const double ext = radius * std::sqrt(std::fmax(0.0, 1.0 - axis[d] * axis[d]));
      out_lo[d] = std::fmin(base_center[d], top[d]) - ext;
      out_hi[d] = std::fmax(base_center[d], top[d]) + ext;
    }
  }
};

}  // namespace augur::dem
