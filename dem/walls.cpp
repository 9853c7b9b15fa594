#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>

namespace augur::dem {

double Wall::reach(const Vec3& domain_lo, const Vec3& domain_hi) const {
  if (kind == Kind::mesh) {
    double r2 = 0;
    for (const auto& v : mesh->vertices()) r2 = std::max(r2, norm2(v));
    return std::sqrt(r2);
  }
  // unbounded surfaces: the farthest point of the domain the particles can reach
  double r2 = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner{(c & 1) ? domain_hi.x : domain_lo.x, (c & 2) ? domain_hi.y : domain_lo.y,
                      (c & 4) ? domain_hi.z : domain_lo.z};
    r2 = std::max(r2, norm2(corner));
  }
  return std::sqrt(r2);
}

WallTouch touch_analytic(const Wall& w, const WallState& s, const Vec3& c) {
  WallTouch t;
  if (w.kind == Wall::Kind::plane) {
    // unturned body frame (every fixed wall): R = 1, no rotation needed
    const Quat& q = s.X_WB.q;
    const bool turned = q.w != 1.0 || q.x != 0.0 || q.y != 0.0 || q.z != 0.0;
    const Vec3 p0 = turned ? s.X_WB.to_world(w.point) : s.X_WB.p + w.point;
    t.n = turned ? rotate(q, w.normal) : w.normal;
    t.gap = dot(c - p0, t.n);
    t.point = c - t.gap * t.n;
    return t;
  }
  // cylinder
  const Vec3 a = s.X_WB.to_world(w.axis_point);
  const Vec3 u = rotate(s.X_WB.q, w.axis);
  const Vec3 rel = c - a;
  const double axial = dot(rel, u);
  if (axial < w.extent_lo || axial > w.extent_hi) {
    t.gap = INFINITY;  // beyond the cylinder's ends
    return t;
  }
  const Vec3 radial = rel - axial * u;
  const double rho = norm(radial);
  Vec3 e = rho > 0 ? (1.0 / rho) * radial : Vec3{};
  if (rho == 0) {  // on the axis: any radial direction
    e = std::fabs(u.x) < 0.9 ? normalized(cross(u, Vec3{1, 0, 0})) : normalized(cross(u, Vec3{0, 1, 0}));
  }
  t.point = a + axial * u + w.radius * e;
  if (w.inside) {
    t.gap = w.radius - rho;
    t.n = -e;
  } else {
    t.gap = rho - w.radius;
    t.n = e;
  }
  return t;
}

void set_rotation(WallState& s, const Vec3& axis_point, const Vec3& axis, double angle_rad, double omega_rad_s) {
  s.angle_rad = angle_rad;
  s.X_WB.q = Quat::from_axis_angle(axis, angle_rad);
  s.X_WB.p = axis_point - rotate(s.X_WB.q, axis_point);
  s.w_WB = omega_rad_s * axis;
  s.v_WBo = cross(s.w_WB, s.X_WB.p - axis_point);
}

void prescribe_motion(const Wall& w, WallState& s, double t) {
  const WallMotion& m = w.motion;
  const double tau = std::max(0.0, t - m.start_s);
  switch (m.kind) {
    case WallMotion::Kind::fixed:
    case WallMotion::Kind::external:
      return;
    case WallMotion::Kind::rotate:
      set_rotation(s, m.axis_point_m, m.axis, m.omega_rad_s * tau, t >= m.start_s ? m.omega_rad_s : 0.0);
      return;
    case WallMotion::Kind::translate:
      s.X_WB.p = tau * m.velocity_m_s;
      s.v_WBo = t >= m.start_s ? m.velocity_m_s : Vec3{};
      return;
  }
}

}  // namespace augur::dem
