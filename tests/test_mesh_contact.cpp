// Triangle-mesh walls against the analytic plane.
//
//  * The same impact (normal, and oblique with friction and spin) on the
//    analytic plane z = 0 and on a triangulated square in z = 0, aimed at a
//    face interior, an edge and a vertex, rebounds with the same velocity and
//    spin within 0.5 % (of the incident speed / of the plane's spin).
//  * A sphere rolling across a finely triangulated floor sees no bumps: the
//    normal force stays within 0.5 % of m g and there is one contact at all times.
//  * A sphere touching two or three non-coplanar patches (V-groove, box corner)
//    gets one contact per patch, and a sphere on a flat patch exactly one.
//  * Periodic domains: a floor (analytic plane, or a mesh spanning the
//    period) gives one contact across the periodic seams.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kR = 0.01;

// Square [x0, x0 + n h] x [y0, y0 + n h] in z = 0, each cell split into two
// triangles along alternating diagonals (so vertices join 4 or 8 triangles),
// wound counter-clockwise seen from +z.
std::shared_ptr<TriMesh> square_mesh(double x0, double y0, double h, int n) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.push_back({x0 + i * h, y0 + j * h, 0});
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, c, d});
      }
    }
  auto m = std::make_shared<TriMesh>(std::move(v), std::move(t));
  EXPECT_TRUE(m->issues().empty());
  return m;
}

Model base_model(double E, double e, double mu, const Vec3& g, double dt) {
  Model m;
  Interaction in;
  in.friction = mu;
  in.restitution = e;
  m.materials.add(Material{"sphere", E, 0.3, 2500}, in);
  m.materials.add(Material{"wall", E, 0.3, 2500}, in);
  m.materials.set_all_interactions(in);
  m.gravity_m_s2 = g;
  m.dt_s = dt;
  m.max_radius_m = kR;
  m.domain.lo = {-1, -1, -1};
  m.domain.hi = {1, 1, 1};
  return m;
}

struct Rebound {
  Vec3 v, w;
  int max_contacts = 0;
  bool separated = false;
};

// One impact of a sphere whose lowest point is about to touch z = 0 at (x, y)
// (mid: reaches (x, y) half-way through the contact, so it slides across the
// edge or vertex there while in contact).
Rebound impact(bool mesh, double x, double y, const Vec3& v0, const Vec3& w0, bool mid = false) {
  const double E = 1e9;
  // Hertz contact time at |v0.z|, dt = t_c / 1000
  const double mass = sphere_mass(2500, kR);
  const double E_star = E / (2 * (1 - 0.09));
  const HertzImpact h = hertz_impact(E_star, kR, mass, -v0.z);
  Model m = base_model(E, 0.5, 0.3, {0, 0, 0}, h.t_c / 1000);
  if (mesh) {
    m.walls.push_back(Wall::from_mesh("floor", square_mesh(-0.1, -0.1, kR, 20), 1));
  } else {
    m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
  }
  Simulation s(m, 1);
  // start 3 steps before touching, shifted back along the path so the first
  // touch is at (x, y)
  const double lead = 3 * m.dt_s + (mid ? 0.5 * h.t_c : 0.0);
  s.add_particle(0, kR, {x - v0.x * lead, y - v0.y * lead, kR - v0.z * 3 * m.dt_s}, v0, w0);
  Rebound r;
  bool touched = false;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    const int c = static_cast<int>(s.report().wall_contacts);
    r.max_contacts = std::max(r.max_contacts, c);
    if (c > 0) {
      touched = true;
    } else if (touched) {
      r.separated = true;
      break;
    }
  }
  r.v = s.state().particles.v[0];
  r.w = s.state().particles.omega[0];
  return r;
}

}  // namespace

// Face interior, edge (cell side; diagonal) and vertex (joining 4 and 8
// triangles), normal and oblique: 0.5 % (the brief's tolerance) on the
// velocity difference relative to the incident speed and on the spin
// difference relative to the plane's spin (or to |v0|/R when that is zero).
TEST(MeshContact, ImpactMatchesAnalyticPlane) {
  struct Spot {
    const char* what;
    double x, y;
  };
  // grid spacing kR, origin -0.1: vertices at multiples of kR
  const Spot spots[] = {{"face", 0.0033, 0.0071},     {"edge (cell side)", 0.0, 0.0043},
                        {"edge (diagonal)", 0.005, 0.005}, {"vertex (4 triangles)", 0.01, 0.0},
                        {"vertex (8 triangles)", 0.0, 0.0}};
  struct Shot {
    const char* what;
    Vec3 v, w;
  };
  const Shot shots[] = {{"normal", {0, 0, -1.0}, {}},
                        {"oblique", {0.6, 0.25, -1.0}, {}},
                        {"oblique + spin", {-0.4, 0.3, -0.8}, {20, -35, 10}}};
  for (const Shot& sh : shots) {
    const Rebound ref = impact(false, 0, 0, sh.v, sh.w);
    ASSERT_TRUE(ref.separated);
    for (const Spot& sp : spots) {
      // the analytic plane is translation invariant: its rebound at (0, 0) is the reference
      for (const bool mid : {false, true}) {
        const Rebound r = impact(true, sp.x, sp.y, sh.v, sh.w, mid);
        ASSERT_TRUE(r.separated) << sp.what;
        const double dv = norm(r.v - ref.v) / norm(sh.v);
        const double wscale = std::max(norm(ref.w), norm(sh.v) / kR);
        const double dw = norm(r.w - ref.w) / wscale;
        std::printf("%-15s %-22s %-9s dv/|v0| %.2e  dw/|w| %.2e  contacts %d\n", sh.what, sp.what,
                    mid ? "crossing" : "touching", dv, dw, r.max_contacts);
        EXPECT_LT(dv, 0.005) << sh.what << " at " << sp.what << (mid ? " crossing" : "");
        EXPECT_LT(dw, 0.005) << sh.what << " at " << sp.what << (mid ? " crossing" : "");
        EXPECT_EQ(r.max_contacts, 1) << sh.what << " at " << sp.what << (mid ? " crossing" : "");
      }
    }
  }
}

// Rolling across 40 x 40 cells (3200 triangles, cells of 0.5 R), with a cdt
// rolling resistance: after the start-up transient (0.05 s, damped by
// e = 0.5), the normal force stays within 0.5 % of m g (the brief's
// tolerance) at every step, with one contact, and the end velocity and spin
// equal the analytic plane's.
// The same run on the analytic plane must show the same (<< 0.5 %) force
// spread, so the test would see edge bumps of the mesh of a fraction of that.
TEST(MeshContact, RollingAcrossTrianglesNoBumps) {
  Vec3 v_end[2], w_end[2];
  for (const bool mesh : {false, true}) {
    Model m = base_model(1e8, 0.5, 0.5, {0, 0, -9.81}, 2e-5);
    // constant rolling torque: the contact carries a steady friction force
    // (2/7 m a), so a tangential history lost at a triangle change would jolt it
    m.contact.rolling = "cdt";
    Interaction in = m.materials.interaction(0, 1);
    in.rolling_friction = 0.05;
    m.materials.set_all_interactions(in);
    if (mesh) {
      m.walls.push_back(Wall::from_mesh("floor", square_mesh(-0.1, -0.1, 0.5 * kR, 40), 1));
    } else {
      m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
    }
    const double mass = sphere_mass(2500, kR), mg = mass * 9.81;
    const double E_star = 1e8 / (2 * (1 - 0.09));
    const double delta0 = std::pow(mg / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);
    Simulation s(m, 1);
    // rolling along a direction that crosses cell sides, diagonals and vertices
    const Vec3 v0{0.4, 0.15, 0};
    s.add_particle(0, kR, {-0.08, -0.05, kR - delta0}, v0, {-v0.y / kR, v0.x / kR, 0});
    double fmin = 1e30, fmax = 0;
    int bad_contacts = 0;
    const int steps = 20000;  // 0.4 s, 0.17 m: ~30 cells
    for (int k = 1; k <= steps; ++k) {
      s.step();
      if (k * m.dt_s < 0.05) continue;
      const double fz = s.state().particles.f[0].z;
      fmin = std::min(fmin, fz);
      fmax = std::max(fmax, fz);
      if (s.report().wall_contacts != 1) ++bad_contacts;
    }
    std::printf("%s floor: F_n/mg in [%.6f, %.6f], steps with != 1 contact: %d, x = %.3f\n", mesh ? "mesh" : "plane",
                fmin / mg, fmax / mg, bad_contacts, s.state().particles.x[0].x);
    EXPECT_NEAR(fmin / mg, 1.0, 0.005) << (mesh ? "mesh" : "plane");
    EXPECT_NEAR(fmax / mg, 1.0, 0.005) << (mesh ? "mesh" : "plane");
    EXPECT_EQ(bad_contacts, 0);
    EXPECT_GT(s.state().particles.x[0].x, 0.05);  // it really crossed the mesh
    v_end[mesh] = s.state().particles.v[0];
    w_end[mesh] = s.state().particles.omega[0];
  }
  // same motion on mesh and plane: 1e-6 of the speed (history carried across triangles)
  EXPECT_LT(norm(v_end[1] - v_end[0]), 1e-6 * norm(v_end[0]));
  EXPECT_LT(norm(w_end[1] - w_end[0]), 1e-6 * norm(w_end[0]));
}

namespace {

// Number of wall contacts of a sphere at rest at c near mesh `mesh` (one force evaluation).
int contacts_at(std::shared_ptr<TriMesh> mesh, const Vec3& c, double r) {
  Model m = base_model(1e8, 0.5, 0.5, {0, 0, 0}, 1e-5);
  m.walls.push_back(Wall::from_mesh("mesh", std::move(mesh), 1));
  Simulation s(m, 1);
  s.add_particle(0, r, c);
  s.refresh_forces();
  return static_cast<int>(s.report().wall_contacts);
}

// V-groove: two planes through the x axis at +/-45 deg, each a strip of
// triangles (length 0.2 along x, width 0.05) sharing the axis edges, wound so
// the normals point into the groove.
std::shared_ptr<TriMesh> v_groove() {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  const double s = std::sqrt(0.5), w = 0.05, h = 0.02;
  const int n = 10;
  for (int i = 0; i <= n; ++i) {
    const double x = -0.1 + h * i;
    v.push_back({x, 0, 0});           // A_i = 3 i
    v.push_back({x, -s * w, s * w});  // B_i: side with inside normal (0, s, s)
    v.push_back({x, s * w, s * w});   // C_i: side with inside normal (0, -s, s)
  }
  for (int i = 0; i < n; ++i) {
    const int A = 3 * i, B = A + 1, C = A + 2, A1 = A + 3, B1 = A + 4, C1 = A + 5;
    t.push_back({A, B, A1});
    t.push_back({A1, B, B1});
    t.push_back({A, A1, C});
    t.push_back({A1, C1, C});
  }
  auto m = std::make_shared<TriMesh>(std::move(v), std::move(t));
  EXPECT_TRUE(m->issues().empty());
  return m;
}

// Inside corner of a box: the three faces x = 0, y = 0, z = 0 (each a square
// of side 0.05 split in 2 x 2 cells), normals into the positive octant.
std::shared_ptr<TriMesh> box_corner() {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  const double L = 0.05;
  const int n = 2;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;  // in-plane axes, u x w = +axis
    const int base = static_cast<int>(v.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Vec3 p;
        p[u] = L * i / n;
        p[w] = L * j / n;
        v.push_back(p);
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = base + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      }
  }
  return std::make_shared<TriMesh>(std::move(v), std::move(t));
}

}  // namespace

// One contact per touching patch: the V-groove gives 2, the box corner 3,
// whatever triangle edges or vertices lie under the contact points; a sphere
// resting on the floor of one patch or above the groove's ridge seen from
// outside (convex side) gets exactly 1.
TEST(MeshContact, OneContactPerPatch) {
  const double r = kR, s = std::sqrt(0.5);
  const double d = 0.9 * r;  // centre distance to each face: overlap 0.1 r
  // groove: centre on the bisector (y = 0) at distance d from both faces
  for (const double x : {0.0, 0.0033, 0.02}) {  // at a vertex row, inside a cell, at a cell side
    EXPECT_EQ(contacts_at(v_groove(), {x, 0, d / s}, r), 2) << "groove x=" << x;
  }
  // off the bisector, still touching both faces
  EXPECT_EQ(contacts_at(v_groove(), {0.0041, 0.1 * r, d / s}, r), 2);
  // touching one face only
  EXPECT_EQ(contacts_at(v_groove(), {0.0041, -0.02 * s + d * s, 0.02 * s + d * s}, r), 1);
  // box corner: equal distance d from the three faces, and off-diagonal
  EXPECT_EQ(contacts_at(box_corner(), {d, d, d}, r), 3);
  EXPECT_EQ(contacts_at(box_corner(), {d, 0.95 * r, 0.97 * r}, r), 3);
  EXPECT_EQ(contacts_at(box_corner(), {d, 0.95 * r, 0.025}, r), 2);  // along the x-y edge, clear of z = 0
  // a flat patch: a sphere centred on an interior vertex, on an edge, on a face
  for (const Vec3& c : {Vec3{0, 0, d}, Vec3{0.005, 0, d}, Vec3{0.0033, 0.0071, d}}) {
    EXPECT_EQ(contacts_at(square_mesh(-0.1, -0.1, kR, 20), c, r), 1) << c.x << " " << c.y;
  }
}

// The overlap and normal of a mesh contact are the plane's: a sphere pressed
// into the triangulated floor at a vertex, an edge and a face gets the same
// normal force as on the analytic plane (to round-off: 1e-9 relative).
TEST(MeshContact, StaticForceMatchesPlane) {
  const double r = kR, d = 0.99 * r;
  Model m = base_model(1e8, 0.5, 0.5, {0, 0, 0}, 1e-5);
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
  Simulation ref(m, 1);
  ref.add_particle(0, r, {0, 0, d});
  ref.refresh_forces();
  const Vec3 f_ref = ref.state().particles.f[0];
  ASSERT_GT(f_ref.z, 0);
  for (const Vec3& c : {Vec3{0, 0, d}, Vec3{0.005, 0, d}, Vec3{0.005, 0.005, d}, Vec3{0.0033, 0.0071, d}}) {
    Model mm = base_model(1e8, 0.5, 0.5, {0, 0, 0}, 1e-5);
    mm.walls.push_back(Wall::from_mesh("floor", square_mesh(-0.1, -0.1, kR, 20), 1));
    Simulation s(mm, 1);
    s.add_particle(0, r, c);
    s.refresh_forces();
    const Vec3 f = s.state().particles.f[0];
    EXPECT_NEAR(norm(f - f_ref) / f_ref.z, 0.0, 1e-9) << c.x << " " << c.y;
  }
}

// Periodic domain (x, y) with a floor spanning exactly one period: an analytic
// plane, and a triangulated square whose border edges are the seams with its
// periodic copies.  A sphere rolling diagonally across the seams (and near
// the corner where four copies meet) keeps one contact and F_n within 0.5 %
// of m g.  Caught: the plane counted once per periodic image of the sphere
// (2 m g within 2 R + skin of a box face), and the mesh's border edge touched
// by the image (up to 2 m g on the seam).
TEST(MeshContact, PeriodicFloorSeamsNoDoubleContact) {
  const double L = 0.1;
  for (const bool mesh : {false, true}) {
    Model m = base_model(1e8, 0.5, 0.5, {0, 0, -9.81}, 2e-5);
    m.domain.lo = {0, 0, -0.05};
    m.domain.hi = {L, L, 0.1};
    m.domain.periodic = {true, true, false};
    if (mesh) {
      m.walls.push_back(Wall::from_mesh("floor", square_mesh(0, 0, L / 10, 10), 1));
    } else {
      m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
    }
    const double mass = sphere_mass(2500, kR), mg = mass * 9.81;
    const double E_star = 1e8 / (2 * (1 - 0.09));
    const double delta0 = std::pow(mg / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);
    Simulation s(m, 1);
    // heading for the corner (0, 0) = (L, L) through the seams x = L and y = L
    const Vec3 v0{0.3, 0.3, 0};
    s.add_particle(0, kR, {0.07, 0.07, kR - delta0}, v0, {-v0.y / kR, v0.x / kR, 0});
    double fmin = 1e30, fmax = 0;
    int bad = 0;
    for (int k = 1; k <= 10000; ++k) {  // 0.2 s: 0.06 m along each axis, through the corner
      s.step();
      if (k * m.dt_s < 0.02) continue;
      const double fz = s.state().particles.f[0].z;
      fmin = std::min(fmin, fz);
      fmax = std::max(fmax, fz);
      if (s.report().wall_contacts != 1) ++bad;
    }
    std::printf("periodic %s floor: F_n/mg in [%.6f, %.6f], steps with != 1 contact: %d\n", mesh ? "mesh" : "plane",
                fmin / mg, fmax / mg, bad);
    EXPECT_NEAR(fmin / mg, 1.0, 0.005) << (mesh ? "mesh" : "plane");
    EXPECT_NEAR(fmax / mg, 1.0, 0.005) << (mesh ? "mesh" : "plane");
    EXPECT_EQ(bad, 0) << (mesh ? "mesh" : "plane");
    EXPECT_EQ(s.state().particles.size(), 1u);
  }
  // resting exactly on the seam corner, and on a seam: one contact, m g
  for (const Vec3& c : {Vec3{0, 0, 0}, Vec3{L - 1e-5, 0.05, 0}, Vec3{2e-5, 2e-5, 0}}) {
    Model m = base_model(1e8, 0.5, 0.5, {0, 0, -9.81}, 2e-5);
    m.domain.lo = {0, 0, -0.05};
    m.domain.hi = {L, L, 0.1};
    m.domain.periodic = {true, true, false};
    m.walls.push_back(Wall::from_mesh("floor", square_mesh(0, 0, L / 10, 10), 1));
    Simulation s(m, 1);
    s.add_particle(0, kR, {c.x, c.y, 0.99 * kR});
    s.refresh_forces();
    EXPECT_EQ(s.report().wall_contacts, 1) << c.x << " " << c.y;
  }
}

namespace {

// A half-cylinder trough about the x axis, radius rc, in n flat facets (each
// crease bends by 180/n degrees), from x = -len/2 to len/2, normals towards the axis.
std::shared_ptr<TriMesh> polygonal_trough(double rc, int n, double len) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int q = 0; q <= n; ++q) {
    const double a = std::numbers::pi * q / n;  // from +y round the bottom (-z) to -y
    v.push_back({-len / 2, rc * std::cos(a), -rc * std::sin(a)});
    v.push_back({len / 2, rc * std::cos(a), -rc * std::sin(a)});
  }
  for (int q = 0; q < n; ++q) {
    const int a = 2 * q, b = a + 1, c = a + 3, d = a + 2;
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  }
  auto m = std::make_shared<TriMesh>(std::move(v), std::move(t));
  EXPECT_TRUE(m->issues().empty());
  return m;
}

// A concave crease along the x axis: two strips rising at +/- half_bend from
// the horizontal (the crease bends the surface by 2 half_bend), normals up into it.
std::shared_ptr<TriMesh> crease(double half_bend) {
  const double c = std::cos(half_bend), s = std::sin(half_bend), w = 0.05, L = 0.1;
  std::vector<Vec3> v{{-L, 0, 0}, {L, 0, 0}, {-L, w * c, w * s}, {L, w * c, w * s}, {-L, -w * c, w * s}, {L, -w * c, w * s}};
  std::vector<std::array<int, 3>> t{{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1}};
  auto m = std::make_shared<TriMesh>(std::move(v), std::move(t));
  EXPECT_TRUE(m->issues().empty());
  return m;
}

int contacts_near_crease(double half_bend, double smooth_deg, double y, double overlap_ratio) {
  Model m = base_model(1e8, 0.5, 0.5, {0, 0, 0}, 1e-5);
  Wall w = Wall::from_mesh("crease", crease(half_bend), 1);
  w.smooth_angle_deg = smooth_deg;
  m.walls.push_back(std::move(w));
  Simulation s(m, 1);
  // above the +y facet at depth overlap_ratio R, y along it from the crease
  const double c = std::cos(half_bend), sn = std::sin(half_bend), d = (1 - overlap_ratio) * kR;
  s.add_particle(0, kR, {0, y * c - d * sn, y * sn + d * c});
  s.refresh_forces();
  return static_cast<int>(s.report().wall_contacts);
}

}  // namespace

// The smooth angle (dem/mesh_contact.hpp): near a concave crease of bend 10
// degrees a sphere at 5 % overlap over one facet, close enough to the crease
// that the other facet's closest point is inside its face, has one contact
// (two with the smooth angle 0, the rule before); at a bend of 40 degrees, above
// the 30-degree default, the second facet is a second contact wherever both touch.
TEST(MeshContact, SmoothAngleMergesShallowCreasesOnly) {
  const double shallow = 5 * std::numbers::pi / 180, sharp = 20 * std::numbers::pi / 180;
  // the other facet's closest point is inside its face for y < d tan(bend) (0.17 R at 10 degrees, 0.8 R at 40)
  EXPECT_EQ(contacts_near_crease(shallow, kDefaultSmoothAngleDeg, 0.05 * kR, 0.05), 1);
  EXPECT_EQ(contacts_near_crease(shallow, 0, 0.05 * kR, 0.05), 2) << "the rule before: both facets";
  EXPECT_EQ(contacts_near_crease(shallow, kDefaultSmoothAngleDeg, 0.5 * kR, 0.05), 1) << "one facet only";
  EXPECT_EQ(contacts_near_crease(sharp, kDefaultSmoothAngleDeg, 0.05 * kR, 0.05), 2) << "a sharp crease: two faces";
  EXPECT_EQ(contacts_near_crease(sharp, 50, 0.05 * kR, 0.05), 1) << "unless the smooth angle covers it";
}

// One contact per smooth patch, by its energy: an elastic (no dashpot),
// frictionless sphere released inside a triangulated trough of shallow creases
// (radius 10 R in 60 facets, a crease every 3 degrees, as a triangulated drum
// or U-trough) slides to and fro across about 20 creases a pass for four
// periods of its swing, from 31.5 degrees.  Hertz and gravity are
// conservative: the total energy (kinetic + gravitational + elastic) changes
// only by the integrator's error, which shrinks with the step.  With the
// smooth angle (default) it stays below 1 % of the swing's energy m g h and
// at half the step the largest excursion is at most 0.6 of the one at the
// full step (the normal turns by 3 degrees where two facets are equidistant, a
// kink of the potential: first order), with one contact throughout.  With the
// smooth angle 0 (every face contact counts, the rule before) a second
// contact appears and vanishes with a finite overlap at each crease: energy
// is made at the crossings, at least 5 times more than with the rule.
TEST(MeshContact, SmoothConcaveSurfaceConservesEnergy) {
  const double rc = 10 * kR;
  double worst[2][2] = {{0, 0}, {0, 0}};  // [smooth angle 0 / default][dt / dt/2]
  int contacts[2] = {0, 0};
  for (const int rule : {0, 1}) {
    for (const int half : {0, 1}) {
      const double dt = half ? 2e-5 : 4e-5;
      Model m = base_model(1e8, 1.0, 0.0, {0, 0, -9.81}, dt);
      m.contact.damping = "none";
      m.contact.tangential = "none";
      const double smooth_deg = rule ? kDefaultSmoothAngleDeg : 0.0;
      Wall w = Wall::from_mesh("trough", polygonal_trough(rc, 60, 0.1), 1);
      w.smooth_angle_deg = smooth_deg;
      m.walls.push_back(std::move(w));
      Simulation s(m, 1);
      // 31.5 degrees up the side (the middle of a facet), touching it
      const double th = 0.175 * std::numbers::pi, r0 = rc * std::cos(std::numbers::pi / 120) - kR;
      s.add_particle(0, kR, {0, r0 * std::sin(th), -r0 * std::cos(th)});
      s.refresh_forces();
      const double mass = sphere_mass(2500, kR), mgh = mass * 9.81 * r0 * (1 - std::cos(th));
      const double e0 = s.energies().total();
      double ymin = 1;
      const int steps = static_cast<int>(std::lround(2.56 / dt));  // about four periods (2 pi sqrt(r0 / g) = 0.60 s)
      for (int k = 0; k < steps; ++k) {
        s.step();
        worst[rule][half] = std::max(worst[rule][half], std::fabs(s.energies().total() - e0) / mgh);
        ymin = std::min(ymin, s.state().particles.x[0].y);
        contacts[rule] = std::max(contacts[rule], static_cast<int>(s.report().wall_contacts));
      }
      std::printf("60-facet trough, smooth angle %g deg, dt %.0e s: max |dE| / m g h = %.3e, lowest y %.4f m\n",
                  smooth_deg, dt, worst[rule][half], ymin);
      ASSERT_EQ(s.state().particles.size(), 1u);
      EXPECT_LT(ymin, -0.5 * r0 * std::sin(th)) << "it swung across the bottom to the other side";
    }
  }
  EXPECT_EQ(contacts[1], 1) << "one smooth patch, one contact";
  EXPECT_EQ(contacts[0], 2) << "the rule before counted both facets near a crease";
  EXPECT_LT(worst[1][0], 0.01);
  EXPECT_LT(worst[1][1], 0.6 * worst[1][0]) << "the energy error shrinks with the step";
  EXPECT_GT(worst[0][0], 5 * worst[1][0]) << "the test sees the rule before";
}
