#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>

namespace augur::dem {

Wall::Reach Wall::reach(const Vec3& domain_lo, const Vec3& domain_hi) const {
  Reach r;
  r.axis_point = motion.axis_point_m;  // body frame = world frame at t = 0
  r.axis = normalized(motion.axis);
  auto add = [&](const Vec3& p) {
    const Vec3 v = p - r.axis_point;
    const double a = dot(v, r.axis);
    r.axial_m = std::max(r.axial_m, std::fabs(a));
    r.radial_m = std::max(r.radial_m, norm(v - a * r.axis));
    r.origin_m = std::max(r.origin_m, norm(p));
  };
  // a triangle's farthest point from a line (or along it) is one of its vertices
  if (kind == Kind::mesh) {
    for (const auto& v : mesh->vertices()) add(v);
    return r;
  }
  // unbounded surfaces: the farthest point of the domain the particles can reach
  for (int c = 0; c < 8; ++c)
    add({(c & 1) ? domain_hi.x : domain_lo.x, (c & 2) ? domain_hi.y : domain_lo.y, (c & 4) ? domain_hi.z : domain_lo.z});
  return r;
}

double surface_travel(const Wall::Reach& r, const WallState& s) {
  // a surface point s_B moves by R_b (Q - 1)(s_B - a) + d(a), Q = R_b^T R; split
  // s_B - a into its parts along and across u: |(Q - 1) u| = |R u - R_b u|, and
  // |(Q - 1) v| <= theta |v| across
  const double theta = rotation_angle(s.X_WB.q * conj(s.X_WB_build.q));
  const double d_axis = norm(s.X_WB.to_world(r.axis_point) - s.X_WB_build.to_world(r.axis_point));
  const double tilt = norm(rotate(s.X_WB.q, r.axis) - rotate(s.X_WB_build.q, r.axis));
  const double about_axis = d_axis + theta * r.radial_m + r.axial_m * tilt;
  const double about_origin = norm(s.X_WB.p - s.X_WB_build.p) + theta * r.origin_m;  // any motion, any axis
  return std::min(about_axis, about_origin);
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
    case WallMotion::Kind::load:  // Simulation::move_walls: it needs the particles' force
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

bool on_solid_side(const Wall& w, const WallState& s, const Vec3& c) {
  if (w.kind == Wall::Kind::mesh) return w.mesh->in_solid(s.X_WB.to_body(c));
  return touch_analytic(w, s, c).gap < 0;
}

}  // namespace augur::dem
