// STEP and IGES through OpenCASCADE: read, tessellate, weld into one TriMesh.
#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <Standard_Failure.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "geometry/mesh_io.hpp"

namespace augur::geometry {

dem::TriMesh load_occt(const std::string& path, bool iges, const CadOptions& opt) {
  const char* kind = iges ? "IGES" : "STEP";
  TopoDS_Shape shape;
  // OpenCASCADE prints transfer statistics to stdout by default: keep the report clean
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  try {
    // OpenCASCADE converts the file's own length unit to this session unit
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    IFSelect_ReturnStatus st;
    if (iges) {
      IGESControl_Reader r;
      st = r.ReadFile(path.c_str());
      if (st == IFSelect_RetDone) {
        r.TransferRoots();
        shape = r.OneShape();
      }
    } else {
      STEPControl_Reader r;
      st = r.ReadFile(path.c_str());
      if (st == IFSelect_RetDone) {
        r.TransferRoots();
        shape = r.OneShape();
      }
    }
    if (st != IFSelect_RetDone)
      throw GeometryError("cannot parse " + std::string(kind) + " file '" + path +
                          "': the file is damaged or not " + kind + "; re-export it from the CAD tool (" + kind +
                          (iges ? ")" : " AP203 or AP214)"));
  } catch (const Standard_Failure& e) {
    throw GeometryError("cannot parse " + std::string(kind) + " file '" + path + "': " + e.GetMessageString() +
                        "; re-export it from the CAD tool");
  }
  if (shape.IsNull())
    throw GeometryError(std::string(kind) + " file '" + path +
                        "' holds no shape that can be transferred; export solids or surfaces, not drawings");

  const double mm = 1e-3;  // session unit -> metres
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  if (box.IsVoid())
    throw GeometryError(std::string(kind) + " file '" + path + "' holds no surfaces; export the solid body");
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  const double diag_mm = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
  double defl_m = opt.linear_deflection_m;
  if (!(defl_m > 0)) defl_m = opt.particle_diameter_m > 0 ? 0.2 * opt.particle_diameter_m : diag_mm * mm / 500;
  try {
    BRepMesh_IncrementalMesh mesher(shape, defl_m / mm, false, opt.angular_deflection_rad, false);
  } catch (const Standard_Failure& e) {
    throw GeometryError("cannot tessellate " + std::string(kind) + " file '" + path + "': " + e.GetMessageString());
  }

  // weld coincident nodes of neighbouring faces (and of seams) on a hash grid
  const double tol = std::max(1e-9, 1e-7 * diag_mm);
  std::vector<Vec3> verts;
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  };
  auto weld = [&](const gp_Pnt& q) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(q.X() / tol)),
                       j = static_cast<std::int64_t>(std::floor(q.Y() / tol)),
                       k = static_cast<std::int64_t>(std::floor(q.Z() / tol));
    for (std::int64_t a = -1; a <= 1; ++a)
      for (std::int64_t b = -1; b <= 1; ++b)
        for (std::int64_t c = -1; c <= 1; ++c) {
          const auto it = grid.find(key(i + a, j + b, k + c));
          if (it == grid.end()) continue;
          for (int id : it->second) {
            const Vec3& v = verts[id];
            if (std::fabs(v.x - q.X() * mm) <= tol * mm && std::fabs(v.y - q.Y() * mm) <= tol * mm &&
                std::fabs(v.z - q.Z() * mm) <= tol * mm)
              return id;
          }
        }
    verts.push_back({q.X() * mm, q.Y() * mm, q.Z() * mm});
    const int id = static_cast<int>(verts.size()) - 1;
    grid[key(i, j, k)].push_back(id);
    return id;
  };
  std::vector<std::array<int, 3>> tris;
  int faces_without = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face face = TopoDS::Face(ex.Current());
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull()) {
      ++faces_without;
      continue;
    }
    const gp_Trsf tr = loc.Transformation();
    std::vector<int> ids(static_cast<std::size_t>(tri->NbNodes()) + 1);
    for (int i = 1; i <= tri->NbNodes(); ++i) ids[i] = weld(tri->Node(i).Transformed(tr));
    const bool rev = face.Orientation() == TopAbs_REVERSED;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int a, b, c;
      tri->Triangle(t).Get(a, b, c);
      std::array<int, 3> f{ids[a], ids[b], ids[c]};
      if (rev) std::swap(f[1], f[2]);
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
      tris.push_back(f);
    }
  }
  if (tris.empty())
    throw GeometryError(std::string(kind) + " file '" + path + "': tessellation gave no triangles (" +
                        std::to_string(faces_without) + " faces failed); check the model in the CAD tool");
  return dem::TriMesh(std::move(verts), std::move(tris));
}

}  // namespace augur::geometry
