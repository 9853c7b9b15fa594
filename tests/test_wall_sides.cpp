// Walls have a side (issue 10 item 5).
//
//  * A closed mesh's side: the sign of a point's offset from the nearest surface
//    point along that feature's pseudo-normal, at faces, edges and vertices, for
//    a cube with outward and with inward normals and for a hollow cube (a cavity:
//    not convex), against the analytic inside test at random points; an open
//    mesh has no solid.
//  * A particle whose centre is on a wall's solid side (behind a plane, beyond a
//    drum's or within a shaft's surface, in a tube's wall, inside a closed mesh at
//    a face, an edge or a vertex) is removed and counted as lost through that wall, never pushed
//    through; on the particles' side the same wall pushes it back as before.
//  * A sphere fired at a thin closed plate hard enough to pass its centre into it
//    is lost; with the plate's unsigned distance it used to come out on the far side.
//  * A fill around a closed mesh places nothing inside its solid.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "dem/simulation.hpp"

using namespace augur;
using namespace augur::dem;

namespace {

constexpr double kR = 0.002;  // particle radius (m)
constexpr double kH = 0.01;   // half side of the cubes (m)

// Axis-aligned box [lo, hi] as 12 triangles, normals outward (or inward),
// appended to v and t; vertex k is corner (k & 1, k & 2, k & 4).
void add_box(const Vec3& lo, const Vec3& hi, bool inward, std::vector<Vec3>& v, std::vector<std::array<int, 3>>& t) {
  const int b = static_cast<int>(v.size());
  for (int k = 0; k < 8; ++k) v.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& f : faces) t.push_back(inward ? std::array<int, 3>{b + f[0], b + f[2], b + f[1]}
                                                 : std::array<int, 3>{b + f[0], b + f[1], b + f[2]});
}

std::shared_ptr<TriMesh> cube(bool inward) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  add_box({-kH, -kH, -kH}, {kH, kH, kH}, inward, v, t);
  return std::make_shared<TriMesh>(std::move(v), std::move(t));
}

// a cube with a cubic cavity of half side kH / 2: outer faces out, inner faces into the cavity
std::shared_ptr<TriMesh> hollow_cube() {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  add_box({-kH, -kH, -kH}, {kH, kH, kH}, false, v, t);
  add_box({-kH / 2, -kH / 2, -kH / 2}, {kH / 2, kH / 2, kH / 2}, true, v, t);
  return std::make_shared<TriMesh>(std::move(v), std::move(t));
}

double max_abs(const Vec3& p) { return std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}); }

// the nearest point of the whole mesh to p, by brute force
struct Nearest {
  int t = -1;
  ClosestPoint cp;
};
Nearest nearest(const TriMesh& m, const Vec3& p) {
  Nearest n;
  for (int t = 0; t < static_cast<int>(m.num_triangles()); ++t) {
    const ClosestPoint c = closest_point_on_triangle(p, m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2));
    if (n.t < 0 || c.dist2 < n.cp.dist2) n = {t, c};
  }
  return n;
}

}  // namespace

TEST(WallSides, ClosedMeshSideAtFaceEdgeVertex) {
  const auto out = cube(false), in = cube(true), hollow = hollow_cube();
  ASSERT_TRUE(out->closed() && in->closed() && hollow->closed());
  EXPECT_NEAR(out->enclosed_volume_m3(), 8 * kH * kH * kH, 1e-12 * kH * kH * kH);
  EXPECT_NEAR(in->enclosed_volume_m3(), -8 * kH * kH * kH, 1e-12 * kH * kH * kH);
  EXPECT_NEAR(hollow->enclosed_volume_m3(), 7 * kH * kH * kH, 1e-12 * kH * kH * kH);

  // named points at 0.3 R from a face, an edge and a vertex, on either side
  const double a = 0.3 * kR, e = a / std::sqrt(2.0), c = a / std::sqrt(3.0);
  struct Probe {
    const char* where;
    Vec3 p;
    Feature nearest;  // the nearest feature of the cube
    bool in_solid;    // of the cube with outward normals
  };
  const Probe probes[] = {
      {"face, outside", {0.2 * kH, 0.1 * kH, kH + a}, Feature::face, false},
      {"face, inside", {0.2 * kH, 0.1 * kH, kH - a}, Feature::face, true},
      {"edge, outside", {kH + e, 0.3 * kH, kH + e}, Feature::edge, false},
      {"vertex, outside", {kH + c, kH + c, kH + c}, Feature::vertex, false},
      {"near an edge, inside", {kH - e, 0.3 * kH, kH - 2 * e}, Feature::face, true},
  };
  for (const Probe& q : probes) {
    const Nearest n = nearest(*out, q.p);
    EXPECT_EQ(n.cp.feature, q.nearest) << q.where;
    EXPECT_EQ(out->in_solid(q.p), q.in_solid) << q.where;
    EXPECT_EQ(in->in_solid(q.p), !q.in_solid) << q.where << " (inward normals: a container)";
    EXPECT_EQ(out->side(n.t, n.cp, q.p) < 0, q.in_solid) << q.where;
  }

  // random points against the analytic inside test; the side() of the nearest
  // feature is checked at faces, edges and vertices, of either sign
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-2 * kH, 2 * kH);
  struct Case {
    const char* name;
    const TriMesh* mesh;
    bool (*solid)(const Vec3&);
  };
  const Case cases[] = {
      {"cube, outward", out.get(), [](const Vec3& p) { return max_abs(p) < kH; }},
      {"cube, inward", in.get(), [](const Vec3& p) { return !(max_abs(p) < kH); }},
      {"hollow cube", hollow.get(), [](const Vec3& p) { return max_abs(p) < kH && max_abs(p) > kH / 2; }},
  };
  for (const Case& k : cases) {
    int count[3][2] = {};  // [feature][solid]
    for (int s = 0; s < 4000; ++s) {
      const Vec3 p{u(gen), u(gen), u(gen)};
      const bool solid = k.solid(p);
      const Nearest n = nearest(*k.mesh, p);
      ASSERT_EQ(k.mesh->side(n.t, n.cp, p) < 0, solid) << k.name << " at " << p.x << ", " << p.y << ", " << p.z;
      ASSERT_EQ(k.mesh->in_solid(p), solid) << k.name << " at " << p.x << ", " << p.y << ", " << p.z;
      ++count[static_cast<int>(n.cp.feature)][solid ? 1 : 0];
    }
    // a cube's inside points are nearest a face: edges and vertices are seen from outside only
    for (int f = 0; f < 3; ++f)
      for (int sd = 0; sd < 2; ++sd) {
        const bool inside_cube = k.mesh == out.get() ? sd == 1 : k.mesh == in.get() ? sd == 0 : false;
        if (f == 0 || !inside_cube) {
          EXPECT_GT(count[f][sd], 0) << k.name << ": no point nearest a " << (f == 0 ? "face" : f == 1 ? "edge" : "vertex")
                                     << (sd ? " in the solid" : " on the particles' side");
        }
      }
  }

  // an open mesh (the cube without its top) has no solid
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  add_box({-kH, -kH, -kH}, {kH, kH, kH}, false, v, t);
  t.erase(t.begin() + 2, t.begin() + 4);  // the two triangles of z = +kH
  const TriMesh open(std::move(v), std::move(t));
  EXPECT_FALSE(open.closed());
  EXPECT_FALSE(open.in_solid({0, 0, 0}));
}

namespace {

Model one_wall_model(Wall w, double youngs_modulus_Pa = 1e7) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.5;
  m.materials.add(Material{"grain", youngs_modulus_Pa, 0.3, 2500}, in);
  m.materials.set_all_interactions(in);
  m.gravity_m_s2 = {0, 0, 0};
  m.dt_s = 1e-6;
  m.max_radius_m = kR;
  m.domain.lo = {-0.2, -0.2, -0.2};
  m.domain.hi = {0.2, 0.2, 0.2};
  w.material = 0;
  m.walls.push_back(std::move(w));
  return m;
}

struct Outcome {
  bool lost = false;
  Vec3 force_on_particle;  // the wall's force on it at the first step, if kept
};

// one particle at rest at x beside wall w, stepped once
Outcome place_and_step(const Wall& w, const Vec3& x) {
  Simulation sim(one_wall_model(w), 1);
  sim.add_particle(0, kR, x);
  sim.step();
  const State& s = sim.state();
  Outcome o;
  o.lost = s.particles.size() == 0;
  if (o.lost) {
    EXPECT_EQ(s.ledger.crossed, 1);
    EXPECT_EQ(s.ledger.lost, 1);
    const double m = 2500 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
    EXPECT_NEAR(s.ledger.crossed_kg[0], m, 1e-12 * m);
    EXPECT_NEAR(s.ledger.lost_kg, m, 1e-12 * m);
  } else {
    EXPECT_EQ(s.ledger.crossed, 0);
    o.force_on_particle = -1.0 * sim.report().wall_loads[0].force_N;
  }
  return o;
}

}  // namespace

TEST(WallSides, ACentreOnTheSolidSideIsLostNotPushedThrough) {
  const double rc = 0.05;  // cylinder radius
  const Wall plane = Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0);
  const Wall drum = Wall::cylinder("drum", {0, 0, 0}, {0, 0, 1}, rc, true, 0);
  const Wall shaft = Wall::cylinder("shaft", {0, 0, 0}, {0, 0, 1}, rc, false, 0);
  const Wall box = Wall::from_mesh("box", cube(false), 0);
  const Wall container = Wall::from_mesh("container", cube(true), 0);
  Wall tube = Wall::cylinder("tube", {0, 0, 0}, {0, 0, 1}, rc, true, 0);  // its wall [rc -+ R] x [0, 0.05] m
  tube.thickness = 2 * kR;
  tube.extent_lo = 0;
  tube.extent_hi = 0.05;
  const double lost = 0.3 * kR, kept = 0.7 * kR;  // depth beyond the surface / gap on the particles' side
  const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);
  struct Row {
    const char* what;
    const Wall* wall;
    Vec3 x;
    bool lost;
    Vec3 push;  // kept: the direction the wall pushes the particle
  };
  const Row rows[] = {
      {"plane, behind", &plane, {0.01, 0, -lost}, true, {}},
      {"plane, in front", &plane, {0.01, 0, kept}, false, {0, 0, 1}},
      {"drum, outside its radius", &drum, {rc + lost, 0, 0}, true, {}},
      {"drum, inside", &drum, {rc - kept, 0, 0}, false, {-1, 0, 0}},
      {"shaft, within its radius", &shaft, {0, rc - lost, 0}, true, {}},
      {"shaft, outside", &shaft, {0, rc + kept, 0}, false, {0, 1, 0}},
      {"closed mesh, face: inside", &box, {0.1 * kH, 0, kH - lost}, true, {}},
      {"closed mesh, face: outside", &box, {0.1 * kH, 0, kH + kept}, false, {0, 0, 1}},
      {"closed mesh, edge: outside", &box, {kH + kept / s2, 0.2 * kH, kH + kept / s2}, false, {1 / s2, 0, 1 / s2}},
      {"closed mesh, vertex: outside", &box, {kH + kept / s3, kH + kept / s3, kH + kept / s3}, false, {1 / s3, 1 / s3, 1 / s3}},
      {"container, face: outside it", &container, {0.1 * kH, 0, kH + lost}, true, {}},
      {"container, edge: outside it", &container, {kH + lost / s2, 0.2 * kH, kH + lost / s2}, true, {}},
      {"container, vertex: outside it", &container, {kH + lost / s3, kH + lost / s3, kH + lost / s3}, true, {}},
      {"container, face: inside it", &container, {0.1 * kH, 0, kH - kept}, false, {0, 0, -1}},
      {"tube, in its wall", &tube, {rc + 0.5 * kR, 0, 0.02}, true, {}},
      {"tube, in its wall below the rim", &tube, {0, rc - 0.5 * kR, 0.05 - lost}, true, {}},
      {"tube, inside", &tube, {rc - kR - kept, 0, 0.02}, false, {-1, 0, 0}},
      {"tube, outside", &tube, {0, -(rc + kR + kept), 0.02}, false, {0, -1, 0}},
      {"tube, on its rim", &tube, {rc, 0, 0.05 + kept}, false, {0, 0, 1}},
      {"tube, off its rim's outer edge", &tube, {rc + kR + kept / s2, 0, 0.05 + kept / s2}, false, {1 / s2, 0, 1 / s2}},
      {"tube, off its lower rim's inner edge", &tube, {rc - kR - kept / s2, 0, -kept / s2}, false, {-1 / s2, 0, -1 / s2}},
  };
  for (const Row& r : rows) {
    const Outcome o = place_and_step(*r.wall, r.x);
    EXPECT_EQ(o.lost, r.lost) << r.what;
    if (!r.lost) {
      const double f = norm(o.force_on_particle);
      EXPECT_GT(f, 0) << r.what;
      EXPECT_GT(dot(o.force_on_particle, r.push), (1 - 1e-9) * f) << r.what << ": pushed the wrong way";
    }
  }

  // an open mesh is a sheet: a centre just below it is pushed down, as from its other face
  std::vector<Vec3> v{{-kH, -kH, 0}, {kH, -kH, 0}, {kH, kH, 0}, {-kH, kH, 0}};
  const Wall sheet = Wall::from_mesh("sheet", std::make_shared<TriMesh>(v, std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}), 0);
  const Outcome o = place_and_step(sheet, {0.1 * kH, 0, -kept});
  EXPECT_FALSE(o.lost);
  EXPECT_LT(o.force_on_particle.z, 0);
}

// A sphere fired at a closed plate 0.2 R thick, so soft that its centre reaches
// the plate: lost when its centre enters, never out on the far side.  (With the
// unsigned distance the plate's far face became the nearer one past the mid-plane
// and pushed the sphere through.)
TEST(WallSides, ASphereDrivenIntoAThinClosedPlateIsLostNotPassedThrough) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  const double half = 0.1 * kR;
  add_box({-kH, -kH, -half}, {kH, kH, half}, false, v, t);
  const Model m = one_wall_model(Wall::from_mesh("plate", std::make_shared<TriMesh>(std::move(v), std::move(t)), 0), 1e5);
  Simulation sim(m, 1);
  sim.add_particle(0, kR, {0, 0, half + 1.01 * kR}, {0, 0, -20});
  double lowest = INFINITY;
  for (int k = 0; k < 4000 && sim.state().particles.size() == 1; ++k) {
    sim.step();
    if (sim.state().particles.size() == 1) lowest = std::min(lowest, sim.state().particles.x[0].z);
  }
  ASSERT_EQ(sim.state().particles.size(), 0u) << "the sphere stayed (lowest centre " << lowest << " m)";
  EXPECT_EQ(sim.state().ledger.crossed, 1);
  EXPECT_GT(lowest, -half) << "the centre came out below the plate";
}

// A fill around a closed cube: particles fill the space about it and none is
// placed in its solid (before, only spheres touching its surface were refused).
TEST(WallSides, AFillPlacesNothingInAClosedMeshsSolid) {
  Model m = one_wall_model(Wall::from_mesh("box", cube(false), 0));
  Simulation sim(m, 3);
  Fill f;
  f.name = "around";
  f.material = 0;
  f.region = Region::box({-2 * kH, -2 * kH, -2 * kH}, {2 * kH, 2 * kH, 2 * kH});
  f.size.diameter_m = 0.5 * kR;
  f.count = 2000;
  f.pattern = Fill::Pattern::random;
  sim.fill(f);
  const Particles& P = sim.state().particles;
  ASSERT_EQ(P.size(), 2000u);
  int inside = 0;
  for (std::size_t i = 0; i < P.size(); ++i) inside += max_abs(P.x[i]) < kH ? 1 : 0;
  EXPECT_EQ(inside, 0);
}

// After a step in which a particle crossed, the state is whole, as after any
// step: lists valid, so the elastic energy the series records (and a coupled
// wall's next move) sees the remaining contacts.  Two overlapping spheres on a
// floor and a third behind it, far away: after one step the pair's elastic
// energy equals that of the same pair stepped without the third.
TEST(WallSides, AfterACrossingTheStateIsWholeForTheNextStep) {
  const Wall floor = Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0);
  auto pair_only = [&](bool with_crossing) {
    Simulation sim(one_wall_model(floor), 1);
    sim.add_particle(0, kR, {0, 0, 2 * kR});
    sim.add_particle(0, kR, {1.9 * kR, 0, 2 * kR});
    if (with_crossing) sim.add_particle(0, kR, {0.1, 0, -0.3 * kR});
    sim.step();
    EXPECT_EQ(sim.state().particles.size(), 2u);
    EXPECT_TRUE(sim.state().lists_valid) << (with_crossing ? "with" : "without") << " the crossing";
    return sim.energies().elastic_J;
  };
  const double without = pair_only(false), with = pair_only(true);
  ASSERT_GT(without, 0);
  EXPECT_NEAR(with, without, 1e-12 * without);
}
