#include <gtest/gtest.h>
#include "dem/simulation.hpp"
using namespace augur::dem;
TEST(Smoke, SphereBouncesOnPlane) {
  Model m;
  Material mat{"a", 1e7, 0.3, 2500};
  Interaction in; in.restitution = 0.5; in.friction = 0.3;
  m.materials.add(mat, in);
  m.domain.lo = {-0.1, -0.1, -0.1}; m.domain.hi = {0.1, 0.1, 0.2};
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  m.dt_s = 1e-6; m.gravity_m_s2 = {0, 0, 0}; m.max_radius_m = 0.005;
  Simulation s(m, 1);
  s.add_particle(0, 0.005, {0, 0, 0.0051}, {0, 0, -1});
  s.run(20000);
  const auto& P = s.state().particles;
  ASSERT_EQ(P.size(), 1u);
  EXPECT_NEAR(P.v[0].z, 0.5, 0.005) << "z=" << P.x[0].z;
}
