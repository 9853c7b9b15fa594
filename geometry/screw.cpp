#include "geometry/screw.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "geometry/mesh_builder.hpp"

namespace augur::geometry {

using detail::MeshBuilder;
constexpr double kTwoPi = 2 * std::numbers::pi;

double ScrewParams::pitch_at(double z) const {
  if (pitch_schedule.empty()) return pitch_m;
  const auto& s = pitch_schedule;
  if (z <= s.front().z_m) return s.front().pitch_m;
  if (z >= s.back().z_m) return s.back().pitch_m;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
    if (z <= s[k + 1].z_m) {
      const double f = (z - s[k].z_m) / (s[k + 1].z_m - s[k].z_m);
      return s[k].pitch_m + f * (s[k + 1].pitch_m - s[k].pitch_m);
    }
  return s.back().pitch_m;
}

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument(key + ": " + what);
}

double effective_edge(const ScrewParams& p) {
  return p.target_edge_m > 0 ? p.target_edge_m : p.outer_diameter_m / 32.0;
}
double inlet_margin(const ScrewParams& p) {
  return p.flight_margin_m >= 0 ? p.flight_margin_m : 0.5 * p.flight_thickness_m;
}

}  // namespace

void validate(const ScrewParams& p) {
  auto pos = [](const char* k, double v) {
    if (!(v > 0) || !std::isfinite(v)) bad(k, "must be a positive length in metres (got " + std::to_string(v) + ")");
  };
  pos("outer_diameter_m", p.outer_diameter_m);
  pos("shaft_diameter_m", p.shaft_diameter_m);
  pos("flight_thickness_m", p.flight_thickness_m);
  pos("length_m", p.length_m);
  if (p.shaft_diameter_m >= p.outer_diameter_m)
    bad("shaft_diameter_m", "must be smaller than outer_diameter_m");
  if (p.starts < 1 || p.starts > 3) bad("starts", "must be 1, 2 or 3");
  if (!(norm(p.axis) > 0)) bad("axis", "must be a non-zero direction");
  double pmin = p.pitch_m;
  if (p.pitch_schedule.empty()) {
    pos("pitch_m", p.pitch_m);
  } else {
    pmin = INFINITY;
    for (std::size_t k = 0; k < p.pitch_schedule.size(); ++k) {
      pos("pitch_schedule", p.pitch_schedule[k].pitch_m);
      if (k > 0 && !(p.pitch_schedule[k].z_m > p.pitch_schedule[k - 1].z_m))
        bad("pitch_schedule", "knot positions must ascend");
      pmin = std::min(pmin, p.pitch_schedule[k].pitch_m);
    }
  }
  if (p.flight_thickness_m > 0.8 * pmin / p.starts)
    bad("flight_thickness_m", "must be below 0.8 * pitch / starts so neighbouring flights do not touch");
  if (p.flight_cutout_m < 0) bad("flight_cutout_m", "must be >= 0");
  const double flight_len = p.length_m - inlet_margin(p) - std::max(p.flight_cutout_m, inlet_margin(p));
  if (flight_len < p.flight_thickness_m + 0.05 * pmin)
    bad("length_m", "too short for a flight after the margins and the cut-out (flight_cutout_m)");
  const double e = effective_edge(p);
  // quads: columns around x (shaft rows along the length + both faces of every flight turn)
  const double around = std::numbers::pi * p.outer_diameter_m / e;
  const double turns = p.length_m / pmin * p.starts;
  const double quads = around * (p.length_m / e + 2 * turns * 0.5 * (p.outer_diameter_m - p.shaft_diameter_m) / e);
  if (p.outer_diameter_m / e > 2000 || p.length_m / e > 1e5 || quads > 2e5)
    bad("target_edge_m", "too small for the screw size (more than 2000 edges around, or about 1e6 triangles): raise it");
}

dem::TriMesh make_screw(const ScrewParams& p) {
  validate(p);
  const double R = 0.5 * p.outer_diameter_m, rs = 0.5 * p.shaft_diameter_m;
  const double L = p.length_m, tf = p.flight_thickness_m;
  const double te = effective_edge(p);
  const int n = p.starts;
  const double z0 = inlet_margin(p);
  const double z_end = L - std::max(p.flight_cutout_m, z0);  // top of the flight at its last sample

  // helix of start 0: lower face z = H(phi), phi from 0; phi(z) = 2 pi int dz / p(z)
  const int nz = 4096;
  std::vector<double> zt(nz + 1), ph(nz + 1);
  for (int i = 0; i <= nz; ++i) zt[i] = z0 + (L - z0) * i / nz;
  ph[0] = 0;
  for (int i = 0; i < nz; ++i)
    ph[i + 1] = ph[i] + kTwoPi * (zt[i + 1] - zt[i]) * 0.5 * (1 / p.pitch_at(zt[i]) + 1 / p.pitch_at(zt[i + 1]));
  auto H = [&](double phi) {
    if (p.pitch_schedule.empty()) return z0 + p.pitch_m * phi / kTwoPi;
    const auto it = std::upper_bound(ph.begin(), ph.end(), phi);
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - ph.begin()), 1, nz) - 1;
    return zt[k] + (zt[k + 1] - zt[k]) * (phi - ph[k]) / (ph[k + 1] - ph[k]);
  };
  auto Phi = [&](double z) {
    if (p.pitch_schedule.empty()) return kTwoPi * (z - z0) / p.pitch_m;
    const auto it = std::upper_bound(zt.begin(), zt.end(), z);
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - zt.begin()), 1, nz) - 1;
    return ph[k] + (ph[k + 1] - ph[k]) * (z - zt[k]) / (zt[k + 1] - zt[k]);
  };

  // angular columns: uniform, a multiple of the starts so every flight begins on one
  int M = std::max(24, static_cast<int>(std::ceil(kTwoPi * R / te)));
  M = (M + n - 1) / n * n;
  const double dth = kTwoPi / M;
  // last flight sample: snapped down to the column grid
  const int S = std::max(1, static_cast<int>(std::floor(Phi(z_end - tf) / dth + 1e-9)));
  const int nr = std::max(1, static_cast<int>(std::ceil((R - rs) / te)));
  const int nt = std::max(1, static_cast<int>(std::ceil(tf / te)));

  MeshBuilder mb;
  struct Band {
    int k, s;
    double zlo, zhi;
    int ilo = 0, ihi = 0;  // indices into the column's vertex list
  };
  struct Column {
    std::vector<int> ids;
    std::vector<double> z;
    std::vector<Band> bands;
  };
  std::vector<Column> col(static_cast<std::size_t>(M));
  // root vertex ids of each flight sample: lo, (intermediate at the ends), hi
  std::vector<std::vector<std::vector<int>>> root(static_cast<std::size_t>(n),
                                                  std::vector<std::vector<int>>(static_cast<std::size_t>(S + 1)));
  for (int k = 0; k < n; ++k)
    for (int s = 0; s <= S; ++s) {
      const int c = (k * M / n + s) % M;
      const double zl = H(s * dth);
      col[c].bands.push_back({k, s, zl, zl + tf});
    }
  for (int c = 0; c < M; ++c) {
    Column& C = col[c];
    const double th = c * dth;
    const double cx = std::cos(th), sy = std::sin(th);
    auto vert = [&](double z) {
      C.ids.push_back(mb.add({rs * cx, rs * sy, z}));
      C.z.push_back(z);
    };
    std::sort(C.bands.begin(), C.bands.end(), [](const Band& a, const Band& b) { return a.zlo < b.zlo; });
    double zc = 0;
    vert(0);
    auto gap_to = [&](double z1) {
      const int m = std::max(1, static_cast<int>(std::ceil((z1 - zc) / te)));
      for (int q = 1; q <= m; ++q) vert(zc + (z1 - zc) * q / m);
      zc = z1;
    };
    for (Band& b : C.bands) {
      gap_to(b.zlo);
      b.ilo = static_cast<int>(C.ids.size()) - 1;
      auto& rt = root[b.k][b.s];
      rt.push_back(C.ids.back());
      const bool end = b.s == 0 || b.s == S;
      if (end)
        for (int q = 1; q < nt; ++q) {
          vert(b.zlo + tf * q / nt);
          rt.push_back(C.ids.back());
        }
      vert(b.zhi);
      zc = b.zhi;
      b.ihi = static_cast<int>(C.ids.size()) - 1;
      rt.push_back(C.ids.back());
    }
    gap_to(L);
  }

  // shaft lateral surface, column strip by column strip, around the spanning flights
  auto radial_out = [](const Vec3& q) { return Vec3{q.x, q.y, 0}; };
  auto zkey = [&](int id) { return mb.v[id].z; };
  for (int c = 0; c < M; ++c) {
    const Column& A = col[c];
    const Column& B = col[(c + 1) % M];
    std::size_t ia = 0, ib = 0;
    auto strip = [&](std::size_t a1, std::size_t b1) {
      std::vector<int> sa(A.ids.begin() + static_cast<long>(ia), A.ids.begin() + static_cast<long>(a1) + 1);
      std::vector<int> sb(B.ids.begin() + static_cast<long>(ib), B.ids.begin() + static_cast<long>(b1) + 1);
      mb.zip_open(sa, sb, zkey, radial_out);
    };
    for (const Band& b : A.bands) {
      if (b.s >= S) continue;  // this flight ends here
      const auto it = std::find_if(B.bands.begin(), B.bands.end(),
                                   [&](const Band& x) { return x.k == b.k && x.s == b.s + 1; });
      if (it == B.bands.end()) throw std::logic_error("make_screw: flight continuity");
      strip(static_cast<std::size_t>(b.ilo), static_cast<std::size_t>(it->ilo));
      ia = static_cast<std::size_t>(b.ihi);
      ib = static_cast<std::size_t>(it->ihi);
    }
    strip(A.ids.size() - 1, B.ids.size() - 1);
  }

  // flights: lower and upper helicoids, outer band, radial end faces
  for (int k = 0; k < n; ++k) {
    std::vector<std::vector<int>> lo(static_cast<std::size_t>(S + 1)), hi(lo), out(lo);
    std::vector<double> ths(static_cast<std::size_t>(S + 1));
    for (int s = 0; s <= S; ++s) {
      const double th = ((k * M / n + s) % M) * dth;
      ths[s] = th;
      const double cx = std::cos(th), sy = std::sin(th);
      const auto& rt = root[k][s];
      const double zl = mb.v[rt.front()].z, zh = mb.v[rt.back()].z;
      lo[s].push_back(rt.front());
      hi[s].push_back(rt.back());
      for (int i = 1; i <= nr; ++i) {
        const double r = rs + (R - rs) * i / nr;
        lo[s].push_back(mb.add({r * cx, r * sy, zl}));
        hi[s].push_back(mb.add({r * cx, r * sy, zh}));
      }
      out[s].push_back(lo[s].back());
      for (int j = 1; j < nt; ++j) out[s].push_back(mb.add({R * cx, R * sy, zl + (zh - zl) * j / nt}));
      out[s].push_back(hi[s].back());
    }
    for (int s = 0; s < S; ++s) {
      for (int i = 0; i < nr; ++i) {
        mb.quad(lo[s][i], lo[s][i + 1], lo[s + 1][i + 1], lo[s + 1][i], {0, 0, -1});
        mb.quad(hi[s][i], hi[s][i + 1], hi[s + 1][i + 1], hi[s + 1][i], {0, 0, 1});
      }
      for (int j = 0; j < nt; ++j) {
        const Vec3 q = mb.v[out[s][j]] + mb.v[out[s + 1][j]];
        mb.quad(out[s][j], out[s][j + 1], out[s + 1][j + 1], out[s + 1][j], {q.x, q.y, 0});
      }
    }
    for (int e = 0; e < 2; ++e) {
      const int s = e == 0 ? 0 : S;
      const double th = ths[s];
      const Vec3 eth{-std::sin(th), std::cos(th), 0};
      const Vec3 nrm = e == 0 ? -eth : eth;
      // grid (i radial, j axial); boundary rows shared with the faces around it
      std::vector<std::vector<int>> g(static_cast<std::size_t>(nr + 1), std::vector<int>(static_cast<std::size_t>(nt + 1)));
      const auto& rt = root[k][s];
      const double zl = mb.v[rt.front()].z, zh = mb.v[rt.back()].z;
      for (int i = 0; i <= nr; ++i)
        for (int j = 0; j <= nt; ++j) {
          int id;
          if (i == 0) id = rt[j];
          else if (j == 0) id = lo[s][i];
          else if (j == nt) id = hi[s][i];
          else if (i == nr) id = out[s][j];
          else {
            const double r = rs + (R - rs) * i / nr;
            id = mb.add({r * std::cos(th), r * std::sin(th), zl + (zh - zl) * j / nt});
          }
          g[i][j] = id;
        }
      for (int i = 0; i < nr; ++i)
        for (int j = 0; j < nt; ++j) mb.quad(g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1], nrm);
    }
  }

  // end caps
  std::vector<int> bottom(static_cast<std::size_t>(M)), top(static_cast<std::size_t>(M));
  for (int c = 0; c < M; ++c) {
    bottom[c] = col[c].ids.front();
    top[c] = col[c].ids.back();
  }
  mb.fill_convex_loop(bottom, {0, 0, 0}, {0, 0, -1}, te);
  mb.fill_convex_loop(top, {0, 0, L}, {0, 0, 1}, te);

  // hand and placement
  const bool left = p.hand == Hand::left;
  Vec3 e1, e2;
  const Vec3 e3 = normalized(p.axis);
  detail::frame_from_axis(e3, e1, e2);
  for (Vec3& q : mb.v) {
    const double y = left ? -q.y : q.y;
    q = p.axis_point_m + q.x * e1 + y * e2 + q.z * e3;
  }
  if (left)
    for (auto& tr : mb.t) std::swap(tr[1], tr[2]);
  return mb.finish();
}

// ---------------------------------------------------------------- key-value maps

namespace {

double num(const std::string& key, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  bad(key, "expected a number, got '" + v + "'");
}

Vec3 vec3(const std::string& key, const std::string& v) {
  std::string s = v;
  for (char& ch : s)
    if (ch == '[' || ch == ']' || ch == ',') ch = ' ';
  std::istringstream in(s);
  std::vector<std::string> parts;
  for (std::string w; in >> w;) parts.push_back(w);
  if (parts.size() != 3) bad(key, "expected three numbers x,y,z, got '" + v + "'");
  return {num(key, parts[0]), num(key, parts[1]), num(key, parts[2])};
}

std::vector<PitchKnot> schedule(const std::string& key, const std::string& v) {
  std::vector<PitchKnot> out;
  std::string s = v;
  for (char& ch : s)
    if (ch == '[' || ch == ']' || ch == ',' || ch == ';') ch = ' ';
  std::istringstream in(s);
  for (std::string w; in >> w;) {
    const auto colon = w.find(':');
    if (colon == std::string::npos) bad(key, "expected knots 'z:pitch z:pitch ...' in metres, got '" + v + "'");
    out.push_back({num(key, w.substr(0, colon)), num(key, w.substr(colon + 1))});
  }
  if (out.empty()) bad(key, "expected at least one knot 'z:pitch'");
  return out;
}

template <class T>
void check_keys(const std::map<std::string, std::string>& kv, const T& known, const char* what) {
  for (const auto& [k, v] : kv)
    if (std::find(std::begin(known), std::end(known), k) == std::end(known)) {
      std::string list;
      for (const auto& q : known) list += std::string(list.empty() ? "" : ", ") + q;
      bad(k, std::string("unknown ") + what + " parameter (known: " + list + ")");
    }
}

}  // namespace

ScrewParams screw_params_from_map(const std::map<std::string, std::string>& kv) {
  static const std::vector<std::string> known = {
      "outer_diameter_m", "shaft_diameter_m", "pitch_m", "pitch_schedule", "flight_thickness_m", "length_m",
      "starts", "hand", "axis_point_m", "axis", "flight_cutout_m", "flight_margin_m", "target_edge_m"};
  check_keys(kv, known, "screw");
  ScrewParams p;
  auto get = [&](const char* k) -> const std::string* {
    const auto it = kv.find(k);
    return it == kv.end() ? nullptr : &it->second;
  };
  if (auto v = get("outer_diameter_m")) p.outer_diameter_m = num("outer_diameter_m", *v);
  if (auto v = get("shaft_diameter_m")) p.shaft_diameter_m = num("shaft_diameter_m", *v);
  if (auto v = get("pitch_m")) p.pitch_m = num("pitch_m", *v);
  if (auto v = get("pitch_schedule")) p.pitch_schedule = schedule("pitch_schedule", *v);
  if (auto v = get("flight_thickness_m")) p.flight_thickness_m = num("flight_thickness_m", *v);
  if (auto v = get("length_m")) p.length_m = num("length_m", *v);
  if (auto v = get("starts")) {
    const double s = num("starts", *v);
    if (!(s >= 1 && s <= 3) || s != std::floor(s)) bad("starts", "must be 1, 2 or 3");  // before the cast to int
    p.starts = static_cast<int>(s);
  }
  if (auto v = get("hand")) {
    if (*v == "right") p.hand = Hand::right;
    else if (*v == "left") p.hand = Hand::left;
    else bad("hand", "expected right or left, got '" + *v + "'");
  }
  if (auto v = get("axis_point_m")) p.axis_point_m = vec3("axis_point_m", *v);
  if (auto v = get("axis")) p.axis = vec3("axis", *v);
  if (auto v = get("flight_cutout_m")) p.flight_cutout_m = num("flight_cutout_m", *v);
  if (auto v = get("flight_margin_m")) p.flight_margin_m = num("flight_margin_m", *v);
  if (auto v = get("target_edge_m")) p.target_edge_m = num("target_edge_m", *v);
  validate(p);
  return p;
}

HousingParams housing_params_from_map(const std::map<std::string, std::string>& kv) {
  static const std::vector<std::string> known = {
      "shape", "screw_outer_diameter_m", "clearance_m", "length_m", "wall_thickness_m", "trough_height_m",
      "inlet_start_m", "inlet_length_m", "inlet_width_m", "outlet_length_m", "outlet_width_m", "hopper_height_m",
      "axis_point_m", "axis", "up", "target_edge_m"};
  check_keys(kv, known, "housing");
  HousingParams p;
  for (const auto& [k, v] : kv) {
    if (k == "shape") {
      if (v == "tube") p.shape = HousingParams::Shape::tube;
      else if (v == "trough") p.shape = HousingParams::Shape::trough;
      else bad(k, "expected tube or trough, got '" + v + "'");
    } else if (k == "axis_point_m") p.axis_point_m = vec3(k, v);
    else if (k == "axis") p.axis = vec3(k, v);
    else if (k == "up") p.up = vec3(k, v);
    else {
      const double x = num(k, v);
      if (k == "screw_outer_diameter_m") p.screw_outer_diameter_m = x;
      else if (k == "clearance_m") p.clearance_m = x;
      else if (k == "length_m") p.length_m = x;
      else if (k == "wall_thickness_m") p.wall_thickness_m = x;
      else if (k == "trough_height_m") p.trough_height_m = x;
      else if (k == "inlet_start_m") p.inlet_start_m = x;
      else if (k == "inlet_length_m") p.inlet_length_m = x;
      else if (k == "inlet_width_m") p.inlet_width_m = x;
      else if (k == "outlet_length_m") p.outlet_length_m = x;
      else if (k == "outlet_width_m") p.outlet_width_m = x;
      else if (k == "hopper_height_m") p.hopper_height_m = x;
      else if (k == "target_edge_m") p.target_edge_m = x;
    }
  }
  validate(p);
  return p;
}

}  // namespace augur::geometry
