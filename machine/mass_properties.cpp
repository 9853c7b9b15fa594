#include "machine/mass_properties.hpp"

#include <algorithm>
#include <utility>

namespace augur::machine {

namespace {
// Eberly's subexpressions for one coordinate of a triangle's three vertices
struct Sub {
  double f1, f2, f3, g0, g1, g2;
};
Sub sub(double w0, double w1, double w2) {
  Sub s;
  const double t0 = w0 + w1, t1 = w0 * w0, t2 = t1 + w1 * t0;
  s.f1 = t0 + w2;
  s.f2 = t2 + w2 * s.f1;
  s.f3 = w0 * t1 + w1 * t2 + w2 * s.f2;
  s.g0 = s.f2 + w0 * (s.f1 + w0);
  s.g1 = s.f2 + w1 * (s.f1 + w1);
  s.g2 = s.f2 + w2 * (s.f1 + w2);
  return s;
}
}  // namespace

MeshMassProperties mesh_mass_properties(const std::vector<Vec3>& V, const std::vector<std::array<int, 3>>& T) {
  MeshMassProperties mp;
  // closedness: every directed edge pairs with its reverse exactly once
  std::vector<std::pair<int, int>> dir, rev;
  dir.reserve(3 * T.size());
  for (const auto& t : T)
    for (int k = 0; k < 3; ++k) dir.emplace_back(t[k], t[(k + 1) % 3]);
  rev = dir;
  for (auto& e : rev) std::swap(e.first, e.second);
  std::sort(dir.begin(), dir.end());
  std::sort(rev.begin(), rev.end());
  for (std::size_t i = 0, j = 0; i < dir.size();) {
    // count of this directed edge and of its reverse
    std::size_t n = 1;
    while (i + n < dir.size() && dir[i + n] == dir[i]) ++n;
    while (j < rev.size() && rev[j] < dir[i]) ++j;
    std::size_t m = 0;
    while (j + m < rev.size() && rev[j + m] == dir[i]) ++m;
    if (n != 1 || m != 1) mp.unpaired_edges += static_cast<int>(n);
    i += n;
  }
  if (V.empty() || T.empty()) return mp;

  // integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx relative to the first vertex
  const Vec3 o = V[0];
  double in[10] = {};
  for (const auto& t : T) {
    const Vec3 a = V[static_cast<std::size_t>(t[0])] - o, b = V[static_cast<std::size_t>(t[1])] - o,
               c = V[static_cast<std::size_t>(t[2])] - o;
    const Vec3 e1 = b - a, e2 = c - a;
    const double d0 = e1.y * e2.z - e2.y * e1.z, d1 = e2.x * e1.z - e1.x * e2.z, d2 = e1.x * e2.y - e2.x * e1.y;
    const Sub x = sub(a.x, b.x, c.x), y = sub(a.y, b.y, c.y), z = sub(a.z, b.z, c.z);
    in[0] += d0 * x.f1;
    in[1] += d0 * x.f2;
    in[2] += d1 * y.f2;
    in[3] += d2 * z.f2;
    in[4] += d0 * x.f3;
    in[5] += d1 * y.f3;
    in[6] += d2 * z.f3;
    in[7] += d0 * (a.y * x.g0 + b.y * x.g1 + c.y * x.g2);
    in[8] += d1 * (a.z * y.g0 + b.z * y.g1 + c.z * y.g2);
    in[9] += d2 * (a.x * z.g0 + b.x * z.g1 + c.x * z.g2);
  }
  const double mult[10] = {1.0 / 6, 1.0 / 24, 1.0 / 24, 1.0 / 24, 1.0 / 60, 1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int k = 0; k < 10; ++k) in[k] *= mult[k];
  const double vol = in[0];
  mp.volume_m3 = vol;
  if (vol == 0) return mp;
  const Vec3 c{in[1] / vol, in[2] / vol, in[3] / vol};  // relative to o
  mp.centroid_m = o + c;
  // central second moments
  auto& S = mp.second_moment;
  S[0][0] = in[4] - vol * c.x * c.x;
  S[1][1] = in[5] - vol * c.y * c.y;
  S[2][2] = in[6] - vol * c.z * c.z;
  S[0][1] = S[1][0] = in[7] - vol * c.x * c.y;
  S[1][2] = S[2][1] = in[8] - vol * c.y * c.z;
  S[0][2] = S[2][0] = in[9] - vol * c.z * c.x;
  return mp;
}

double moment_about_axis_kg_m2(const MeshMassProperties& mp, double rho, const Vec3& p, const Vec3& axis) {
  const Vec3 d = normalized(axis);
  const double dv[3] = {d.x, d.y, d.z};
  // about the centroid: trace(S) - d.S.d; parallel-axis term: V |c - p|_perp^2
  double tr = 0, dSd = 0;
  for (int i = 0; i < 3; ++i) {
    tr += mp.second_moment[i][i];
    for (int j = 0; j < 3; ++j) dSd += dv[i] * mp.second_moment[i][j] * dv[j];
  }
  const Vec3 r = mp.centroid_m - p;
  const double perp2 = dot(r, r) - dot(r, d) * dot(r, d);
  return rho * (tr - dSd + mp.volume_m3 * perp2);
}

}  // namespace augur::machine
