// STL (binary and ASCII), OBJ and PLY readers of our own (assimp 5.2 has known
// overflows in its OBJ and PLY readers and allocates what a header claims).
//
// Memory is bounded before it is allocated: a header's counts are checked
// against the bytes the file holds, and no mesh grows past kMaxMeshTriangles.
// Coordinates are read as doubles (ASCII exactly), vertices with equal
// coordinates are welded in order of first use, and unused vertices are
// dropped.  Every error is one GeometryError naming the file, the line (or the
// element) and the fix.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "geometry/mesh_io.hpp"

namespace augur::geometry {

namespace {

std::string count_text(std::uintmax_t n) { return std::to_string(n); }

// where in the file: "line 12", "triangle 7", "face 3" (made into text only for a message)
struct Loc {
  std::string_view what;
  std::uint64_t index = 0;
  std::string text() const { return what.empty() ? "" : std::string(what) + " " + count_text(index); }
};

// --- welding and triangulation ---

struct Key {
  std::uint64_t x, y, z;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    return static_cast<std::size_t>((k.x * 0x9E3779B97F4A7C15ULL) ^ (k.y * 0xC2B2AE3D27D4EB4FULL) ^ (k.z * 0x165667B19E3779F9ULL));
  }
};

class Welder {
 public:
  explicit Welder(const std::string& path) : path_(path) {}

  // polygon of file coordinates: a triangle, or a convex polygon split into a fan
  void polygon(const std::vector<Vec3>& p, const Loc& where) {
    if (p.size() < 3) fail(where.text(), "a face needs 3 or more vertices, this one has " + count_text(p.size()));
    if (p.size() > 3) {
      Vec3 n{};  // Newell normal of the polygon
      for (std::size_t i = 0; i < p.size(); ++i) n += cross(p[i], p[(i + 1) % p.size()]);
      for (std::size_t i = 1; i + 1 < p.size(); ++i)
        if (!(dot(cross(p[i] - p[0], p[i + 1] - p[0]), n) > 0))
          fail(where.text(), "a concave, non-planar or degenerate polygon of " + count_text(p.size()) +
                                 " vertices (it cannot be split into triangles from its first vertex); export triangles");
    }
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      if (tris_.size() >= kMaxMeshTriangles)
        fail("", "more than " + count_text(kMaxMeshTriangles) +
                     " triangles; decimate the mesh (e.g. MeshLab: Quadric Edge Collapse) below that");
      tris_.push_back({id(p[0]), id(p[i]), id(p[i + 1])});
    }
  }

  // a vertex with a NaN or infinite coordinate names where it is
  const Vec3& finite(const Vec3& v, const Loc& where) const {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      fail(where.text(), "a vertex coordinate is not a finite number (" + std::to_string(v.x) + ", " +
                             std::to_string(v.y) + ", " + std::to_string(v.z) + "); the file is damaged: re-export it");
    return v;
  }

  dem::TriMesh finish(double scale) {
    if (tris_.empty()) fail("", "the file holds no triangles; export the surface of the part");
    for (Vec3& v : verts_) v = scale * v;
    return dem::TriMesh(std::move(verts_), std::move(tris_));
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw GeometryError("'" + path_ + "'" + (where.empty() ? "" : ": " + where) + ": " + what);
  }

 private:
  int id(const Vec3& q) {
    const Vec3 p{q.x + 0.0, q.y + 0.0, q.z + 0.0};  // -0 and 0 are one vertex
    const auto [at, fresh] = ids_.try_emplace(
        Key{std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y), std::bit_cast<std::uint64_t>(p.z)},
        static_cast<int>(verts_.size()));
    if (fresh) verts_.push_back(p);
    return at->second;
  }

  std::string path_;
  std::unordered_map<Key, int, KeyHash> ids_;
  std::vector<Vec3> verts_;
  std::vector<std::array<int, 3>> tris_;
};

// --- text ---

// whitespace-separated tokens of one line
void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\f' || s[i] == '\v')) ++i;
    const std::size_t j = i;
    while (i < s.size() && !(s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\f' || s[i] == '\v')) ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
}

bool to_double(std::string_view t, double& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
template <class I>
bool to_int(std::string_view t, I& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string line_at(std::size_t n) { return "line " + std::to_string(n); }
Loc line_loc(std::size_t n) { return {"line", n}; }
std::string shown(std::string_view t) {
  std::string s(1, '\'');
  s.append(t.substr(0, 40)).append(t.size() > 40 ? "...'" : "'");
  return s;
}

std::ifstream open_in(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GeometryError("cannot open '" + path + "' for reading; check its permissions");
  return in;
}

// --- STL ---

dem::TriMesh read_stl_ascii(const std::string& path, double scale) {
  std::ifstream in = open_in(path);
  Welder w(path);
  std::vector<std::string_view> tok;
  std::vector<Vec3> loop;
  bool in_loop = false;
  std::size_t n = 0, loop_line = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view k = tok[0];
    if (iequal(k, "vertex")) {
      double x, y, z;
      if (!in_loop) w.fail(line_at(n), "'vertex' outside 'outer loop' ... 'endloop'; the file is damaged: re-export it");
      if (tok.size() != 4 || !to_double(tok[1], x) || !to_double(tok[2], y) || !to_double(tok[3], z))
        w.fail(line_at(n), "expected 'vertex X Y Z' (three numbers); the file is damaged: re-export it");
      w.finite({x, y, z}, line_loc(n));
      loop.push_back({x, y, z});
      if (loop.size() > 1000) w.fail(line_at(n), "a facet with over 1000 vertices; the file is damaged: re-export it");
    } else if (iequal(k, "outer")) {
      if (in_loop) w.fail(line_at(n), "'outer loop' inside a loop; the file is damaged: re-export it");
      in_loop = true;
      loop.clear();
      loop_line = n;
    } else if (iequal(k, "endloop")) {
      if (!in_loop) w.fail(line_at(n), "'endloop' without 'outer loop'; the file is damaged: re-export it");
      in_loop = false;
      w.polygon(loop, line_loc(loop_line));
    } else if (iequal(k, "facet") || iequal(k, "endfacet") || iequal(k, "solid") || iequal(k, "endsolid")) {
      // structure only (facet normals are recomputed from the winding)
    } else {
      w.fail(line_at(n), "unexpected " + shown(k) + " in an ASCII STL; the file is damaged: re-export it");
    }
  }
  if (in_loop) w.fail(line_at(loop_line), "a loop without 'endloop': the file is truncated; re-export it");
  return w.finish(scale);
}

dem::TriMesh read_stl_binary(const std::string& path, std::uintmax_t size, double scale) {
  std::ifstream in = open_in(path);
  Welder w(path);
  if (size < 84) w.fail("", "only " + count_text(size) + " bytes: too short for a binary STL (84-byte header) and not ASCII STL ('solid ...')");
  char head[84];
  in.read(head, 84);
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);  // little endian on every target we build for
  if (84 + 50 * std::uintmax_t{n} > size)
    w.fail("", "the header says " + count_text(n) + " triangles (" + count_text(84 + 50 * std::uintmax_t{n}) +
                   " bytes) but the file has " + count_text(size) + " bytes: it is truncated or not STL; re-export it");
  if (n > kMaxMeshTriangles)
    w.fail("", count_text(n) + " triangles, more than " + count_text(kMaxMeshTriangles) +
                   "; decimate the mesh (e.g. MeshLab: Quadric Edge Collapse) below that");
  std::vector<Vec3> tri(3);
  char rec[50];
  for (std::uint32_t t = 0; t < n; ++t) {
    in.read(rec, 50);
    if (!in) w.fail("triangle " + count_text(t), "cannot read it (the file shrank while read?)");
    float f[12];
    std::memcpy(f, rec, sizeof f);
    for (int k = 0; k < 3; ++k) w.finite(tri[k] = {f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]}, {"triangle", t});
    w.polygon(tri, {"triangle", t});
  }
  return w.finish(scale);
}

// ASCII if it starts with "solid" and its size does not fit the binary layout
// (some binary exporters write "solid" into the 80-byte header too)
dem::TriMesh read_stl(const std::string& path, std::uintmax_t size, double scale) {
  std::ifstream in = open_in(path);
  char head[84] = {};
  in.read(head, 84);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  std::size_t i = 0;
  while (i < got && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
  const bool says_solid = got - i >= 5 && iequal(std::string_view(head + i, 5), "solid");
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);
  const bool binary_size = got == 84 && 84 + 50 * std::uintmax_t{n} == size;
  const bool has_nul = std::memchr(head, 0, got) != nullptr;  // never in ASCII STL: a damaged binary one
  return says_solid && !binary_size && !has_nul ? read_stl_ascii(path, scale) : read_stl_binary(path, size, scale);
}

// --- OBJ ---

dem::TriMesh read_obj(const std::string& path, double scale) {
  std::ifstream in = open_in(path);
  Welder w(path);
  std::vector<Vec3> pos;
  struct Face {
    std::size_t line;
    std::vector<std::int64_t> v;  // 0-based, resolved at the end (indices may point forward)
  };
  std::vector<Face> faces;
  std::size_t corners = 0;
  std::vector<std::string_view> tok;
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    split(line, tok);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string_view k = tok[0];
    if (k == "v") {
      double x, y, z;
      if (tok.size() < 4 || !to_double(tok[1], x) || !to_double(tok[2], y) || !to_double(tok[3], z))
        w.fail(line_at(n), "expected 'v X Y Z' (three numbers); the file is damaged: re-export it");
      w.finite({x, y, z}, line_loc(n));
      if (pos.size() >= 3 * kMaxMeshTriangles)
        w.fail(line_at(n), "more than " + count_text(3 * kMaxMeshTriangles) + " vertices; decimate the mesh below " +
                               count_text(kMaxMeshTriangles) + " triangles");
      pos.push_back({x, y, z});
    } else if (k == "f") {
      Face f{n, {}};
      for (std::size_t t = 1; t < tok.size(); ++t) {
        const std::string_view c = tok[t].substr(0, tok[t].find('/'));  // v, v/vt, v//vn, v/vt/vn
        std::int64_t i = 0;
        if (!to_int(c, i) || i == 0)
          w.fail(line_at(n), "face vertex " + shown(tok[t]) + ": expected an index 1, 2, ... (or -1, -2, ... from the last vertex)");
        if (i < 0) {
          if (-i > static_cast<std::int64_t>(pos.size()))
            w.fail(line_at(n), "face index " + std::to_string(i) + " but only " + count_text(pos.size()) + " vertices so far");
          i += static_cast<std::int64_t>(pos.size());
        } else {
          i -= 1;
        }
        f.v.push_back(i);
      }
      corners += f.v.size();
      if (corners > 3 * kMaxMeshTriangles)
        w.fail(line_at(n), "more than " + count_text(kMaxMeshTriangles) +
                               " triangles; decimate the mesh (e.g. MeshLab: Quadric Edge Collapse) below that");
      faces.push_back(std::move(f));
    }
    // vt, vn, vp, g, o, s, usemtl, mtllib, l, p, ...: nothing of the surface
  }
  std::vector<Vec3> poly;
  for (const Face& f : faces) {
    poly.clear();
    for (const std::int64_t i : f.v) {
      if (i >= static_cast<std::int64_t>(pos.size()))
        w.fail(line_at(f.line), "face index " + std::to_string(i + 1) + " but the file has " + count_text(pos.size()) +
                                    " vertices; the file is damaged: re-export it");
      poly.push_back(pos[static_cast<std::size_t>(i)]);
    }
    w.polygon(poly, line_loc(f.line));
  }
  return w.finish(scale);
}

// --- PLY ---

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };
bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::i8},     {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16},   {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},     {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32},   {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  for (const auto& [n, v] : names)
    if (s == n) return t = v, true;
  return false;
}
std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 8;
}

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count{}, type{};
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

// values of a PLY body: ASCII tokens, or binary in either byte order
class PlyBody {
 public:
  PlyBody(std::ifstream& in, int format, const Welder& w) : in_(in), format_(format), w_(w) {}
  double next(PlyType t, const Loc& at) {
    if (format_ == 0) {
      while (at_ >= tok_.size()) {
        if (!std::getline(in_, line_)) w_.fail(at.text(), "the file ends early: it is truncated; re-export it");
        split(line_, tok_);
        at_ = 0;
      }
      double x = 0;
      if (!to_double(tok_[at_++], x)) w_.fail(at.text(), "expected a number, got " + shown(tok_[at_ - 1]));
      return x;
    }
    unsigned char b[8];
    const std::size_t n = ply_size(t);
    if (!in_.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n)))
      w_.fail(at.text(), "the file ends early: it is truncated; re-export it");
    if ((format_ == 2) != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    auto get = [&](auto v) {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    switch (t) {
      case PlyType::i8: return get(std::int8_t{});
      case PlyType::u8: return get(std::uint8_t{});
      case PlyType::i16: return get(std::int16_t{});
      case PlyType::u16: return get(std::uint16_t{});
      case PlyType::i32: return get(std::int32_t{});
      case PlyType::u32: return get(std::uint32_t{});
      case PlyType::f32: return get(float{});
      case PlyType::f64: return get(double{});
    }
    return 0;
  }

 private:
  std::ifstream& in_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  const Welder& w_;
  std::string line_;
  std::vector<std::string_view> tok_;
  std::size_t at_ = 0;
};

dem::TriMesh read_ply(const std::string& path, std::uintmax_t size, double scale) {
  std::ifstream in = open_in(path);
  Welder w(path);
  std::vector<std::string_view> tok;
  std::vector<PlyElement> elems;
  int format = -1;
  std::size_t n = 0;
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply" || (line.size() > 3 && line.substr(3) != "\r"))
    w.fail("line 1", "expected 'ply': not a PLY file; re-export it");
  for (n = 2;; ++n) {
    if (!std::getline(in, line) || in.tellg() > std::streamoff{1} << 20)
      w.fail(line_at(n), "the header has no 'end_header' (in its first MB); the file is damaged: re-export it");
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view k = tok[0];
    if (k == "end_header") break;
    if (k == "comment" || k == "obj_info") continue;
    if (k == "format") {
      if (tok.size() != 3) w.fail(line_at(n), "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = tok[1] == "ascii" ? 0 : tok[1] == "binary_little_endian" ? 1 : tok[1] == "binary_big_endian" ? 2 : -1;
      if (format < 0) w.fail(line_at(n), "unknown format " + shown(tok[1]) + "; expected ascii, binary_little_endian or binary_big_endian");
    } else if (k == "element") {
      std::uint64_t c = 0;
      if (tok.size() != 3 || !to_int(tok[2], c)) w.fail(line_at(n), "expected 'element NAME COUNT'");
      elems.push_back({std::string(tok[1]), c, {}});
    } else if (k == "property") {
      if (elems.empty()) w.fail(line_at(n), "a property before any element");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        if (!ply_type(tok[2], p.count) || !ply_type(tok[3], p.type) || p.count == PlyType::f32 || p.count == PlyType::f64)
          w.fail(line_at(n), "expected 'property list COUNT_TYPE INDEX_TYPE NAME' with an integer count type");
        p.name = tok[4];
      } else if (tok.size() == 3 && ply_type(tok[1], p.type)) {
        p.name = tok[2];
      } else {
        w.fail(line_at(n), "expected 'property TYPE NAME' or 'property list COUNT_TYPE INDEX_TYPE NAME'");
      }
      elems.back().props.push_back(p);
    } else {
      w.fail(line_at(n), "unexpected " + shown(k) + " in the PLY header; the file is damaged: re-export it");
    }
  }
  if (format < 0) w.fail("header", "no 'format' line; the file is damaged: re-export it");

  // the counts the header claims against the bytes the file holds (at least 2
  // characters per ASCII value, the type's size per binary value)
  const std::uintmax_t body = size - static_cast<std::uintmax_t>(in.tellg());
  long double least = 0;
  for (const PlyElement& e : elems) {
    std::uintmax_t row = 0;
    for (const PlyProperty& p : e.props) row += format == 0 ? 2 : ply_size(p.list ? p.count : p.type);
    least += static_cast<long double>(e.count) * static_cast<long double>(row);
  }
  if (least > static_cast<long double>(body)) {
    std::string claim;
    for (const PlyElement& e : elems) claim += (claim.empty() ? "" : ", ") + count_text(e.count) + " " + e.name;
    w.fail("header", "claims " + claim + " (at least " + count_text(static_cast<std::uintmax_t>(least)) +
                         " bytes) but the file holds " + count_text(body) +
                         " bytes after its header: it is truncated or damaged; re-export it");
  }

  PlyBody v(in, format, w);
  std::vector<Vec3> pos;
  bool had_vertices = false;
  std::vector<Vec3> poly;
  for (const PlyElement& e : elems) {
    const bool vert = e.name == "vertex", face = e.name == "face";
    if (e.props.empty() && !vert && !face) continue;  // no data at all (a count of 1e12 would loop for nothing)
    int ix = -1, iy = -1, iz = -1, iv = -1;
    for (std::size_t p = 0; p < e.props.size(); ++p) {
      const PlyProperty& q = e.props[p];
      if (vert && !q.list && q.name == "x") ix = static_cast<int>(p);
      if (vert && !q.list && q.name == "y") iy = static_cast<int>(p);
      if (vert && !q.list && q.name == "z") iz = static_cast<int>(p);
      if (face && q.list && (q.name == "vertex_indices" || q.name == "vertex_index")) iv = static_cast<int>(p);
    }
    if (vert) {
      if (ix < 0 || iy < 0 || iz < 0) w.fail("element vertex", "needs properties x, y and z");
      if (e.count > 3 * kMaxMeshTriangles)
        w.fail("element vertex", count_text(e.count) + " vertices; decimate the mesh below " + count_text(kMaxMeshTriangles) + " triangles");
      pos.reserve(static_cast<std::size_t>(e.count));
      had_vertices = true;
    }
    if (face && iv < 0) w.fail("element face", "needs a list property vertex_indices");
    if (face && !had_vertices) w.fail("element face", "comes before element vertex; the file is damaged: re-export it");
    for (std::uint64_t r = 0; r < e.count; ++r) {
      const Loc where{e.name, r};
      Vec3 x{};
      poly.clear();
      for (std::size_t p = 0; p < e.props.size(); ++p) {
        const PlyProperty& q = e.props[p];
        if (!q.list) {
          const double val = v.next(q.type, where);
          if (static_cast<int>(p) == ix) x.x = val;
          if (static_cast<int>(p) == iy) x.y = val;
          if (static_cast<int>(p) == iz) x.z = val;
          continue;
        }
        const double c = v.next(q.count, where);
        if (!(c >= 0 && c <= 1000) || c != static_cast<double>(static_cast<int>(c)))
          w.fail(where.text(), "a list of " + std::to_string(c) + " values; expected a count 0..1000");
        for (int i = 0; i < static_cast<int>(c); ++i) {
          const double idx = v.next(q.type, where);
          if (static_cast<int>(p) != iv) continue;
          if (!(idx >= 0 && idx < static_cast<double>(pos.size())) || idx != static_cast<double>(static_cast<std::int64_t>(idx)))
            w.fail(where.text(), "vertex index " + std::to_string(idx) + " but the file has " + count_text(pos.size()) + " vertices");
          poly.push_back(pos[static_cast<std::size_t>(idx)]);
        }
      }
      if (vert) pos.push_back(w.finite(x, where));
      if (face) w.polygon(poly, where);
    }
  }
  return w.finish(scale);
}

}  // namespace

dem::TriMesh read_mesh_file(const std::string& path, double unit_scale) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw GeometryError("cannot read '" + path + "': " + ec.message());
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (e == ".stl") return read_stl(path, size, unit_scale);
  if (e == ".obj") return read_obj(path, unit_scale);
  if (e == ".ply") return read_ply(path, size, unit_scale);
  throw GeometryError("'" + path + "': not STL, OBJ or PLY");
}

}  // namespace augur::geometry
