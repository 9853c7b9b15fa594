#include "geometry/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace augur::geometry::detail {

void MeshBuilder::tri(int a, int b, int c, const Vec3& out) {
  if (a == b || b == c || a == c) return;
  const Vec3 n = cross(v[b] - v[a], v[c] - v[a]);
  if (dot(n, out) < 0) std::swap(b, c);
  t.push_back({a, b, c});
}

void MeshBuilder::quad(int a, int b, int c, int d, const Vec3& out) {
  if (norm2(v[a] - v[c]) <= norm2(v[b] - v[d])) {
    tri(a, b, c, out);
    tri(a, c, d, out);
  } else {
    tri(a, b, d, out);
    tri(b, c, d, out);
  }
}

void MeshBuilder::fill_convex_loop(const std::vector<int>& loop, const Vec3& center, const Vec3& normal,
                                   double target_edge) {
  const std::size_t n0 = loop.size();
  if (n0 < 3) return;
  // in-plane frame for the angle parameter
  Vec3 e1 = v[loop[0]] - center;
  e1 = e1 - dot(e1, normal) * normal;
  e1 = normalized(e1);
  const Vec3 e2 = cross(normal, e1);
  auto param = [&](const Vec3& p) {
    const Vec3 d = p - center;
    double a = std::atan2(dot(d, e2), dot(d, e1)) / (2 * std::numbers::pi);
    if (a < 0) a += 1;
    return a;
  };
  // boundary polyline, for resampling the inner rings by arclength
  std::vector<Vec3> pts(n0);
  std::vector<double> cum(n0 + 1, 0);
  double rmax = 0;
  for (std::size_t k = 0; k < n0; ++k) {
    pts[k] = v[loop[k]];
    rmax = std::max(rmax, norm(pts[k] - center));
  }
  for (std::size_t k = 0; k < n0; ++k) cum[k + 1] = cum[k] + norm(pts[(k + 1) % n0] - pts[k]);
  const double perim = cum[n0];
  auto at = [&](double s) {
    s = std::fmod(s, perim);
    const std::size_t k = std::min<std::size_t>(n0 - 1, static_cast<std::size_t>(
        std::upper_bound(cum.begin(), cum.end(), s) - cum.begin() - 1));
    const double f = cum[k + 1] > cum[k] ? (s - cum[k]) / (cum[k + 1] - cum[k]) : 0;
    return pts[k] + f * (pts[(k + 1) % n0] - pts[k]);
  };
  const int rings = std::max(1, static_cast<int>(std::lround(rmax / target_edge)));
  std::vector<int> outer = loop;
  std::vector<double> uo(n0);
  for (std::size_t k = 0; k < n0; ++k) uo[k] = param(pts[k]);
  // order so the parameter ascends from its smallest value
  auto sort_loop = [](std::vector<int>& ids, std::vector<double>& u) { ascending_loop(ids, u); };
  sort_loop(outer, uo);
  for (int q = 1; q < rings; ++q) {
    const double f = 1.0 - static_cast<double>(q) / rings;
    const std::size_t nq = std::max<std::size_t>(6, static_cast<std::size_t>(std::ceil(f * perim / target_edge)));
    const std::size_t cnt = std::min(nq, outer.size());
    std::vector<int> ring(cnt);
    std::vector<double> ur(cnt);
    for (std::size_t k = 0; k < cnt; ++k) {
      const Vec3 p = center + f * (at(perim * static_cast<double>(k) / static_cast<double>(cnt)) - center);
      ring[k] = add(p);
      ur[k] = param(p);
    }
    sort_loop(ring, ur);
    zip_closed(outer, uo, ring, ur, [&](const Vec3&) { return normal; });
    outer = std::move(ring);
    uo = std::move(ur);
  }
  const int c = add(center);
  for (std::size_t k = 0; k < outer.size(); ++k) tri(outer[k], outer[(k + 1) % outer.size()], c, normal);
}

void ascending_loop(std::vector<int>& ids, std::vector<double>& u) {
  int pos = 0;
  for (std::size_t e = 0; e < u.size(); ++e) {
    double du = u[(e + 1) % u.size()] - u[e];
    if (du > 0.5) du -= 1;
    if (du < -0.5) du += 1;
    pos += du > 0 ? 1 : -1;
  }
  if (pos < 0) {
    std::reverse(ids.begin(), ids.end());
    std::reverse(u.begin(), u.end());
  }
  const std::size_t k0 = static_cast<std::size_t>(std::min_element(u.begin(), u.end()) - u.begin());
  std::rotate(ids.begin(), ids.begin() + static_cast<long>(k0), ids.end());
  std::rotate(u.begin(), u.begin() + static_cast<long>(k0), u.end());
}

void frame_from_axis(const Vec3& e3, Vec3& e1, Vec3& e2) {
  const Vec3 ref = std::fabs(e3.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  e1 = normalized(ref - dot(ref, e3) * e3);
  e2 = cross(e3, e1);
}

}  // namespace augur::geometry::detail
