#include "geometry/inspect.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>

#include "geometry/mesh_builder.hpp"

namespace augur::geometry {

namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Vector3d E(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 V(const Eigen::Vector3d& e) { return {e[0], e[1], e[2]}; }

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(static_cast<std::size_t>(n)) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

// weighted median of (value, weight) pairs
double weighted_median(std::vector<std::pair<double, double>> vw) {
  if (vw.empty()) return 0;
  std::sort(vw.begin(), vw.end());
  double tot = 0;
  for (const auto& x : vw) tot += x.second;
  double acc = 0;
  for (const auto& x : vw) {
    acc += x.second;
    if (acc >= 0.5 * tot) return x.first;
  }
  return vw.back().first;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double dist_to_axis(const Vec3& x, const Vec3& p, const Vec3& d) { return norm(cross(x - p, d)); }

// Gauss-Newton fit of a cylinder (axis point p, unit direction d, radius R) to points
double fit_cylinder(const std::vector<Vec3>& pts, Vec3& p, Vec3& d, double& R) {
  const std::size_t n = pts.size();
  if (n < 6) return INFINITY;
  auto residuals = [&](const Eigen::Matrix<double, 5, 1>& q, const Vec3& p0, const Vec3& d0, const Vec3& u1,
                       const Vec3& u2, Eigen::VectorXd& res) {
    const Vec3 dd = normalized(d0 + q[0] * u1 + q[1] * u2);
    const Vec3 pp = p0 + q[2] * u1 + q[3] * u2;
    for (std::size_t i = 0; i < n; ++i) res[static_cast<long>(i)] = dist_to_axis(pts[i], pp, dd) - q[4];
  };
  double rms = INFINITY;
  for (int it = 0; it < 30; ++it) {
    Vec3 u1, u2;
    detail::frame_from_axis(d, u1, u2);
    Eigen::Matrix<double, 5, 1> q0;
    q0 << 0, 0, 0, 0, R;
    Eigen::VectorXd r0(static_cast<long>(n)), r1(static_cast<long>(n));
    residuals(q0, p, d, u1, u2, r0);
    Eigen::MatrixXd J(static_cast<long>(n), 5);
    const double scale[5] = {1e-6, 1e-6, 1e-6 * R, 1e-6 * R, 1e-6 * R};
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> q = q0;
      q[k] += scale[k];
      residuals(q, p, d, u1, u2, r1);
      J.col(k) = (r1 - r0) / scale[k];
    }
    const Eigen::Matrix<double, 5, 1> step = (J.transpose() * J).ldlt().solve(-J.transpose() * r0);
    if (!step.allFinite()) break;
    d = normalized(d + step[0] * u1 + step[1] * u2);
    p = p + step[2] * u1 + step[3] * u2;
    R = R + step[4];
    residuals(Eigen::Matrix<double, 5, 1>{0, 0, 0, 0, R}, p, d, u1, u2, r0);
    rms = std::sqrt(r0.squaredNorm() / static_cast<double>(n));
    if (step.head<2>().norm() < 1e-12 && step.segment<3>(2).norm() < 1e-12 * R) break;
  }
  return rms;
}

// Best-fitting helical motion (Pottmann & Randrup 1998, "Rotational and helical
// surface approximation for reverse engineering"): the velocity field
// v(x) = a x x + abar of a helical motion is tangent to a helical surface, so
// minimise sum_i w_i (n_i . v(x_i))^2 over |a| = 1.  Cylinders, helicoids and
// surfaces of revolution all fit; caps and radial end faces do not, and are
// down-weighted by iterative reweighting.  Returns the axis point, direction.
bool helical_fit(const dem::TriMesh& m, const Vec3& origin, double size, Vec3& p_out, Vec3& d_out) {
  const std::size_t nt = m.num_triangles();
  std::vector<Eigen::Matrix<double, 6, 1>> rows(nt);
  std::vector<double> area(nt), w(nt, 1.0);
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3 a = m.vertex(static_cast<int>(t), 0), b = m.vertex(static_cast<int>(t), 1),
               c = m.vertex(static_cast<int>(t), 2);
    const Vec3 nn = cross(b - a, c - a);
    const double l = norm(nn);
    area[t] = 0.5 * l;
    if (!(l > 0)) continue;
    const Vec3 n = (1 / l) * nn;
    const Vec3 x = (1.0 / (3 * size)) * (a + b + c - 3.0 * origin);
    const Vec3 xn = cross(x, n);
    rows[t] << xn.x, xn.y, xn.z, n.x, n.y, n.z;
  }
  Eigen::Vector3d av, abar;
  for (int it = 0; it < 4; ++it) {
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    for (std::size_t t = 0; t < nt; ++t) M += area[t] * w[t] * rows[t] * rows[t].transpose();
    const Eigen::Matrix3d A = M.topLeftCorner<3, 3>(), B = M.topRightCorner<3, 3>(), C = M.bottomRightCorner<3, 3>();
    const Eigen::Matrix3d Ci = C.completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::Matrix3d S = A - B * Ci * B.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (S + S.transpose()));
    av = es.eigenvectors().col(0);
    abar = -Ci * B.transpose() * av;
    if (!av.allFinite() || !abar.allFinite()) return false;
    // reweight: residuals far above the typical one (caps, radial end faces) count less
    std::vector<double> res(nt);
    Eigen::Matrix<double, 6, 1> u;
    u.head<3>() = av;  // not the comma initialiser: GCC 12 reports a false -Warray-bounds in its AVX loads
    u.tail<3>() = abar;
    std::vector<double> sorted;
    for (std::size_t t = 0; t < nt; ++t) {
      res[t] = std::fabs(rows[t].dot(u));
      if (area[t] > 0) sorted.push_back(res[t]);
    }
    if (sorted.empty()) return false;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double s = std::max(3 * sorted[sorted.size() / 2], 1e-9);
    for (std::size_t t = 0; t < nt; ++t) w[t] = 1 / (1 + (res[t] / s) * (res[t] / s));
  }
  const Vec3 d = normalized(V(av));
  const Vec3 ab = V(abar);
  // abar = -a x p + c a  ->  the part of p normal to a is a x abar (scaled coordinates)
  p_out = origin + size * cross(d, ab);
  d_out = d;
  return std::isfinite(p_out.x) && std::isfinite(p_out.y) && std::isfinite(p_out.z);
}

struct AxisFit {
  Vec3 p, d;
  double R = 0, rms = INFINITY, envelope = 0, coverage = 0;
};

// Refines an axis guess: cylinder fit to the outermost vertices, the band
// narrowing from 30 % to 0.5 % of the radius, then the round-envelope score.
AxisFit refine_axis(const dem::TriMesh& m, Vec3 p, Vec3 d) {
  const auto& vs = m.vertices();
  AxisFit f;
  for (const double band : {0.3, 0.1, 0.03, 0.01, 0.005}) {
    double rmax = 0;
    for (const auto& x : vs) rmax = std::max(rmax, dist_to_axis(x, p, d));
    std::vector<Vec3> outer;
    for (const auto& x : vs)
      if (dist_to_axis(x, p, d) > (1 - band) * rmax) outer.push_back(x);
    if (outer.size() > 20000) {  // thin out evenly: the fit needs a few thousand points
      std::vector<Vec3> thin;
      const std::size_t step = outer.size() / 20000 + 1;
      for (std::size_t i = 0; i < outer.size(); i += step) thin.push_back(outer[i]);
      outer.swap(thin);
    }
    double R = (1 - 0.5 * band) * rmax;
    Vec3 pp = p, dd = d;
    const double rms = fit_cylinder(outer, pp, dd, R);
    if (!std::isfinite(rms) || !(R > 0)) break;
    p = pp;
    d = dd;
    f.R = R;
    f.rms = rms;
  }
  f.p = p;
  f.d = d;
  // outermost radius per angular sector over vertices and edge midpoints
  Vec3 e1, e2;
  detail::frame_from_axis(d, e1, e2);
  constexpr int kSectors = 72;
  std::array<double, kSectors> smax{};
  std::array<int, kSectors> near_r{};
  auto sample = [&](const Vec3& x) {
    const Vec3 q = x - p;
    const double a = std::atan2(dot(q, e2), dot(q, e1));
    int s = static_cast<int>(std::floor((a + kPi) / (2 * kPi) * kSectors));
    s = std::clamp(s, 0, kSectors - 1);
    const double r = norm(cross(q, d));
    smax[s] = std::max(smax[s], r);
    if (std::fabs(r - f.R) < 0.02 * f.R) ++near_r[s];
  };
  for (const auto& x : vs) sample(x);
  for (std::size_t t = 0; t < m.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      sample(0.5 * (m.vertex(static_cast<int>(t), k) + m.vertex(static_cast<int>(t), (k + 1) % 3)));
  const double mx = *std::max_element(smax.begin(), smax.end());
  const double mn = *std::min_element(smax.begin(), smax.end());
  f.envelope = mx > 0 ? mn / mx : 0;
  f.coverage = static_cast<double>(std::count_if(near_r.begin(), near_r.end(), [](int c) { return c > 0; })) / kSectors;
  return f;
}

// axis-aligned ray x(t) = o + t d against all triangles: sorted hit parameters
std::vector<double> ray_hits(const dem::TriMesh& m, const Vec3& o, const Vec3& d, double tol) {
  std::vector<double> ts;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3 a = m.vertex(static_cast<int>(t), 0), b = m.vertex(static_cast<int>(t), 1),
               c = m.vertex(static_cast<int>(t), 2);
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 pv = cross(d, e2);
    const double det = dot(e1, pv);
    if (std::fabs(det) < 1e-300) continue;
    const double inv = 1 / det;
    const Vec3 tv = o - a;
    const double u = dot(tv, pv) * inv;
    if (u < 0 || u > 1) continue;
    const Vec3 qv = cross(tv, e1);
    const double w = dot(d, qv) * inv;
    if (w < 0 || u + w > 1) continue;
    ts.push_back(dot(e2, qv) * inv);
  }
  std::sort(ts.begin(), ts.end());
  std::vector<double> out;
  for (double x : ts)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

void analyse_screw(const dem::TriMesh& m, const Axis& ax, ScrewReport& s) {
  const auto& vs = m.vertices();
  const Vec3 d = normalized(ax.direction), p = ax.point_m;
  Vec3 e1, e2;
  detail::frame_from_axis(d, e1, e2);
  const std::size_t nv = vs.size();
  std::vector<double> z(nv), r(nv), th(nv);
  double zmin = INFINITY, zmax = -INFINITY, rmax = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3 q = vs[i] - p;
    z[i] = dot(q, d);
    const double x = dot(q, e1), y = dot(q, e2);
    r[i] = std::hypot(x, y);
    th[i] = std::atan2(y, x);
    zmin = std::min(zmin, z[i]);
    zmax = std::max(zmax, z[i]);
    rmax = std::max(rmax, r[i]);
  }
  s.length_m = zmax - zmin;
  s.outer_diameter_m = 2 * rmax;
  const double L = s.length_m;

  // shaft: the largest radially facing surface well inside the flight tips
  std::vector<std::pair<double, double>> radial;  // (vertex radius, area)
  std::vector<std::pair<double, double>> leads;   // (dz / dtheta, weight)
  std::vector<double> lead_z;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const auto& tr = m.triangles()[t];
    const Vec3 a = vs[tr[0]], b = vs[tr[1]], c = vs[tr[2]];
    const Vec3 nn = cross(b - a, c - a);
    const double area2 = norm(nn);
    if (!(area2 > 0)) continue;
    const Vec3 n = (1 / area2) * nn;
    const Vec3 cen = (1.0 / 3) * (a + b + c);
    Vec3 er = cen - p;
    er = er - dot(er, d) * d;
    const double rc = norm(er);
    if (!(rc > 0)) continue;
    er = (1 / rc) * er;
    const double nr = dot(n, er), nz = dot(n, d);
    const double rv = std::max({r[tr[0]], r[tr[1]], r[tr[2]]});
    if (std::fabs(nr) > 0.95 && rv < 0.9 * rmax) {
      for (int k = 0; k < 3; ++k) radial.push_back({r[tr[k]], area2 / 6});
    }
    // helicoidal flight faces: normal across the radius, not a plane normal to the axis
    const double dzt = std::max({std::fabs(z[tr[0]] - z[tr[1]]), std::fabs(z[tr[1]] - z[tr[2]]),
                                 std::fabs(z[tr[0]] - z[tr[2]])});
    if (std::fabs(nr) < 0.3 && std::fabs(nz) > 0.3 && dzt > 1e-6 * L) {
      for (int k = 0; k < 3; ++k) {
        const int i = tr[k], j = tr[(k + 1) % 3];
        double dth = th[j] - th[i];
        if (dth > kPi) dth -= 2 * kPi;
        if (dth < -kPi) dth += 2 * kPi;
        const double rm = 0.5 * (r[i] + r[j]);
        if (std::fabs(dth) < 1e-4 || std::fabs(r[j] - r[i]) > 0.3 * rm * std::fabs(dth)) continue;
        leads.push_back({(z[j] - z[i]) / dth, rm * std::fabs(dth)});
        lead_z.push_back(0.5 * (z[i] + z[j]) - zmin);
      }
    }
  }
  if (!radial.empty()) {
    // area histogram over radius; the shaft is the fullest bin and its neighbours
    const int nb = 200;
    std::vector<double> hist(nb, 0);
    for (const auto& [rv, w] : radial) hist[std::clamp(static_cast<int>(rv / rmax * nb), 0, nb - 1)] += w;
    const int peak = static_cast<int>(std::max_element(hist.begin(), hist.end()) - hist.begin());
    std::vector<std::pair<double, double>> sel;
    for (const auto& [rv, w] : radial)
      if (std::abs(std::clamp(static_cast<int>(rv / rmax * nb), 0, nb - 1) - peak) <= 2) sel.push_back({rv, w});
    s.shaft_diameter_m = 2 * weighted_median(sel);
  }
  if (leads.size() < 8) {
    s.why_not = "no helical flight faces found (not a screw, or the axis is wrong)";
    return;
  }
  const double c = weighted_median(leads);
  if (!(std::fabs(c) > 1e-9 * L)) {
    s.why_not = "the flight faces are not helical about this axis";
    return;
  }
  s.is_screw = true;
  s.hand = c > 0 ? Hand::right : Hand::left;
  s.pitch_m = 2 * kPi * std::fabs(c);
  // pitch along the length: ten slices; slices with little flight face (the run-out at the
  // ends) are left out
  s.pitch_min_m = INFINITY;
  s.pitch_max_m = 0;
  std::vector<double> slice_w(10, 0), slice_p(10, 0);
  for (int b = 0; b < 10; ++b) {
    std::vector<std::pair<double, double>> sl;
    for (std::size_t i = 0; i < leads.size(); ++i)
      if (lead_z[i] >= b * L / 10 && lead_z[i] < (b + 1) * L / 10 && leads[i].first * c > 0) {
        sl.push_back(leads[i]);
        slice_w[b] += leads[i].second;
      }
    if (sl.size() >= 8) slice_p[b] = 2 * kPi * std::fabs(weighted_median(sl));
  }
  const double wmax = *std::max_element(slice_w.begin(), slice_w.end());
  for (int b = 0; b < 10; ++b) {
    if (slice_w[b] < 0.5 * wmax || !(slice_p[b] > 0)) continue;
    s.pitch_min_m = std::min(s.pitch_min_m, slice_p[b]);
    s.pitch_max_m = std::max(s.pitch_max_m, slice_p[b]);
  }
  if (!(s.pitch_max_m > 0)) s.pitch_min_m = s.pitch_max_m = s.pitch_m;
  s.variable_pitch = (s.pitch_max_m - s.pitch_min_m) > 0.03 * s.pitch_m;
  auto local_pitch = [&](double zz) {
    if (!s.variable_pitch) return s.pitch_m;
    std::vector<std::pair<double, double>> sl;
    for (std::size_t i = 0; i < leads.size(); ++i)
      if (std::fabs(lead_z[i] - zz) < 0.05 * L + 0.5 * s.pitch_m && leads[i].first * c > 0) sl.push_back(leads[i]);
    return sl.size() < 8 ? s.pitch_m : 2 * kPi * std::fabs(weighted_median(sl));
  };

  // starts and thickness: axial rays halfway between shaft and tip
  const double rmid = 0.5 * (0.5 * s.shaft_diameter_m + rmax);
  std::vector<double> nstarts, thick;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * kPi * (k + 0.3183098861837907) / 16;  // off any regular vertex column
    const Vec3 o = p + rmid * (std::cos(a) * e1 + std::sin(a) * e2) + (zmin - 0.01 * L) * d;
    const std::vector<double> hits = ray_hits(m, o, d, 1e-7 * L);
    std::vector<double> mids;
    for (std::size_t h = 0; h + 1 < hits.size(); h += 2) {
      thick.push_back(hits[h + 1] - hits[h]);
      mids.push_back(0.5 * (hits[h] + hits[h + 1]));
    }
    for (std::size_t h = 0; h + 1 < mids.size(); ++h) {
      const double gap = mids[h + 1] - mids[h];
      if (gap > 0) nstarts.push_back(local_pitch(0.5 * (mids[h] + mids[h + 1]) - 0.01 * L) / gap);
    }
  }
  s.flight_thickness_m = median(thick);
  s.starts = nstarts.empty() ? 1 : std::max(1, static_cast<int>(std::lround(median(nstarts))));
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o + "\"";
}
std::string jnum(double x) {
  if (!std::isfinite(x)) return "null";
  return fmt("%.9g", x);
}
std::string jvec(const Vec3& v) {
  std::string o = "[";
  o += jnum(v.x);
  o += ", ";
  o += jnum(v.y);
  o += ", ";
  o += jnum(v.z);
  o += "]";
  return o;
}

}  // namespace

MeshReport inspect(const dem::TriMesh& m, const InspectOptions& opt) {
  MeshReport rep;
  rep.source = "mesh";
  rep.triangles = m.num_triangles();
  rep.vertices = m.vertices().size();
  rep.particle_diameter_m = opt.particle_diameter_m;
  for (const auto& is : m.issues()) {
    if (is.what.rfind("degenerate", 0) == 0) ++rep.degenerate;
    else if (is.what.rfind("inconsistent", 0) == 0) ++rep.inconsistent_normals;
    else {
      rep.warnings.push_back(is.what + ": the mesh cannot be used; re-export it from the CAD tool");
      rep.unusable = true;
    }
  }
  if (rep.triangles == 0 || m.vertices().empty() || m.num_edges() <= 0) return rep;
  rep.lo_m = m.bounds_lo();
  rep.hi_m = m.bounds_hi();
  rep.edge_min_m = m.min_edge_length();
  rep.edge_mean_m = m.mean_edge_length();
  rep.edge_max_m = m.max_edge_length();
  rep.open_edges = m.num_open_edges();
  for (int e = 0; e < m.num_edges(); ++e) {
    const auto [b, en] = m.edge_triangles(e);
    if (en - b > 2) ++rep.nonmanifold_edges;
  }
  // duplicates, bodies, volume
  const auto& tris = m.triangles();
  std::vector<std::array<int, 3>> sorted(tris.size());
  UnionFind uf(static_cast<int>(m.vertices().size()));
  double vol6 = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    auto s = tris[t];
    uf.unite(s[0], s[1]);
    uf.unite(s[1], s[2]);
    vol6 += dot(m.vertex(static_cast<int>(t), 0) - rep.lo_m,
                cross(m.vertex(static_cast<int>(t), 1) - rep.lo_m, m.vertex(static_cast<int>(t), 2) - rep.lo_m));
    std::sort(s.begin(), s.end());
    sorted[t] = s;
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t t = 1; t < sorted.size(); ++t)
    if (sorted[t] == sorted[t - 1]) ++rep.duplicate;
  std::vector<char> used(m.vertices().size(), 0), root(m.vertices().size(), 0);
  for (const auto& tr : tris)
    for (int k = 0; k < 3; ++k) used[tr[k]] = 1;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v] && !root[uf.find(static_cast<int>(v))]) {
      root[uf.find(static_cast<int>(v))] = 1;
      ++rep.bodies;
    }
  rep.volume_m3 = vol6 / 6;
  const bool closed = rep.open_edges == 0 && rep.nonmanifold_edges == 0;
  rep.inward_normals = closed && rep.inconsistent_normals == 0 && rep.volume_m3 < 0;

  const double diag = norm(rep.hi_m - rep.lo_m);
  const double dp = opt.particle_diameter_m;
  if (dp > 0) {
    for (std::size_t t = 0; t < tris.size(); ++t) {
      double emax = 0;
      for (int k = 0; k < 3; ++k)
        emax = std::max(emax, norm(m.vertex(static_cast<int>(t), k) - m.vertex(static_cast<int>(t), (k + 1) % 3)));
      if (emax < 0.1 * dp) ++rep.small_triangles;
      if (emax > 10 * dp) ++rep.large_triangles;
    }
    rep.size_mismatch = diag < 3 * dp || diag > 1e4 * dp;
  }

  // warnings, each with its fix
  if (rep.open_edges > 0)
    rep.warnings.push_back(std::to_string(rep.open_edges) +
                           " open edges: the surface is not watertight; close the holes in the CAD tool or "
                           "re-export as a closed solid");
  if (rep.nonmanifold_edges > 0)
    rep.warnings.push_back(std::to_string(rep.nonmanifold_edges) +
                           " edges shared by more than two triangles: merge or separate the touching bodies");
  if (rep.inconsistent_normals > 0)
    rep.warnings.push_back(std::to_string(rep.inconsistent_normals) +
                           " triangles wound against their neighbours: recompute normals in the CAD tool "
                           "(Meshmixer: Analysis > Inspector, MeshLab: Re-Orient all faces coherently)");
  if (rep.inward_normals)
    rep.warnings.push_back("normals point inward (negative enclosed volume): as a wall this is a container, its "
                           "particles inside and everything outside solid; for a solid body, flip all normals in the CAD tool");
  if (rep.degenerate > 0)
    rep.warnings.push_back(std::to_string(rep.degenerate) +
                           " degenerate triangles (zero area): remove them (MeshLab: Remove Zero Area Faces)");
  if (rep.duplicate > 0)
    rep.warnings.push_back(std::to_string(rep.duplicate) + " duplicate triangles: remove duplicated faces");
  if (rep.bodies > 1)
    rep.warnings.push_back(std::to_string(rep.bodies) +
                           " separate bodies: check that this is intended (one wall moves them all together)");
  if (dp > 0 && rep.small_triangles > static_cast<int>(tris.size() / 100))
    rep.warnings.push_back(std::to_string(rep.small_triangles) +
                           " triangles smaller than a tenth of the particle diameter: coarsen the mesh "
                           "(a larger tessellation tolerance) to save time and memory");
  if (dp > 0 && rep.large_triangles > 0)
    rep.warnings.push_back(std::to_string(rep.large_triangles) +
                           " triangles longer than 10 particle diameters: refine curved surfaces, or confirm "
                           "they are flat");
  if (rep.size_mismatch)
    rep.warnings.push_back("the mesh is " + fmt("%.3g", diag) + " m across, " + fmt("%.3g", diag / dp) +
                           " particle diameters: far too " + (diag < 3 * dp ? "small" : "large") +
                           "; check the unit scale (--unit mm|m|in or a factor)");

  // rotation axis
  if (opt.axis) {
    rep.axis.found = rep.axis.given = true;
    rep.axis.axis = *opt.axis;
    rep.axis.axis.direction = normalized(opt.axis->direction);
  } else if (opt.find_axis) {
    // area-weighted second moment of the surface: principal directions as first guesses
    double A = 0;
    Vec3 c;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const Vec3 a = m.vertex(static_cast<int>(t), 0), b = m.vertex(static_cast<int>(t), 1),
                 cc = m.vertex(static_cast<int>(t), 2);
      const double ar = 0.5 * norm(cross(b - a, cc - a));
      A += ar;
      c += (ar / 3) * (a + b + cc);
    }
    c = (1 / A) * c;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const Eigen::Vector3d a = E(m.vertex(static_cast<int>(t), 0) - c), b = E(m.vertex(static_cast<int>(t), 1) - c),
                            cc = E(m.vertex(static_cast<int>(t), 2) - c);
      const double ar = 0.5 * (b - a).cross(cc - a).norm();
      const Eigen::Vector3d s = a + b + cc;
      C += ar / 12 * (a * a.transpose() + b * b.transpose() + cc * cc.transpose() + s * s.transpose());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    // candidates: the best-fitting helical motion, then the principal directions
    std::vector<std::pair<Vec3, Vec3>> cand;
    Vec3 hp, hd;
    if (helical_fit(m, c, std::max(diag, 1e-300), hp, hd)) cand.push_back({hp, hd});
    for (int k = 0; k < 3; ++k) cand.push_back({c, normalized(V(es.eigenvectors().col(k)))});
    AxisFit best;
    double best_score = -INFINITY;
    for (std::size_t k = 0; k < cand.size(); ++k) {
      const AxisFit f = refine_axis(m, cand[k].first, cand[k].second);
      const double rel = f.R > 0 ? f.rms / f.R : INFINITY;
      const double score = f.envelope + 0.5 * f.coverage - 10 * std::min(rel, 1.0);
      if (score > best_score) {
        best_score = score;
        best = f;
      }
    }
    rep.axis.fit_rms_rel = best.R > 0 ? best.rms / best.R : INFINITY;
    rep.axis.envelope_ratio = best.envelope;
    const bool round = best.envelope >= 0.9 || (best.coverage >= 0.5 && rep.axis.fit_rms_rel < 0.01);
    if (!round || !std::isfinite(rep.axis.fit_rms_rel)) {
      rep.axis.why_not = "no plausible rotation axis: the outline is not round about any principal direction "
                         "(outermost radius varies by " +
                         fmt("%.0f", 100 * (1 - best.envelope)) +
                         " % around the best candidate); give the axis with --axis-point and --axis-dir, "
                         "or use --no-axis for a fixed wall";
    } else {
      rep.axis.found = true;
      Vec3 d = best.d;
      // a deterministic sign: largest component positive
      const int big = std::fabs(d.x) >= std::fabs(d.y) && std::fabs(d.x) >= std::fabs(d.z) ? 0
                      : std::fabs(d.y) >= std::fabs(d.z)                                  ? 1
                                                                                          : 2;
      if (d[big] < 0) d = -d;
      double zmin = INFINITY;
      for (const auto& x : m.vertices()) zmin = std::min(zmin, dot(x - best.p, d));
      const Vec3 p0 = best.p + zmin * d;
      rep.axis.axis = {p0, d};
    }
  }
  if (rep.axis.found) analyse_screw(m, rep.axis.axis, rep.screw);
  return rep;
}

std::string report_text(const MeshReport& r) {
  std::string o;
  auto line = [&](const std::string& s) { o += s + "\n"; };
  line(r.source + ":");
  line("  triangles        " + std::to_string(r.triangles) + " (" + std::to_string(r.vertices) + " vertices)");
  line("  bounds (m)       [" + fmt("%.6g", r.lo_m.x) + ", " + fmt("%.6g", r.lo_m.y) + ", " + fmt("%.6g", r.lo_m.z) +
       "] .. [" + fmt("%.6g", r.hi_m.x) + ", " + fmt("%.6g", r.hi_m.y) + ", " + fmt("%.6g", r.hi_m.z) + "]");
  line("  edges (m)        min " + fmt("%.3g", r.edge_min_m) + ", mean " + fmt("%.3g", r.edge_mean_m) + ", max " +
       fmt("%.3g", r.edge_max_m));
  const bool watertight = r.open_edges == 0 && r.nonmanifold_edges == 0;
  line(std::string("  watertight       ") + (watertight ? "yes" : "no") + " (" + std::to_string(r.open_edges) +
       " open, " + std::to_string(r.nonmanifold_edges) + " non-manifold edges)");
  line("  normals          " + std::string(r.inconsistent_normals ? "inconsistent" : r.inward_normals ? "inward" : "consistent") +
       (watertight ? ", enclosed volume " + fmt("%.4g", r.volume_m3) + " m^3" : ""));
  // what a wall made of it treats as solid (dem/trimesh.hpp TriMesh::closed)
  const bool sided = watertight && r.inconsistent_normals == 0 && r.degenerate == 0;
  line(std::string("  as a wall        ") +
       (!sided ? "two-sided sheet (not closed): particles touch either face"
               : r.inward_normals ? "a container: particles inside, all outside it solid"
                                  : "a solid: particles outside it, a centre inside is lost"));
  line("  degenerate       " + std::to_string(r.degenerate) + ", duplicate " + std::to_string(r.duplicate));
  line("  bodies           " + std::to_string(r.bodies));
  if (r.particle_diameter_m > 0)
    line("  vs particles     d = " + fmt("%.4g", r.particle_diameter_m) + " m: " + std::to_string(r.small_triangles) +
         " triangles < d/10, " + std::to_string(r.large_triangles) + " > 10 d");
  if (r.axis.found) {
    const auto& a = r.axis.axis;
    line(std::string("  rotation axis    ") + (r.axis.given ? "(given) " : "") + "point [" + fmt("%.6g", a.point_m.x) + ", " +
         fmt("%.6g", a.point_m.y) + ", " + fmt("%.6g", a.point_m.z) + "] m, direction [" + fmt("%.6f", a.direction.x) +
         ", " + fmt("%.6f", a.direction.y) + ", " + fmt("%.6f", a.direction.z) + "]");
    if (!r.axis.given)
      line("                   cylinder fit RMS " + fmt("%.2g", 100 * r.axis.fit_rms_rel) + " % of the radius; roundness " +
           fmt("%.3f", r.axis.envelope_ratio) + "  -- confirm before a run");
  } else if (!r.axis.why_not.empty()) {
    line("  rotation axis    none -- " + r.axis.why_not);
  }
  const auto& s = r.screw;
  if (s.is_screw) {
    line("  screw            outer diameter " + fmt("%.5g", s.outer_diameter_m) + " m, shaft diameter " +
         fmt("%.5g", s.shaft_diameter_m) + " m");
    line("                   pitch " + fmt("%.5g", s.pitch_m) + " m" +
         (s.variable_pitch ? " (variable: " + fmt("%.4g", s.pitch_min_m) + " .. " + fmt("%.4g", s.pitch_max_m) + " m)" : "") +
         ", length " + fmt("%.5g", s.length_m) + " m");
    line("                   " + std::to_string(s.starts) + " start(s), " + (s.hand == Hand::right ? "right" : "left") +
         "-handed, flight thickness " + fmt("%.3g", s.flight_thickness_m) + " m (axial, mid-flight)");
  } else if (r.axis.found) {
    line("  screw            no: " + s.why_not + "; outer diameter " + fmt("%.5g", s.outer_diameter_m) + " m, length " +
         fmt("%.5g", s.length_m) + " m");
  }
  for (const auto& w : r.warnings) line("  warning: " + w);
  return o;
}

std::string report_json(const MeshReport& r) {
  std::string o = "{\n";
  auto kv = [&](const std::string& k, const std::string& v, bool last = false) {
    o += "  " + json_str(k) + ": " + v + (last ? "\n" : ",\n");
  };
  kv("source", json_str(r.source));
  kv("triangles", std::to_string(r.triangles));
  kv("vertices", std::to_string(r.vertices));
  kv("bounds_lo_m", jvec(r.lo_m));
  kv("bounds_hi_m", jvec(r.hi_m));
  kv("edge_length_m", "{\"min\": " + jnum(r.edge_min_m) + ", \"mean\": " + jnum(r.edge_mean_m) + ", \"max\": " +
                          jnum(r.edge_max_m) + "}");
  kv("watertight", r.open_edges == 0 && r.nonmanifold_edges == 0 ? "true" : "false");
  kv("open_edges", std::to_string(r.open_edges));
  kv("nonmanifold_edges", std::to_string(r.nonmanifold_edges));
  kv("inconsistent_normals", std::to_string(r.inconsistent_normals));
  kv("inward_normals", r.inward_normals ? "true" : "false");
  kv("degenerate_triangles", std::to_string(r.degenerate));
  kv("duplicate_triangles", std::to_string(r.duplicate));
  kv("bodies", std::to_string(r.bodies));
  kv("volume_m3", jnum(r.volume_m3));
  if (r.particle_diameter_m > 0) {
    kv("particle_diameter_m", jnum(r.particle_diameter_m));
    kv("small_triangles", std::to_string(r.small_triangles));
    kv("large_triangles", std::to_string(r.large_triangles));
    kv("size_mismatch", r.size_mismatch ? "true" : "false");
  }
  if (r.axis.found)
    kv("axis", "{\"point_m\": " + jvec(r.axis.axis.point_m) + ", \"direction\": " + jvec(r.axis.axis.direction) +
                   ", \"given\": " + (r.axis.given ? "true" : "false") + ", \"fit_rms_rel\": " + jnum(r.axis.fit_rms_rel) +
                   ", \"roundness\": " + jnum(r.axis.envelope_ratio) + "}");
  else
    kv("axis", r.axis.why_not.empty() ? "null" : "{\"error\": " + json_str(r.axis.why_not) + "}");
  const auto& s = r.screw;
  if (s.is_screw)
    kv("screw", "{\"outer_diameter_m\": " + jnum(s.outer_diameter_m) + ", \"shaft_diameter_m\": " +
                    jnum(s.shaft_diameter_m) + ", \"pitch_m\": " + jnum(s.pitch_m) + ", \"pitch_min_m\": " +
                    jnum(s.pitch_min_m) + ", \"pitch_max_m\": " + jnum(s.pitch_max_m) + ", \"variable_pitch\": " +
                    (s.variable_pitch ? "true" : "false") + ", \"length_m\": " + jnum(s.length_m) + ", \"starts\": " +
                    std::to_string(s.starts) + ", \"hand\": " + (s.hand == Hand::right ? "\"right\"" : "\"left\"") +
                    ", \"flight_thickness_m\": " + jnum(s.flight_thickness_m) + "}");
  else
    kv("screw", "null");
  std::string w = "[";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) w += (i ? ", " : "") + json_str(r.warnings[i]);
  kv("warnings", w + "]", true);
  return o + "}\n";
}

std::optional<std::string> mesh_domain_mismatch(const dem::TriMesh& mesh, const Vec3& domain_lo_m, const Vec3& domain_hi_m) {
  const Vec3 m = mesh.bounds_hi() - mesh.bounds_lo(), d = domain_hi_m - domain_lo_m;
  const double mesh_m = std::max({m.x, m.y, m.z}), domain_m = std::max({d.x, d.y, d.z});
  if (!(mesh_m > kMaxMeshToDomain * domain_m)) return std::nullopt;
  return "the mesh is " + fmt("%.3g", mesh_m) + " m across, " + fmt("%.0f", mesh_m / domain_m) +
         " times the domain (" + fmt("%.3g", domain_m) + " m): far larger than the domain";
}

}  // namespace augur::geometry
