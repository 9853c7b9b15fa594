// Mesh files: binary STL and OBJ writers, and CAD import.
//
// load_cad reads STL, OBJ and PLY with our own readers (mesh_read.cpp), glTF,
// 3MF and OFF through assimp (dem::load_mesh), and STEP (AP203/AP214) and IGES
// through OpenCASCADE, tessellated with a linear deflection tied to the
// particle size.  Errors are GeometryError: a message naming the file and the
// fix (exit code 2 on the command line).  Memory and time are bounded before
// they are spent: only regular files are opened (a FIFO would block), header
// counts are checked against the file size, and no mesh may exceed
// kMaxMeshTriangles (a STEP tessellation, estimated first, kMaxTessellationTriangles).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "dem/trimesh.hpp"

namespace augur::geometry {

struct GeometryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The most triangles an imported mesh may have (~1 GB with its topology and
// query grid), and a STEP or IGES tessellation (OpenCASCADE meshes the sample
// screw's swept flight at ~1e4 triangles/s on a loaded core: ~2 min); the
// parametric generators stop at ~1e6 too.
constexpr std::size_t kMaxMeshTriangles = 4'000'000;
constexpr std::size_t kMaxTessellationTriangles = 1'000'000;

void write_stl(const dem::TriMesh& m, const std::string& path, const std::string& header = "augur");
// ASCII STL (full double precision, %.17g): for readers without binary STL (LIGGGHTS)
void write_stl_ascii(const dem::TriMesh& m, const std::string& path, const std::string& solid = "augur");
void write_obj(const dem::TriMesh& m, const std::string& path);
// by extension: .stl or .obj
void write_mesh(const dem::TriMesh& m, const std::string& path);

struct CadOptions {
  // file units -> metres for formats without units (STL, OBJ, PLY, OFF);
  // <= 0: not given (an error for those).  glTF and 3MF: replaces their unit
  // (metres, millimetres).  STEP and IGES carry their units: a scale that
  // contradicts the file's unit is refused, an equal one changes nothing.
  double unit_scale = 0;
  // STEP / IGES tessellation: largest distance between the triangles and the true
  // surface (m); <= 0: a fifth of particle_diameter_m, or 1/500 of the model size
  double linear_deflection_m = 0;
  double angular_deflection_rad = 0.3;
  double particle_diameter_m = 0;
};

enum class CadFormat { mesh_unitless, mesh_metres, mesh_millimetres, step, iges, unsupported };
CadFormat cad_format(const std::string& path);

dem::TriMesh load_cad(const std::string& path, const CadOptions& opt = {});
inline dem::TriMesh load_cad(const std::string& path, double unit_scale) {
  CadOptions o;
  o.unit_scale = unit_scale;
  return load_cad(path, o);
}

// "mm", "m", "cm", "in", "ft" or a positive factor -> metres per file unit; throws GeometryError
double parse_unit(const std::string& s);

// STEP / IGES through OpenCASCADE (cad_occt.cpp); coordinates in metres
dem::TriMesh load_occt(const std::string& path, bool iges, const CadOptions& opt);

// STL (binary or ASCII), OBJ or PLY by extension (mesh_read.cpp), coordinates times unit_scale
dem::TriMesh read_mesh_file(const std::string& path, double unit_scale);

}  // namespace augur::geometry
