// Housings: a thick-walled tube or U-trough (half-round bottom, vertical
// sides, flat cover) closed by end plates, with an inlet in the top at the
// inlet end (optionally a rectangular hopper above it) and an outlet in the
// bottom at the far end.  One closed, outward-oriented surface: inner and
// outer sheets on a shared (profile, axial) grid, rims round the openings,
// end plates filled in rings.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "geometry/mesh_builder.hpp"
#include "geometry/screw.hpp"

namespace augur::geometry {

using detail::MeshBuilder;

namespace {

constexpr double kPi = std::numbers::pi;

struct Resolved {
  double Ri, w, H, L, te;
  double in0, in1, inW, out0, out1, outW, hop;
  bool trough;
};

Resolved resolve(const HousingParams& p) {
  Resolved r{};
  r.trough = p.shape == HousingParams::Shape::trough;
  r.Ri = 0.5 * p.screw_outer_diameter_m + p.clearance_m;
  r.w = p.wall_thickness_m;
  r.H = p.trough_height_m >= 0 ? p.trough_height_m : r.Ri;
  r.L = p.length_m;
  const double D = p.screw_outer_diameter_m;
  r.te = p.target_edge_m > 0 ? p.target_edge_m : D / 32;
  r.in0 = p.inlet_start_m >= 0 ? p.inlet_start_m : 0.25 * D;
  r.in1 = r.in0 + (p.inlet_length_m > 0 ? p.inlet_length_m : D);
  r.out1 = r.L - 0.25 * D;
  r.out0 = r.out1 - (p.outlet_length_m > 0 ? p.outlet_length_m : D);
  r.inW = p.inlet_width_m > 0 ? p.inlet_width_m : 1.4 * r.Ri;
  r.outW = p.outlet_width_m > 0 ? p.outlet_width_m : 1.4 * r.Ri;
  r.hop = p.hopper_height_m;
  return r;
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument(key + ": " + what);
}

}  // namespace

void validate(const HousingParams& p) {
  auto pos = [](const char* k, double v) {
    if (!(v > 0) || !std::isfinite(v)) bad(k, "must be a positive length in metres");
  };
  pos("screw_outer_diameter_m", p.screw_outer_diameter_m);
  pos("clearance_m", p.clearance_m);
  pos("length_m", p.length_m);
  pos("wall_thickness_m", p.wall_thickness_m);
  if (!(norm(p.axis) > 0)) bad("axis", "must be a non-zero direction");
  const Vec3 e3 = normalized(p.axis);
  if (!(norm(p.up - dot(p.up, e3) * e3) > 1e-6 * norm(p.up))) bad("up", "must not be parallel to the axis");
  const Resolved r = resolve(p);
  if (r.in0 < r.w || r.in1 > r.out0 - r.w)
    bad("inlet_start_m", "the inlet must lie inside the housing, before the outlet (check inlet_length_m, length_m)");
  if (r.out0 < r.in1) bad("outlet_length_m", "the outlet overlaps the inlet: make the housing longer or the openings shorter");
  if (r.inW >= 1.9 * r.Ri) bad("inlet_width_m", "must be below the inner width (" + std::to_string(2 * r.Ri) + " m)");
  if (r.outW >= 1.9 * r.Ri) bad("outlet_width_m", "must be below the inner width (" + std::to_string(2 * r.Ri) + " m)");
  if (r.hop > 0 && !r.trough) bad("hopper_height_m", "a hopper needs the trough shape (flat cover); use shape: trough");
  if (r.hop > 0 && (r.in0 < 2 * r.w || r.in1 + r.w > r.out0 - r.w || r.inW + 2 * r.w >= 1.9 * r.Ri))
    bad("hopper_height_m", "the hopper walls do not fit round the inlet: move or narrow the inlet");
  if (r.trough && r.H < 0.2 * r.Ri) bad("trough_height_m", "must be at least a fifth of the inner radius");
  if (r.Ri / r.te > 2000 || r.L / r.te > 1e5 || (r.Ri / r.te) * (r.L / r.te) > 3e5 ||
      (r.Ri / r.te) * (r.Ri / r.te) > 2e4)  // end plates
    bad("target_edge_m", "too small for the housing size (about 1e6 triangles or more): raise it");
}

HousingParams housing_around(const ScrewParams& s, double clearance_m) {
  HousingParams h;
  const Vec3 d = normalized(s.axis);
  h.screw_outer_diameter_m = s.outer_diameter_m;
  h.clearance_m = clearance_m;
  h.length_m = s.length_m + 2 * clearance_m;
  h.axis_point_m = s.axis_point_m - clearance_m * d;
  h.axis = d;
  // any direction normal to the axis, preferring world +z as "up"
  const Vec3 z{0, 0, 1};
  h.up = std::fabs(dot(z, d)) < 0.9 ? z : Vec3{0, 1, 0};
  h.target_edge_m = s.target_edge_m;
  return h;
}

dem::TriMesh make_housing(const HousingParams& p) {
  validate(p);
  const Resolved R = resolve(p);
  const double Ri = R.Ri, w = R.w, H = R.H, te = R.te;

  // profile samples (a across, b up): point, outward miter normal; breakpoint indices
  struct Sample {
    double a, b, na, nb;
  };
  std::vector<Sample> prof;
  const double bin = std::asin(std::min(1.0, 0.5 * R.inW / Ri)), bout = std::asin(std::min(1.0, 0.5 * R.outW / Ri));
  int k_in0 = -1, k_in1 = -1, k_ho0 = -1, k_ho1 = -1, k_out0 = -1, k_out1 = -1;
  // arc from angle a0 to a1 with breakpoints (angle, tag pointer)
  auto arc = [&](double a0, double a1, std::vector<std::pair<double, int*>> br) {
    br.push_back({a1, nullptr});
    std::sort(br.begin(), br.end());
    double cur = a0;
    for (const auto& [ab, tag] : br) {
      const int n = std::max(1, static_cast<int>(std::ceil((ab - cur) * Ri / te)));
      for (int q = 0; q < n; ++q) {
        const double a = cur + (ab - cur) * q / n;
        prof.push_back({Ri * std::cos(a), Ri * std::sin(a), std::cos(a), std::sin(a)});
      }
      cur = ab;
      if (tag) *tag = static_cast<int>(prof.size());
    }
  };
  auto line = [&](double a0, double b0, double a1, double b1, double na, double nb, double na0, double nb0,
                  std::vector<std::pair<double, int*>> br) {  // breakpoints by fraction
    br.push_back({1.0, nullptr});
    std::sort(br.begin(), br.end());
    const double len = std::hypot(a1 - a0, b1 - b0);
    double cur = 0;
    bool first = true;
    for (const auto& [fb, tag] : br) {
      const int n = std::max(1, static_cast<int>(std::ceil((fb - cur) * len / te)));
      for (int q = 0; q < n; ++q) {
        const double f = cur + (fb - cur) * q / n;
        if (first) prof.push_back({a0, b0, na0, nb0});
        else prof.push_back({a0 + f * (a1 - a0), b0 + f * (b1 - b0), na, nb});
        first = false;
      }
      cur = fb;
      if (tag) *tag = static_cast<int>(prof.size());
    }
  };
  if (!R.trough) {
    // tube: angle 0 .. 2 pi; inlet round pi/2 (top), outlet round 3 pi/2 (bottom)
    arc(0, 2 * kPi, {{0.5 * kPi - bin, &k_in0}, {0.5 * kPi + bin, &k_in1}, {1.5 * kPi - bout, &k_out0},
                     {1.5 * kPi + bout, &k_out1}});
  } else {
    const double s2 = std::sqrt(0.5);
    arc(kPi, 2 * kPi, {{1.5 * kPi - bout, &k_out0}, {1.5 * kPi + bout, &k_out1}});
    line(Ri, 0, Ri, H, 1, 0, 1, 0, {});
    // cover, from +Ri to -Ri: fractions of the 2 Ri span
    auto fr = [&](double a) { return (Ri - a) / (2 * Ri); };
    std::vector<std::pair<double, int*>> br = {{fr(0.5 * R.inW), &k_in0}, {fr(-0.5 * R.inW), &k_in1}};
    if (R.hop > 0) {
      br.push_back({fr(0.5 * R.inW + w), &k_ho0});
      br.push_back({fr(-0.5 * R.inW - w), &k_ho1});
    }
    line(Ri, H, -Ri, H, 0, 1, s2, s2, br);
    line(-Ri, H, -Ri, 0, -1, 0, -s2, s2, {});
  }
  // the tags hold the index of the sample where the breakpoint begins the next piece
  const int K = static_cast<int>(prof.size());
  auto idx = [&](int k) { return k % K; };
  if (k_ho0 < 0) {
    k_ho0 = k_in0;
    k_ho1 = k_in1;
  }

  // axial columns with breakpoints
  std::vector<double> xb = {0, R.L, R.in0, R.in1, R.out0, R.out1};
  if (R.hop > 0) {
    xb.push_back(R.in0 - w);
    xb.push_back(R.in1 + w);
  }
  std::sort(xb.begin(), xb.end());
  std::vector<double> xs;
  for (std::size_t i = 0; i + 1 < xb.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((xb[i + 1] - xb[i]) / te)));
    for (int q = 0; q < n; ++q) xs.push_back(xb[i] + (xb[i + 1] - xb[i]) * q / n);
  }
  xs.push_back(R.L);
  auto col = [&](double x) {
    return static_cast<int>(std::min_element(xs.begin(), xs.end(), [&](double u, double v) {
                              return std::fabs(u - x) < std::fabs(v - x);
                            }) - xs.begin());
  };
  const int J = static_cast<int>(xs.size());
  const int j_in0 = col(R.in0), j_in1 = col(R.in1), j_out0 = col(R.out0), j_out1 = col(R.out1);
  const int j_ho0 = R.hop > 0 ? col(R.in0 - w) : j_in0, j_ho1 = R.hop > 0 ? col(R.in1 + w) : j_in1;

  MeshBuilder mb;
  // inner sheet [k][j], outer sheet [k][j + 1] with extra columns at -w and L + w
  std::vector<std::vector<int>> in(static_cast<std::size_t>(K)), out(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k) {
    const Sample& s = prof[k];
    for (int j = 0; j < J; ++j) in[k].push_back(mb.add({s.a, s.b, xs[j]}));
    // offset: along the normal, with the corner miter reaching (+-w, +w)
    double da = w * s.na, db = w * s.nb;
    if (std::fabs(std::fabs(s.na) - std::fabs(s.nb)) < 1e-12 && std::fabs(s.na) > 0.5) {
      da = w * (s.na > 0 ? 1 : -1);
      db = w * (s.nb > 0 ? 1 : -1);
    }
    out[k].push_back(mb.add({s.a + da, s.b + db, -w}));
    for (int j = 0; j < J; ++j) out[k].push_back(mb.add({s.a + da, s.b + db, xs[j]}));
    out[k].push_back(mb.add({s.a + da, s.b + db, R.L + w}));
  }
  const double bc = R.trough ? 0.5 * (H - Ri) : 0;  // profile centre height
  auto to_axis = [&](const Vec3& q) { return Vec3{-q.x, bc - q.y, 0}; };
  auto from_axis = [&](const Vec3& q) { return Vec3{q.x, q.y - bc, 0}; };
  auto in_rect = [](int k, int j, int k0, int k1, int j0, int j1) { return k >= k0 && k < k1 && j >= j0 && j < j1; };
  for (int k = 0; k < K; ++k)
    for (int j = 0; j + 1 < J; ++j) {
      if (in_rect(k, j, k_in0, k_in1, j_in0, j_in1) || in_rect(k, j, k_out0, k_out1, j_out0, j_out1)) continue;
      const int a = in[k][j], b = in[idx(k + 1)][j], c = in[idx(k + 1)][j + 1], d = in[k][j + 1];
      const Vec3 m = 0.25 * (mb.v[a] + mb.v[b] + mb.v[c] + mb.v[d]);
      mb.quad(a, b, c, d, to_axis(m));
    }
  for (int k = 0; k < K; ++k)
    for (int j = 0; j + 1 < J + 2; ++j) {
      const int jj = j - 1;  // inner column index of this outer column
      if (in_rect(k, jj, k_ho0, k_ho1, j_ho0, j_ho1) || in_rect(k, jj, k_out0, k_out1, j_out0, j_out1)) continue;
      const int a = out[k][j], b = out[idx(k + 1)][j], c = out[idx(k + 1)][j + 1], d = out[k][j + 1];
      const Vec3 m = 0.25 * (mb.v[a] + mb.v[b] + mb.v[c] + mb.v[d]);
      mb.quad(a, b, c, d, from_axis(m));
    }
  // rectangle boundary loop in (k, j) index space
  auto rect_loop = [&](int k0, int k1, int j0, int j1) {
    std::vector<std::pair<int, int>> L;
    for (int k = k0; k < k1; ++k) L.push_back({k, j0});
    for (int j = j0; j < j1; ++j) L.push_back({k1, j});
    for (int k = k1; k > k0; --k) L.push_back({k, j1});
    for (int j = j1; j > j0; --j) L.push_back({k0, j});
    return L;
  };
  // rims: inner hole edge to the matching outer hole edge
  auto rims = [&](int k0, int k1, int j0, int j1) {
    const auto L = rect_loop(k0, k1, j0, j1);
    Vec3 c;
    for (const auto& [k, j] : L) c += mb.v[in[idx(k)][j]] + mb.v[out[idx(k)][j + 1]];
    c = (0.5 / static_cast<double>(L.size())) * c;
    for (std::size_t e = 0; e < L.size(); ++e) {
      const auto [k, j] = L[e];
      const auto [k2, j2] = L[(e + 1) % L.size()];
      const int a = in[idx(k)][j], b = in[idx(k2)][j2], cc = out[idx(k2)][j2 + 1], d = out[idx(k)][j + 1];
      const Vec3 m = 0.25 * (mb.v[a] + mb.v[b] + mb.v[cc] + mb.v[d]);
      mb.quad(a, b, cc, d, c - m);
    }
  };
  rims(k_out0, k_out1, j_out0, j_out1);
  if (R.hop > 0) {
    // hopper: inner walls up from the inner hole, outer walls up from the outer hole, a top rim
    const double btop = H + w + R.hop;
    auto wall = [&](const std::vector<int>& base, bool inner) {
      std::vector<int> row = base;
      const double b0 = mb.v[base[0]].y;
      const int nq = std::max(1, static_cast<int>(std::ceil((btop - b0) / te)));
      Vec3 c;
      for (int id : base) c += mb.v[id];
      c = (1.0 / static_cast<double>(base.size())) * c;
      for (int q = 1; q <= nq; ++q) {
        std::vector<int> nxt;
        for (int id : base) nxt.push_back(mb.add({mb.v[id].x, b0 + (btop - b0) * q / nq, mb.v[id].z}));
        for (std::size_t e = 0; e < base.size(); ++e) {
          const std::size_t f = (e + 1) % base.size();
          const Vec3 m = 0.5 * (mb.v[row[e]] + mb.v[nxt[f]]);
          Vec3 dir{c.x - m.x, 0, c.z - m.z};
          if (!inner) dir = -dir;
          mb.quad(row[e], row[f], nxt[f], nxt[e], dir);
        }
        row = std::move(nxt);
      }
      return row;
    };
    std::vector<int> ib, ob;
    for (const auto& [k, j] : rect_loop(k_in0, k_in1, j_in0, j_in1)) ib.push_back(in[idx(k)][j]);
    for (const auto& [k, j] : rect_loop(k_ho0, k_ho1, j_ho0, j_ho1)) ob.push_back(out[idx(k)][j + 1]);
    std::vector<int> it = wall(ib, true), ot = wall(ob, false);
    // top rim between the two rectangles: angle about the hopper centre, in the (a, x) plane
    Vec3 c;
    for (int id : it) c += mb.v[id];
    c = (1.0 / static_cast<double>(it.size())) * c;
    auto params = [&](std::vector<int>& ids) {
      std::vector<double> u;
      for (int id : ids) {
        double a = std::atan2(mb.v[id].z - c.z, mb.v[id].x - c.x) / (2 * kPi);
        u.push_back(a < 0 ? a + 1 : a);
      }
      detail::ascending_loop(ids, u);
      return u;
    };
    const std::vector<double> ui = params(it), uo = params(ot);
    mb.zip_closed(it, ui, ot, uo, [](const Vec3&) { return Vec3{0, 1, 0}; });
  } else {
    rims(k_in0, k_in1, j_in0, j_in1);
  }
  // end plates: inner faces at x = 0 and L, outer faces at -w and L + w
  auto plate = [&](const std::vector<std::vector<int>>& sheet, int j, double x, double nx) {
    std::vector<int> loop;
    Vec3 c;
    for (int k = 0; k < K; ++k) {
      loop.push_back(sheet[k][j]);
      c += mb.v[sheet[k][j]];
    }
    c = (1.0 / K) * c;
    c.z = x;
    mb.fill_convex_loop(loop, c, {0, 0, nx}, te);
  };
  plate(in, 0, 0, 1);
  plate(in, J - 1, R.L, -1);
  plate(out, 0, -w, -1);
  plate(out, J + 1, R.L + w, 1);

  // local (a, b, x) -> world
  const Vec3 e3 = normalized(p.axis);
  const Vec3 up = normalized(p.up - dot(p.up, e3) * e3);
  const Vec3 side = cross(up, e3);
  for (Vec3& q : mb.v) q = p.axis_point_m + q.x * side + q.y * up + q.z * e3;
  return mb.finish();
}

}  // namespace augur::geometry
