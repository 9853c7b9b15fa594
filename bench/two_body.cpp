#include "bench/two_body.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "bench/common.hpp"
#include "dem/simulation.hpp"
#include "geometry/mesh_io.hpp"

namespace augur::bench {

namespace {

constexpr double kBoxM = 0.1, kPlaneZ = 0.01;

// the mesh: two triangles in the plane z = kPlaneZ over the whole box
dem::TriMesh check_plane() {
  return dem::TriMesh({{0, 0, kPlaneZ}, {kBoxM, 0, kPlaneZ}, {kBoxM, kBoxM, kPlaneZ}, {0, kBoxM, kPlaneZ}},
                      {{0, 1, 2}, {0, 2, 3}});
}

}  // namespace

std::vector<TwoBody> standard_two_body_cases(double diameter_m) {
  const double r = 0.5 * diameter_m, gap = 1e-4;
  const Vec3 above{0.03, 0.06, kPlaneZ + r + gap};  // over the inside of a triangle
  using F = TwoBody::Figure;
  const std::vector<Vec3> pair{{0.05, 0.05, 0.05}, {0.05, 0.05, 0.05 + 2 * r + gap}};
  return {{"pair head-on, 1 m/s: e", pair, {{0, 0, 0.5}, {0, 0, -0.5}}, {}, false, 400, F::restitution, {}},
          // symmetric: each sphere ends with the same spin (LIGGGHTS's is read as their sum over two)
          {"pair 45 deg, (0.5, 0, 0.5) and (-0.5, 0, -0.5) m/s: the lower's rebound v_x (m/s), omega_y (rad/s)", pair,
           {{0.5, 0, 0.5}, {-0.5, 0, -0.5}}, {}, false, 400, F::rebound, {}},
          {"mesh head-on, 1 m/s: e", {above}, {{0, 0, -1}}, {}, true, 400, F::restitution, {}},
          {"mesh 45 deg, (1, 0, -1) m/s: rebound v_x (m/s), omega_y (rad/s)", {above}, {{1, 0, -1}}, {}, true, 400, F::rebound, {}}};
}

TwoBodyOut two_body_augur(const TwoBodyMaterial& mat, const TwoBody& tb) {
  dem::Model m = mat.model;
  m.walls.clear();
  m.inlets.clear();
  m.outlets.clear();
  m.gravity_m_s2 = tb.gravity;
  m.domain = {};
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {kBoxM, kBoxM, kBoxM};
  if (tb.mesh)
    m.walls.push_back(dem::Wall::from_mesh("plane", std::make_shared<dem::TriMesh>(check_plane()), mat.wall_material));
  dem::Simulation sim(std::move(m), 1);
  for (std::size_t i = 0; i < tb.x.size(); ++i)
    sim.add_particle(mat.particle_material, 0.5 * mat.diameter_m, tb.x[i], tb.v[i], i < tb.w.size() ? tb.w[i] : Vec3{});
  sim.run(tb.steps);
  TwoBodyOut o;
  // particles are reordered by cell at list builds: sort back by height
  std::vector<std::size_t> idx(tb.x.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const dem::Particles& P = sim.state().particles;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return P.x[a].z < P.x[b].z; });
  for (std::size_t i : idx) {
    o.v.push_back(P.v[i]);
    o.w.push_back(P.omega[i]);
  }
  o.ok = true;
  return o;
}

TwoBodyOut two_body_liggghts(const TwoBodyMaterial& mat, const TwoBody& tb, const std::string& liggghts,
                             const std::string& keep_dir) {
  TwoBodyOut o;
  WorkDir dir(keep_dir, "twobody");
  if (!dir.ok()) return o;
  const double density = mat.model.materials.material(mat.particle_material).density_kg_m3;
  {
    std::ofstream f(dir.file("data.tb"));
    f.precision(17);
    f << "two-body check (augur bench)\n\n" << tb.x.size() << " atoms\n" << mat.types << " atom types\n\n0 " << kBoxM
      << " xlo xhi\n0 " << kBoxM << " ylo yhi\n0 " << kBoxM << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t i = 0; i < tb.x.size(); ++i)
      f << i + 1 << " " << mat.particle_type << " " << mat.diameter_m << " " << density << " " << tb.x[i].x << " "
        << tb.x[i].y << " " << tb.x[i].z << "\n";
    f << "\nVelocities\n\n";
    for (std::size_t i = 0; i < tb.v.size(); ++i) {
      const Vec3 w = i < tb.w.size() ? tb.w[i] : Vec3{};
      f << i + 1 << " " << tb.v[i].x << " " << tb.v[i].y << " " << tb.v[i].z << " " << w.x << " " << w.y << " " << w.z
        << "\n";
    }
  }
  if (tb.mesh) geometry::write_stl_ascii(check_plane(), dir.file("plane.stl"), "plane");
  {
    std::ofstream f(dir.file("in.tb"));
    f.precision(10);
    f << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
      << "units si\nread_data data.tb\nneighbor " << 0.2 * mat.diameter_m << " bin\nneigh_modify delay 0\n"
      << mat.liggghts_properties << "pair_style gran " << mat.liggghts_model << "\npair_coeff * *\ntimestep "
      << mat.model.dt_s << "\n";
    if (norm2(tb.gravity) > 0)
      f << "fix grav all gravity " << norm(tb.gravity) << " vector " << tb.gravity.x << " " << tb.gravity.y << " "
        << tb.gravity.z << "\n";
    if (tb.mesh)
      f << "fix plane all mesh/surface file plane.stl type " << mat.wall_type << "\n"
        << "fix planewall all wall/gran " << mat.liggghts_model << " mesh n_meshes 1 meshes plane\n";
    // fix print evaluates at the last step of the run, where the computes are current
    f << "fix integr all nve/sphere\n"
      << "compute wy all property/atom omegay\ncompute swy all reduce sum c_wy\nvariable swy equal c_swy\n";
    std::string line = "AUGUR_WY ${swy}";
    for (std::size_t i = 1; i <= tb.x.size(); ++i) {
      f << "variable vx" << i << " equal vx[" << i << "]\nvariable vz" << i << " equal vz[" << i << "]\n"
        << "variable z" << i << " equal z[" << i << "]\n";
      line += " AUGUR_V ${z" + std::to_string(i) + "} ${vx" + std::to_string(i) + "} ${vz" + std::to_string(i) + "}";
    }
    f << "fix out all print " << tb.steps << " \"" << line << "\" screen yes\nrun " << tb.steps << "\n";
  }
  // stdbuf -oL: LIGGGHTS 3.8 loses its error text unless stdout is line-buffered
  const std::string cmd = "cd '" + dir.path() + "' && OMP_NUM_THREADS=1 stdbuf -oL " + liggghts +
                          " -in in.tb -log log.tb > screen.txt 2>&1";
  if (std::system(cmd.c_str()) != 0) return o;
  std::ifstream log(dir.file("screen.txt"));
  std::string line;
  std::vector<std::pair<double, Vec3>> rows;  // (z, v) to sort by height as on the Augur side
  double wy = 0;
  while (std::getline(log, line)) {
    if (line.rfind("AUGUR_WY ", 0) != 0) continue;
    std::istringstream in(line.substr(9));
    in >> wy;
    rows.clear();
    std::string key;
    double z = 0, vx = 0, vz = 0;
    while (in >> key >> z >> vx >> vz) rows.push_back({z, {vx, 0, vz}});
  }
  if (rows.size() != tb.x.size()) return o;
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& r : rows) {
    o.v.push_back(r.second);
    o.w.push_back({0, wy / static_cast<double>(rows.size()), 0});  // one sphere, or a symmetric pair
  }
  o.ok = true;
  return o;
}

std::string two_body_figure(const TwoBody& tb, const TwoBodyOut& o) {
  if (!o.ok) return "failed";
  switch (tb.figure) {
    case TwoBody::Figure::restitution:
      if (tb.x.size() == 2) return fmt("%.5f", (o.v[1].z - o.v[0].z) / (tb.v[0].z - tb.v[1].z));
      return fmt("%.5f", -o.v[0].z / tb.v[0].z);
    case TwoBody::Figure::rolling_speed: return fmt("%.4f", o.v[0].x);
    case TwoBody::Figure::rebound: break;
  }
  return fmt("%.4f", o.v[0].x) + ", " + fmt("%.1f", o.w[0].y);
}

}  // namespace augur::bench
