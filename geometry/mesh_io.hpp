// Mesh files: binary STL and OBJ writers, and CAD import.
//
// load_cad reads STL, OBJ, PLY, glTF, 3MF, ... through assimp (dem::load_mesh)
// and STEP (AP203/AP214) and IGES through OpenCASCADE, tessellated with a
// linear deflection tied to the particle size.  Errors are GeometryError:
// a message naming the file and the fix (exit code 2 on the command line).
#pragma once

#include <stdexcept>
#include <string>

#include "dem/trimesh.hpp"

namespace augur::geometry {

struct GeometryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_stl(const dem::TriMesh& m, const std::string& path, const std::string& header = "augur");
// ASCII STL (full double precision, %.17g): for readers without binary STL (LIGGGHTS)
void write_stl_ascii(const dem::TriMesh& m, const std::string& path, const std::string& solid = "augur");
void write_obj(const dem::TriMesh& m, const std::string& path);
// by extension: .stl or .obj
void write_mesh(const dem::TriMesh& m, const std::string& path);

struct CadOptions {
  // file units -> metres for formats without units (STL, OBJ, PLY, OFF);
  // <= 0: not given (an error for those; STEP, IGES, glTF and 3MF carry their units)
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

}  // namespace augur::geometry
