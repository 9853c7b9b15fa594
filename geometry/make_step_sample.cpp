// make_step_sample: builds a small screw solid with OpenCASCADE (a cylinder
// fused with a rectangular flight profile swept along a helix) and writes it
// as STEP AP214 in millimetres; with a second argument it also writes the
// tessellated STL (millimetres, from augur's own STEP import), with a third the
// same solid as IGES (millimetres).  The committed assets come from:
//   make_step_sample assets/screw_sample.step assets/screw_sample.stl assets/screw_sample.igs
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepLib.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <GCE2d_MakeSegment.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>
#include <gp_Lin2d.hxx>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "geometry/mesh_io.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_step_sample OUT.step [OUT.stl [OUT.igs]]\n");
    return 2;
  }
  // the sample screw, millimetres: right-handed, one start
  const double R = 20, rs = 8, pitch = 30, t = 4, L = 100, z0 = 10, turns = 2.5;
  const double pi = std::numbers::pi;

  TopoDS_Shape shaft = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), rs, L).Shape();
  // helix on a cylinder of radius rs: the line (u, v) = (s 2 pi, s pitch) on its surface
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp_Pnt(0, 0, z0), gp_Dir(0, 0, 1)), rs);
  const gp_Lin2d line(gp_Pnt2d(0, 0), gp_Dir2d(2 * pi, pitch));
  const double seg_len = turns * std::sqrt(4 * pi * pi + pitch * pitch);
  Handle(Geom2d_TrimmedCurve) seg = GCE2d_MakeSegment(line, 0.0, seg_len);
  TopoDS_Edge helix = BRepBuilderAPI_MakeEdge(seg, cyl);
  BRepLib::BuildCurves3d(helix, 1e-6, GeomAbs_C2, 14, 400);
  const TopoDS_Wire spine = BRepBuilderAPI_MakeWire(helix);
  // flight profile in the x-z half-plane at the helix start, overlapping into the shaft
  BRepBuilderAPI_MakePolygon prof;
  const double ri = rs - 1.0;
  prof.Add(gp_Pnt(ri, 0, z0));
  prof.Add(gp_Pnt(R, 0, z0));
  prof.Add(gp_Pnt(R, 0, z0 + t));
  prof.Add(gp_Pnt(ri, 0, z0 + t));
  prof.Close();
  BRepOffsetAPI_MakePipeShell pipe(spine);
  pipe.SetMode(gp_Dir(0, 0, 1));  // binormal mode: the profile stays in planes through the axis
  pipe.Add(prof.Wire());
  pipe.Build();
  if (!pipe.IsDone() || !pipe.MakeSolid()) {
    std::fprintf(stderr, "make_step_sample: the flight sweep failed\n");
    return 1;
  }
  BRepAlgoAPI_Fuse fuse(shaft, pipe.Shape());
  if (!fuse.IsDone()) {
    std::fprintf(stderr, "make_step_sample: the fuse failed\n");
    return 1;
  }
  Interface_Static::SetCVal("write.step.unit", "MM");
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  STEPControl_Writer w;
  if (w.Transfer(fuse.Shape(), STEPControl_AsIs) != IFSelect_RetDone || w.Write(argv[1]) != IFSelect_RetDone) {
    std::fprintf(stderr, "make_step_sample: cannot write %s\n", argv[1]);
    return 1;
  }
  std::printf("%s: screw R %.0f mm, shaft %.0f mm, pitch %.0f mm, %.1f turns, length %.0f mm\n", argv[1], R, rs,
              pitch, turns, L);
  if (argc > 2) {
    augur::geometry::CadOptions o;
    o.linear_deflection_m = 0.0002;
    augur::dem::TriMesh m = augur::geometry::load_cad(argv[1], o);
    m.scale(1000.0);  // the STL in millimetres, like CAD exports usually are
    augur::geometry::write_stl(m, argv[2], "augur make_step_sample, millimetres");
    std::printf("%s: %zu triangles (millimetres)\n", argv[2], m.num_triangles());
  }
  if (argc > 3) {
    IGESControl_Controller::Init();
    IGESControl_Writer iw("MM", 1);  // B-rep faces
    iw.AddShape(fuse.Shape());
    iw.ComputeModel();
    if (!iw.Write(argv[3])) {
      std::fprintf(stderr, "make_step_sample: cannot write %s\n", argv[3]);
      return 1;
    }
    std::printf("%s: the same solid as IGES (millimetres)\n", argv[3]);
  }
  return 0;
}
