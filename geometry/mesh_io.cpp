#include "geometry/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>

namespace augur::geometry {

namespace {
std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace

void write_stl(const dem::TriMesh& m, const std::string& path, const std::string& header) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw GeometryError("cannot write '" + path + "': check that the folder exists and is writable");
  char head[80] = {};
  std::memcpy(head, header.data(), std::min<std::size_t>(header.size(), 79));
  f.write(head, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(m.num_triangles());
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3 a = m.vertex(static_cast<int>(t), 0), b = m.vertex(static_cast<int>(t), 1),
               c = m.vertex(static_cast<int>(t), 2);
    Vec3 nn = cross(b - a, c - a);
    const double l = norm(nn);
    if (l > 0) nn = (1 / l) * nn;
    float rec[12] = {static_cast<float>(nn.x), static_cast<float>(nn.y), static_cast<float>(nn.z),
                     static_cast<float>(a.x),  static_cast<float>(a.y),  static_cast<float>(a.z),
                     static_cast<float>(b.x),  static_cast<float>(b.y),  static_cast<float>(b.z),
                     static_cast<float>(c.x),  static_cast<float>(c.y),  static_cast<float>(c.z)};
    f.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    f.write(reinterpret_cast<const char*>(&attr), 2);
  }
  if (!f) throw GeometryError("writing '" + path + "' failed (disk full?)");
}

void write_stl_ascii(const dem::TriMesh& m, const std::string& path, const std::string& solid) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw GeometryError("cannot write '" + path + "': check that the folder exists and is writable");
  std::fprintf(f, "solid %s\n", solid.c_str());
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const int k = static_cast<int>(t);
    const Vec3 v[3] = {m.vertex(k, 0), m.vertex(k, 1), m.vertex(k, 2)};
    Vec3 nn = cross(v[1] - v[0], v[2] - v[0]);
    const double l = norm(nn);
    if (l > 0) nn = (1 / l) * nn;
    std::fprintf(f, "facet normal %.17g %.17g %.17g\nouter loop\n", nn.x, nn.y, nn.z);
    for (const Vec3& p : v) std::fprintf(f, "vertex %.17g %.17g %.17g\n", p.x, p.y, p.z);
    std::fprintf(f, "endloop\nendfacet\n");
  }
  std::fprintf(f, "endsolid %s\n", solid.c_str());
  if (std::fclose(f) != 0) throw GeometryError("writing '" + path + "' failed (disk full?)");
}

void write_obj(const dem::TriMesh& m, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw GeometryError("cannot write '" + path + "': check that the folder exists and is writable");
  std::fprintf(f, "# augur mesh, metres\n");
  for (const auto& v : m.vertices()) std::fprintf(f, "v %.17g %.17g %.17g\n", v.x, v.y, v.z);
  for (const auto& t : m.triangles()) std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  const bool ok = std::fclose(f) == 0;
  if (!ok) throw GeometryError("writing '" + path + "' failed (disk full?)");
}

void write_mesh(const dem::TriMesh& m, const std::string& path) {
  const std::string e = lower_ext(path);
  if (e == ".stl") write_stl(m, path);
  else if (e == ".obj") write_obj(m, path);
  else throw GeometryError("cannot write '" + path + "': unsupported output format '" + e + "'; use .stl or .obj");
}

CadFormat cad_format(const std::string& path) {
  const std::string e = lower_ext(path);
  if (e == ".step" || e == ".stp") return CadFormat::step;
  if (e == ".iges" || e == ".igs") return CadFormat::iges;
  if (e == ".stl" || e == ".obj" || e == ".ply" || e == ".off") return CadFormat::mesh_unitless;
  if (e == ".gltf" || e == ".glb") return CadFormat::mesh_metres;  // glTF is metres by specification
  if (e == ".3mf") return CadFormat::mesh_millimetres;             // 3MF default unit (assimp ignores the attribute)
  return CadFormat::unsupported;
}

double parse_unit(const std::string& s) {
  if (s == "m") return 1;
  if (s == "mm") return 1e-3;
  if (s == "cm") return 1e-2;
  if (s == "in" || s == "inch") return 0.0254;
  if (s == "ft") return 0.3048;
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used == s.size() && x > 0 && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw GeometryError("unit '" + s + "': expected mm, cm, m, in, ft or a positive factor (metres per file unit)");
}

dem::TriMesh load_cad(const std::string& path, const CadOptions& opt) {
  if (!std::filesystem::exists(path))
    throw GeometryError("mesh file '" + path + "' does not exist: check the path (relative to the working folder)");
  if (std::filesystem::is_directory(path)) throw GeometryError("'" + path + "' is a folder, not a mesh file");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))  // a FIFO or device would block or never end
    throw GeometryError("'" + path + "' is not a regular file (a FIFO, device or socket); give a mesh file");
  const CadFormat fmt = cad_format(path);
  switch (fmt) {
    case CadFormat::unsupported:
      throw GeometryError("'" + path + "': unsupported format '" + lower_ext(path) +
                          "'; export STEP (.step/.stp), IGES (.iges/.igs), STL, OBJ, PLY, glTF or 3MF");
    case CadFormat::step:
    case CadFormat::iges:
      return load_occt(path, fmt == CadFormat::iges, opt);
    default:
      break;
  }
  double scale = opt.unit_scale;
  if (!(scale > 0)) {
    if (fmt == CadFormat::mesh_unitless)
      throw GeometryError("'" + path + "' has no units (" + lower_ext(path) +
                          "): give the unit it was exported in, e.g. --unit mm (or unit_scale: 0.001 in a scenario)");
    scale = fmt == CadFormat::mesh_metres ? 1.0 : 1e-3;
  }
  const std::string e = lower_ext(path);
  try {
    if (e == ".stl" || e == ".obj" || e == ".ply") return read_mesh_file(path, scale);
    return dem::load_mesh(path, scale);
  } catch (const GeometryError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw GeometryError("'" + path + "': out of memory while reading it; the mesh is too large: decimate it below " +
                        std::to_string(kMaxMeshTriangles) + " triangles");
  } catch (const std::exception& x) {
    throw GeometryError(std::string(x.what()) + "; check that the file is complete and really " + e +
                        " (re-export it from the CAD tool)");
  }
}

}  // namespace augur::geometry
