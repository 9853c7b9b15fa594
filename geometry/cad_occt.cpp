// STEP and IGES through OpenCASCADE: read, check the unit, tessellate (coarse
// to fine, so the triangle count is known before it can run away), weld into
// one TriMesh.  OpenCASCADE runs in a child process with its own memory and CPU
// limits: a damaged file that crashes it (fuzz_step found a null handle in
// StepToTopoDS_TranslateFace) ends in one message instead of the caller's death.
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <IGESData_IGESModel.hxx>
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
#include <Standard_OutOfMemory.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <new>
#include <string>
#include <unordered_map>

#include "geometry/mesh_io.hpp"

namespace augur::geometry {

namespace {

std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g", x);
  return b;
}

// metres per unit of a STEP length unit name ("MILLIMETRE", "INCH", ...); 0 if unknown
double step_unit_m(std::string u) {
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (u.find("INCH") != std::string::npos) return 0.0254;
  if (u.find("FOOT") != std::string::npos || u.find("FEET") != std::string::npos) return 0.3048;
  if (u.find("METRE") == std::string::npos && u.find("METER") == std::string::npos) return 0;
  if (u.find("MILLI") != std::string::npos) return 1e-3;
  if (u.find("CENTI") != std::string::npos) return 1e-2;
  if (u.find("MICRO") != std::string::npos) return 1e-6;
  if (u.find("DECI") != std::string::npos) return 1e-1;
  if (u.find("KILO") != std::string::npos) return 1e3;
  return 1;
}

// triangles of the current tessellation, over every face
std::size_t triangles_of(const TopoDS_Shape& shape) {
  std::size_t n = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(TopoDS::Face(ex.Current()), loc);
    if (!t.IsNull()) n += static_cast<std::size_t>(t->NbTriangles());
  }
  return n;
}

dem::TriMesh load_occt_unguarded(const std::string& path, bool iges, const CadOptions& opt) {
  const char* kind = iges ? "IGES" : "STEP";
  TopoDS_Shape shape;
  double file_unit_m = 0;  // the file's length unit in metres (0: not known)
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
        if (!r.IGESModel().IsNull()) file_unit_m = r.IGESModel()->GlobalSection().UnitValue();
        r.TransferRoots();
        shape = r.OneShape();
      }
    } else {
      STEPControl_Reader r;
      st = r.ReadFile(path.c_str());
      if (st == IFSelect_RetDone) {
        TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
        r.FileUnits(lengths, angles, solid_angles);
        for (int i = 1; i <= lengths.Length(); ++i) {
          const double u = step_unit_m(lengths(i).ToCString());
          if (i == 1 || u == file_unit_m) file_unit_m = u;
          else file_unit_m = 0;  // several length units: not one to compare with
        }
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
  // the file carries its unit (OpenCASCADE converts it); a scale given as well must say the same
  if (opt.unit_scale > 0 && !(file_unit_m > 0 && std::fabs(opt.unit_scale - file_unit_m) <= 1e-9 * file_unit_m))
    throw GeometryError(std::string(kind) + " file '" + path + "': a unit scale of " + sci(opt.unit_scale) +
                        " m per unit (unit_scale:, --unit) " +
                        (file_unit_m > 0 ? "contradicts the file's own unit (" + sci(file_unit_m) + " m)"
                                         : "cannot be checked against the file's units") +
                        "; " + kind + " carries its units: remove unit_scale / --unit");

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
  // Coarse to fine by factors of 4 in deflection, so the triangle count is
  // known before it can run away: on a surface of radius R edges are about
  // sqrt(8 R deflection) long, so the count grows about as 1/deflection (as
  // 1/sqrt on planes bounded by curves; OpenCASCADE's own criteria make it up to
  // ~1/deflection^1.2).  The growth measured between the last two levels
  // predicts the count at the target; past kMaxTessellationTriangles it is refused.
  const double limit = static_cast<double>(kMaxTessellationTriangles);
  const auto too_many = [&](double n_at_target, double min_defl_m) {
    throw GeometryError(std::string(kind) + " file '" + path + "': a tessellation deflection of " + sci(defl_m) +
                        " m would give about " + sci(n_at_target) + " triangles (more than " +
                        std::to_string(kMaxTessellationTriangles) + "); give a deflection of at least " +
                        sci(min_defl_m) +
                        " m (--deflection, or deflection_m: in a scenario; by default a fifth of the particle diameter)");
  };
  try {
    double level = std::max(defl_m, diag_mm * mm / 50), prev_level = 0, n = 0, prev_n = 0;
    for (;;) {
      BRepTools::Clean(shape);
      BRepMesh_IncrementalMesh mesher(shape, level / mm, false, opt.angular_deflection_rad, false);
      n = static_cast<double>(triangles_of(shape));
      if (level <= defl_m) break;
      if (prev_n > 0) {
        const double p = std::clamp(std::log(std::max(n, 1.0) / prev_n) / std::log(prev_level / level), 0.75, 1.25);
        const double predicted = n * std::pow(level / defl_m, p);
        // the deflection to suggest assumes the steepest growth, so that following it works
        if (predicted > limit) too_many(predicted, level * std::pow(n / limit, 1 / 1.25));
      }
      prev_level = level;
      prev_n = std::max(n, 1.0);
      level = std::max(defl_m, level / 4);
    }
    if (n > limit) too_many(n, defl_m * std::pow(n / limit, 1 / 1.25));
  } catch (const Standard_OutOfMemory&) {
    throw;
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

}  // namespace

namespace {

// OpenCASCADE and the weld throw out-of-memory past the estimate only; it is bad input too
dem::TriMesh load_occt_guarded(const std::string& path, bool iges, const CadOptions& opt) {
  try {
    return load_occt_unguarded(path, iges, opt);
  } catch (const Standard_OutOfMemory&) {
  } catch (const std::bad_alloc&) {
  }
  throw GeometryError(std::string(iges ? "IGES" : "STEP") + " file '" + path +
                      "': out of memory while tessellating it; give a coarser deflection (--deflection, or "
                      "deflection_m: in a scenario)");
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

constexpr rlim_t kChildCpu_s = 900;

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// the child: limits, the work, and the answer on fd: 'M' counts vertices triangles, or 'E' message
[[noreturn]] void child(int fd, const std::string& path, bool iges, const CadOptions& opt) {
  // a crash here ends this process only, quietly: no handler of the parent's (a sanitizer's, libFuzzer's) runs
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
  const rlimit cpu{kChildCpu_s, kChildCpu_s};
  setrlimit(RLIMIT_CPU, &cpu);
  if (!kAsan) {  // ASan reserves terabytes of address space: no limit under it
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) {
      const rlim_t half = static_cast<rlim_t>(pages) * static_cast<rlim_t>(page) / 2;
      const rlimit as{half, half};
      setrlimit(RLIMIT_AS, &as);
    }
  }
  std::string out;
  try {
    const dem::TriMesh m = load_occt_guarded(path, iges, opt);
    const std::uint64_t nv = m.vertices().size(), nt = m.num_triangles();
    out.reserve(1 + 16 + nv * sizeof(Vec3) + nt * sizeof(std::array<int, 3>));
    out += 'M';
    out.append(reinterpret_cast<const char*>(&nv), 8).append(reinterpret_cast<const char*>(&nt), 8);
    out.append(reinterpret_cast<const char*>(m.vertices().data()), nv * sizeof(Vec3));
    out.append(reinterpret_cast<const char*>(m.triangles().data()), nt * sizeof(std::array<int, 3>));
  } catch (const std::exception& e) {
    out = std::string("E") + e.what();
  } catch (...) {
    out = std::string("E") + (iges ? "IGES" : "STEP") + " file '" + path + "': OpenCASCADE failed on it; re-export it";
  }
  _exit(write_all(fd, out.data(), out.size()) ? 0 : 3);
}

}  // namespace

dem::TriMesh load_occt(const std::string& path, bool iges, const CadOptions& opt) {
  const std::string kind = iges ? "IGES" : "STEP";
  int fd[2];
  if (::pipe(fd) != 0) return load_occt_guarded(path, iges, opt);  // no child: read it here
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]);
    ::close(fd[1]);
    return load_occt_guarded(path, iges, opt);
  }
  if (pid == 0) {
    ::close(fd[0]);
    child(fd[1], path, iges, opt);
  }
  ::close(fd[1]);
  std::string in;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    in.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!in.empty() && in[0] == 'E') throw GeometryError(in.substr(1));
  if (in.size() >= 17 && in[0] == 'M') {
    std::uint64_t nv = 0, nt = 0;
    std::memcpy(&nv, in.data() + 1, 8);
    std::memcpy(&nt, in.data() + 9, 8);
    if (in.size() == 17 + nv * sizeof(Vec3) + nt * sizeof(std::array<int, 3>)) {
      std::vector<Vec3> v(nv);
      std::vector<std::array<int, 3>> t(nt);
      std::memcpy(v.data(), in.data() + 17, nv * sizeof(Vec3));
      std::memcpy(t.data(), in.data() + 17 + nv * sizeof(Vec3), nt * sizeof(std::array<int, 3>));
      return dem::TriMesh(std::move(v), std::move(t));
    }
  }
  const std::string how = WIFSIGNALED(status) ? std::string("was killed by ") + strsignal(WTERMSIG(status))
                                              : "stopped with exit code " + std::to_string(WEXITSTATUS(status));
  const bool cpu = WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU;
  throw GeometryError(kind + " file '" + path + "': OpenCASCADE, reading it in a child process, " + how +
                      (cpu ? " after " + std::to_string(kChildCpu_s) + " s of CPU; give a coarser deflection"
                           : "; the file is damaged or holds what OpenCASCADE 7.6 cannot read: re-export it (STEP AP214)"));
}

}  // namespace augur::geometry
