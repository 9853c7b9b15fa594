// Walls: analytic planes and cylinders, and triangle meshes; all rigid,
// each with a pose and twist, each accumulating the wrench the particles
// exert on it.
//
// Geometry lives in the wall's body frame B.  At t = 0 the body frame
// coincides with the world frame, so a mesh file's coordinates are world
// coordinates at the start.  Motion moves the frame (pose X_WB, twist).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dem/trimesh.hpp"
#include "dem/vec3.hpp"

namespace augur::dem {

struct WallMotion {
  enum class Kind {
    fixed,      // never moves
    rotate,     // constant angular speed about a fixed axis
    translate,  // constant velocity
    external,   // pose and twist set by a coupled model (machine/, coupling/)
    load        // a servo lid: moves along `axis` only, so that the particles' force on it is force_N
  };
  Kind kind = Kind::fixed;
  Vec3 axis_point_m;          // rotate: a point on the axis (world)
  Vec3 axis{0, 0, 1};         // rotate: unit axis, right-handed; load: the unit direction of the applied force
  double omega_rad_s = 0;     // rotate: angular speed
  Vec3 velocity_m_s;          // translate
  double start_s = 0;         // motion begins at this time
  // load: the target force ramps linearly from 0 at start_s to force_N at start_s + ramp_s; the
  // wall's speed along axis is max_speed_m_s x (target - the particles' resistance) / force_N,
  // clipped to +-max_speed_m_s (Simulation::push_loaded_walls): a proportional servo, as
  // LIGGGHTS's servo walls, first order and so without the bouncing of a lid with a mass
  double force_N = 0;
  double max_speed_m_s = 0;
  double ramp_s = 0;
  double applied_force_N(double t) const {
    if (t < start_s) return 0;
    return ramp_s > 0 && t < start_s + ramp_s ? force_N * (t - start_s) / ramp_s : force_N;
  }
};

// a mesh wall's smooth angle (Wall::smooth_angle_deg), degrees
inline constexpr double kDefaultSmoothAngleDeg = 30;

struct Wall {
  enum class Kind { plane, cylinder, mesh };
  std::string name;
  Kind kind = Kind::plane;
  int material = 0;
  // plane: particles live on the side the normal points to
  Vec3 point;                 // m, body frame
  Vec3 normal{0, 0, 1};       // unit, body frame
  // cylinder: particles inside (a drum) or outside (a shaft)
  Vec3 axis_point;            // m, body frame
  Vec3 axis{0, 0, 1};         // unit, body frame
  double radius = 0;          // m
  bool inside = true;
  double extent_lo = -1e300, extent_hi = 1e300;  // axial extent measured from axis_point (m)
  // > 0: a tube, its wall this thick about `radius` and closed by flat rims at
  // the extent's ends, with particles on both sides (`inside` unused)
  double thickness = 0;       // m
  // mesh
  std::shared_ptr<const TriMesh> mesh;
  // contacts whose normals lie within this angle of a nearer one's touch one smooth
  // surface and count once (dem/mesh_contact.hpp); 0: every face contact counts
  double smooth_angle_deg = kDefaultSmoothAngleDeg;
  WallMotion motion;
  Vec3 moment_point;          // torque reference point, body frame (m)

  static Wall plane(std::string name, const Vec3& point, const Vec3& unit_normal, int material) {
    Wall w;
    w.name = std::move(name);
    w.kind = Kind::plane;
    w.point = point;
    w.normal = unit_normal;
    w.material = material;
    w.moment_point = point;
    return w;
  }
  static Wall cylinder(std::string name, const Vec3& axis_point, const Vec3& unit_axis, double radius, bool inside,
                       int material) {
    Wall w;
    w.name = std::move(name);
    w.kind = Kind::cylinder;
    w.axis_point = axis_point;
    w.axis = unit_axis;
    w.radius = radius;
    w.inside = inside;
    w.material = material;
    w.moment_point = axis_point;
    return w;
  }
  static Wall from_mesh(std::string name, std::shared_ptr<const TriMesh> m, int material) {
    Wall w;
    w.name = std::move(name);
    w.kind = Kind::mesh;
    w.mesh = std::move(m);
    w.material = material;
    return w;
  }

  // How far the surface points the particles can touch lie from the wall's
  // axis (motion.axis_point_m, motion.axis): bounds how far a rigid motion
  // moves the surface (surface_travel).
  struct Reach {
    Vec3 axis_point, axis{0, 0, 1};  // body frame
    double radial_m = 0;             // largest distance from the axis line
    double axial_m = 0;              // largest |distance along the axis| from axis_point
    double origin_m = 0;             // largest distance from the body origin
  };
  Reach reach(const Vec3& domain_lo, const Vec3& domain_hi) const;
};

// Pose and twist of a wall: state.
struct WallState {
  Pose X_WB;             // pose of the body frame
  Vec3 v_WBo;            // velocity of the body origin (m/s)
  Vec3 w_WB;             // angular velocity (rad/s)
  Pose X_WB_build;       // pose when the contact candidates were last found
  double angle_rad = 0;  // rotate: angle turned so far

  // velocity of the wall material at world point p
  Vec3 velocity_at(const Vec3& p_W) const { return v_WBo + cross(w_WB, p_W - X_WB.p); }
};

// Force and torque the particles exert on a wall during the last step.
struct WallLoad {
  Vec3 force_N;    // world frame
  Vec3 torque_Nm;  // about the wall's moment point, world frame
};

// Contact geometry between a sphere and a wall surface, world frame.
struct WallTouch {
  Vec3 point;      // contact point on the wall surface
  Vec3 n;          // unit normal, wall -> sphere centre
  double gap = 0;  // distance from the surface to the centre (m); overlap = radius - gap
  // the wall's curvature across the contact, seen from the sphere (1/m): +1/r inside a
  // cylinder of radius r (concave), -1/r outside one (convex), 0 for planes, rims and meshes
  double curvature_1_m = 0;
};

// R* of a sphere of radius R touching a wall of curvature kappa in one direction
// (WallTouch::curvature_1_m): Hertz's equivalent radius sqrt(R'_1 R'_2) of the relative
// radii R'_1 = 1/(1/R - kappa), R'_2 = R (Johnson, Contact Mechanics, 1985, 4.2; the
// ellipticity's correction to the load is 0.3 % at R kappa = 1/4), R for a flat wall.
// LAMMPS's zcylinder takes the mean curvature instead, 1/R* = 1/R - kappa/2 (0.3 % below
// this at R kappa = 0.15).  Past a tube's rim (its edge, curvature 0) R* falls back to R:
// the force steps there by up to 7 % at R kappa = 1/4.  A sphere as wide as the bore (R kappa >= 1) is held at 1000 R.
inline double wall_contact_radius(double R, double kappa) {
  const double s = 1.0 - R * kappa;
  return s > 1e-6 ? R / std::sqrt(s) : 1e3 * R;
}

// The largest R* of a sphere of radius up to r_max, pairs (R* <= r_max/2) and walls: a drum's
// or a tube's bore raises it above r_max (the contact law's reach in tension grows with R*)
inline double largest_contact_radius(const std::vector<Wall>& walls, double r_max) {
  double r = r_max;
  for (const Wall& w : walls) {
    if (w.kind != Wall::Kind::cylinder || !(w.inside || w.thickness > 0)) continue;
    const double bore = w.thickness > 0 ? w.radius - 0.5 * w.thickness : w.radius;
    if (bore > 0) r = std::max(r, wall_contact_radius(r_max, 1.0 / bore));
  }
  return r;
}

// Upper bound on how far any surface point of a wall moved from its pose at
// the last list build (X_WB_build) to now, for any rigid motion:
//   min(|d(a)| + theta rho + l |R u - R_build u|,  |d(o)| + theta r_o)
// with d(a), d(o) the displacements of the axis point and the body origin,
// theta the relative rotation angle, rho and l the radial and axial reach
// about the axis u, r_o the reach from the origin.  For a rotation about the
// wall's own axis it is theta rho, the exact arc of the outermost point.
double surface_travel(const Wall::Reach& r, const WallState& s);

// Analytic walls: nearest surface point to a world point c (planes, cylinders, tubes);
// gap < 0 on the wall's solid side.
// (inline: the contact kernels inline it into each instruction-set clone, dem/isa.hpp)
inline WallTouch touch_analytic(const Wall& w, const WallState& s, const Vec3& c) {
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
  const Vec3 radial = rel - axial * u;
  const double rho = norm(radial);
  Vec3 e = rho > 0 ? (1.0 / rho) * radial : Vec3{};
  if (rho == 0) {  // on the axis: any radial direction
    e = std::fabs(u.x) < 0.9 ? normalized(cross(u, Vec3{1, 0, 0})) : normalized(cross(u, Vec3{0, 1, 0}));
  }
  if (w.thickness > 0) {
    // a tube: in the (radial, axial) half-plane its wall is the rectangle
    // [radius -+ thickness/2] x [extent_lo, extent_hi]; the nearest point of it
    const double half = 0.5 * w.thickness, dr = rho - w.radius;
    const double er = std::fabs(dr) - half;                // > 0: off the wall radially, by er
    const Vec3 side = dr >= 0 ? e : -1.0 * e;              // from the wall's nearer face outwards
    const double r_face = w.radius + (dr >= 0 ? half : -half);
    const bool upper = axial > 0.5 * w.extent_lo + 0.5 * w.extent_hi;
    const double a_end = upper ? w.extent_hi : w.extent_lo;
    const double ea = upper ? axial - a_end : a_end - axial;  // > 0: beyond the nearer rim, by ea
    const Vec3 end = upper ? u : -1.0 * u;
    if (er > 0 && ea > 0) {  // off a rim's edge
      t.gap = std::hypot(er, ea);
      t.n = (1.0 / t.gap) * (er * side + ea * end);
      t.point = a + a_end * u + r_face * e;
    } else if (ea > er) {    // off a rim (ea > 0), or in the wall nearer the rim (gap < 0)
      t.gap = ea;
      t.n = end;
      t.point = a + a_end * u + rho * e;
    } else {                 // off a face, or in the wall nearer the face
      t.gap = er;
      t.n = side;
      t.point = a + axial * u + r_face * e;
      t.curvature_1_m = (dr >= 0 ? -1.0 : 1.0) / r_face;  // the outer face is convex, the bore concave
    }
    return t;
  }
  if (axial < w.extent_lo || axial > w.extent_hi) {
    t.gap = INFINITY;  // beyond the cylinder's ends
    return t;
  }
  t.point = a + axial * u + w.radius * e;
  if (w.inside) {
    t.gap = w.radius - rho;
    t.n = -e;
    t.curvature_1_m = 1.0 / w.radius;
  } else {
    t.gap = rho - w.radius;
    t.n = e;
    t.curvature_1_m = -1.0 / w.radius;
  }
  return t;
}

// true if world point c lies on the wall's solid side, where no particle centre may be
// (Crossing): behind a plane, beyond a cylinder's surface within its extent on the
// side away from the particles, in the solid of a closed mesh (never for an open one)
bool on_solid_side(const Wall& w, const WallState& s, const Vec3& c);

// Pose and twist of a rotation by angle_rad about the axis through axis_point
// (unit axis), turning at omega_rad_s (prescribed motion and coupled shafts).
void set_rotation(WallState& s, const Vec3& axis_point, const Vec3& axis, double angle_rad, double omega_rad_s);
// Sets the pose and twist of a wall with prescribed motion at time t.
void prescribe_motion(const Wall& w, WallState& s, double t);

}  // namespace augur::dem
