// `augur bench perlite`: a realistic machine, the perlite screw conveyor
// (scenarios/perlite_screw.yaml: ~10 000 spheres in a U-trough, a 250 mm screw
// driven by a VFD-fed induction motor through the Bullet drive train, a
// choke-fed hopper inlet and a discharge outlet), in Augur and in LIGGGHTS on
// the same case, generated from the same scenario.
//
//   1. Augur runs the scenario as written to t0 (the bed settled, the drive up
//      to speed) and again to t1, each through app::run_scenario with its
//      output and the coupled drive; the window [t0, t1] costs the difference
//      of the two (the second run repeats the first bitwise up to t0), its
//      particle-steps are counted from the series (particles x steps per row)
//   2. LIGGGHTS from Augur's state at t0 (the checkpoint: positions,
//      velocities, spins; the screw at its angle): the same meshes (ASCII STL,
//      17 digits), materials and pairs, contact law (hertz, tangential history,
//      rolling_friction cdt), the inlet at the same mass rate in the same box,
//      the outlet as the floor of the domain at the outlet's top (particles
//      leaving it are dropped), the screw turning at the mean speed Augur's
//      drive held over the window (LIGGGHTS has no drive train); its loop time,
//      particle-steps from its thermo output every 100 steps
//   3. two-body checks of the particle-particle and particle-steel laws first
//      (restitution, oblique rebound, rolling on the steel); the physics
//      cross-check: the discharged mass flow and the mean drive torque over the window
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/checkpoint.hpp"
#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "bench/two_body.hpp"
#include "geometry/mesh_io.hpp"
#include "io/run_output.hpp"

namespace augur::bench {

namespace {

struct Options {
  std::string scenario = std::string(AUGUR_SOURCE_DIR) + "/scenarios/perlite_screw.yaml";
  double t0_s = 0.6, t1_s = 1.1;
  int threads = 1;
  int repeat = 1;
  bool skip_liggghts = false;
  std::string liggghts = "liggghts";
  std::string keep_dir, out;
};

const char* kHelp =
    "usage: augur bench perlite [options]\n"
    "\n"
    "The perlite screw conveyor (scenarios/perlite_screw.yaml: ~10 000 spheres d = 10 mm, a 250 mm screw in\n"
    "a U-trough turned at 70 rpm by a VFD-fed induction motor through the Bullet drive train, hopper inlet\n"
    "1.5 kg/s, discharge outlet) in Augur, coupled as written, and in LIGGGHTS on the same case (generated\n"
    "from the scenario, started from Augur's state at --start, the screw turning at the speed Augur's drive\n"
    "held); particle-steps per second over [--start, --end], their ratio, the discharged mass flow and the\n"
    "drive torque of both, after two-body checks of the contact laws.\n"
    "\n"
    "options:\n"
    "  --scenario FILE    the scenario (scenarios/perlite_screw.yaml of the source tree)\n"
    "  --start S          start of the timed window (0.6 s: the drive at speed, the trough fed)\n"
    "  --end S            end of the timed window (1.1 s)\n"
    "  --threads N        Augur's threads (1)\n"
    "  --repeat R         rounds of both codes; the fastest counts (1)\n"
    "  --skip-liggghts    Augur only\n"
    "  --liggghts PATH    the LIGGGHTS binary (liggghts)\n"
    "  --keep DIR         keep Augur's runs and LIGGGHTS's input, data, meshes and log in DIR\n"
    "  --out FILE.md      also write the tables as Markdown\n"
    "  --help             this text\n"
    "\n"
    "exit status: 0 done (with --repeat, the state hash the same in every round); 3 the hashes DIFFER\n"
    "between rounds; 1 a run failed; 2 bad options.\n";

int parse(const std::vector<std::string>& args, Options& o) {
  ArgReader r(args, "augur bench perlite");
  while (r.next()) {
    if (r.help()) return -1;
    bool ok = true;
    if (r.is("--scenario")) ok = r.text(o.scenario);
    else if (r.is("--start")) ok = r.positive(o.t0_s);
    else if (r.is("--end")) ok = r.positive(o.t1_s);
    else if (r.is("--threads")) ok = r.integer(o.threads, 1);
    else if (r.is("--repeat")) ok = r.integer(o.repeat, 1);
    else if (r.is("--skip-liggghts")) o.skip_liggghts = true;
    else if (r.is("--liggghts")) ok = r.text(o.liggghts);
    else if (r.is("--keep")) ok = r.text(o.keep_dir);
    else if (r.is("--out")) ok = r.text(o.out);
    else return r.unknown();
    if (!ok) return 2;
  }
  if (!(o.t1_s > o.t0_s)) {
    std::fprintf(stderr, "augur bench perlite: --end (%g s) must be after --start (%g s)\n", o.t1_s, o.t0_s);
    return 2;
  }
  return 0;
}

// What this benchmark can give LIGGGHTS: mesh walls, one of them the machine's
// shaft, the others fixed; one box inlet of one particle size; one box outlet
// on the domain's floor; Hertz-Mindlin with CDT rolling or none.  Throws otherwise.
void check_case(const app::Scenario& sc) {
  auto fail = [&](const std::string& why) { throw std::runtime_error(sc.path + ": " + why); };
  const dem::ContactModelSpec& c = sc.model.contact;
  if (c.normal != "hertz" || c.damping != "restitution" || c.tangential != "mindlin" || (c.rolling != "cdt" && c.rolling != "none"))
    fail("the LIGGGHTS case needs contact {hertz, restitution, mindlin, cdt or none}");
  if (!sc.machine) fail("the benchmark times a coupled machine: the scenario needs a machine section");
  for (const auto& w : sc.model.walls) {
    if (w.kind != dem::Wall::Kind::mesh) fail("wall '" + w.name + "': only mesh walls are written for LIGGGHTS");
    if (w.name != sc.machine->wall_name && w.motion.kind != dem::WallMotion::Kind::fixed)
      fail("wall '" + w.name + "': only the shaft wall may move");
  }
  if (sc.model.inlets.size() != 1 || sc.model.inlets[0].region.kind != dem::Region::Kind::box ||
      sc.model.inlets[0].size.kind != dem::SizeDistribution::Kind::fixed)
    fail("the LIGGGHTS case needs one box inlet of one particle size");
  if (sc.model.outlets.size() != 1 || sc.model.outlets[0].region.kind != dem::Region::Kind::box ||
      sc.model.outlets[0].region.lo.z > sc.model.domain.lo.z)
    fail("the LIGGGHTS case needs one box outlet on the domain's floor");
  if (sc.model.domain.any_periodic()) fail("the LIGGGHTS case has no periodic axes");
}

// one Augur run of the scenario to end_s: its times and its series
struct AugurRun {
  double wall_s = 0, cpu_s = 0;
  io::SeriesTable series;
  std::string hash;
  std::int64_t list_builds = 0;
};

AugurRun run_augur(const Options& o, double end_s, const std::string& dir) {
  const app::Scenario sc = app::load_scenario(o.scenario, {"time.end_s=" + fmt("%.17g", end_s)});
  app::RunOptions opt;
  opt.out_dir = dir;
  opt.threads = o.threads;
  opt.progress = false;
  opt.checkpoint_interval_s = 0;  // (one at the end: the start of the LIGGGHTS run)
  opt.overwrite = true;           // the bench's scratch folder
  const double c0 = cpu_seconds();
  const auto t0 = Clock::now();
  const app::Result res = app::run_cli(sc, opt);
  AugurRun r;
  r.wall_s = seconds_since(t0);
  r.cpu_s = cpu_seconds() - c0;
  const int rc = res.exit_code();
  if (rc != 0) throw std::runtime_error("the Augur run to " + fmt("%g", end_s) + " s failed (exit " + std::to_string(rc) + ")");
  r.series = res.series.table();
  r.hash = res.summary.state_hash_hex();
  r.list_builds = res.summary.neighbour_list_builds;
  return r;
}

// over the rows with time in [t0, t1]: particle-steps (particles x steps to the next row),
// and the mean of a column
struct Window {
  double particle_steps = 0, mean_particles = 0;
  double mean(const io::SeriesTable& t, const std::string& name, double t0, double t1) const {
    const std::size_t c = t.column(name), ct = t.column("time_s");
    double s = 0;
    int n = 0;
    if (c >= t.names.size()) return NAN;
    for (const auto& row : t.rows)
      if (row[ct] > t0 + 1e-12 && row[ct] <= t1 + 1e-12) {
        s += row[c];
        ++n;
      }
    return n > 0 ? s / n : NAN;
  }
};

Window window(const io::SeriesTable& t, double t0, double t1) {
  Window w;
  const std::size_t ct = t.column("time_s"), cs = t.column("step"), cn = t.column("particles");
  double steps = 0;
  for (std::size_t k = 1; k < t.rows.size(); ++k) {
    const auto& a = t.rows[k - 1];
    const auto& b = t.rows[k];
    if (a[ct] < t0 - 1e-12 || b[ct] > t1 + 1e-12) continue;
    const double ds = b[cs] - a[cs];
    w.particle_steps += 0.5 * (a[cn] + b[cn]) * ds;
    steps += ds;
  }
  w.mean_particles = steps > 0 ? w.particle_steps / steps : 0;
  return w;
}

double column_at(const io::SeriesTable& t, const std::string& name, double time_s) {
  const std::size_t c = t.column(name), ct = t.column("time_s");
  double v = NAN, best = 1e300;
  for (const auto& row : t.rows)
    if (std::fabs(row[ct] - time_s) < best) {
      best = std::fabs(row[ct] - time_s);
      v = row[c];
    }
  return v;
}

// ---- LIGGGHTS ----

struct LiggghtsRun {
  bool ok = false;
  std::string error;
  double loop_s = 0, cpu_s = 0;
  double particle_steps = 0, mean_particles = 0;
  std::int64_t steps = 0, inserted = 0, n_start = 0, n_end = 0, list_builds = 0;
  double torque_Nm = NAN;
};

// the material lines of the pairs table (types = materials, 1-based)
std::string liggghts_materials(const dem::MaterialTable& m, bool rolling) {
  const int n = m.size();
  std::ostringstream s;
  s.precision(10);
  // LIGGGHTS refuses E < 5 MPa in SI units unless told (perlite: 1 MPa)
  bool soft = false;
  for (int a = 0; a < n; ++a) soft = soft || m.material(a).youngs_modulus_Pa < 5e6;
  if (soft) s << "soft_particles yes\n";
  s << "fix m1 all property/global youngsModulus peratomtype";
  for (int a = 0; a < n; ++a) s << " " << m.material(a).youngs_modulus_Pa;
  s << "\nfix m2 all property/global poissonsRatio peratomtype";
  for (int a = 0; a < n; ++a) s << " " << m.material(a).poisson_ratio;
  auto pairs = [&](const char* key, auto get) {
    s << "\nfix " << key << " all property/global " << key << " peratomtypepair " << n;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) s << " " << get(m.pair(a, b));
  };
  pairs("coefficientRestitution", [](const dem::PairCoeffs& p) { return p.restitution; });
  pairs("coefficientFriction", [](const dem::PairCoeffs& p) { return p.mu; });
  if (rolling) pairs("coefficientRollingFriction", [](const dem::PairCoeffs& p) { return p.mu_roll; });
  s << "\n";
  return s.str();
}

std::string liggghts_model(const app::Scenario& sc) {
  return std::string("model hertz tangential history") + (sc.model.contact.rolling == "cdt" ? " rolling_friction cdt" : "");
}

LiggghtsRun run_liggghts(const Options& o, const app::Scenario& sc, const dem::State& s0, double rpm,
                         const std::string& dir_keep) {
  LiggghtsRun r;
  WorkDir dir(dir_keep, "perlite");
  if (!dir.ok()) {
    r.error = "cannot create a working folder for LIGGGHTS";
    return r;
  }
  const dem::Model& m = sc.model;
  const dem::Domain& D = m.domain;
  const dem::Outlet& out = m.outlets[0];
  const dem::Inlet& in = m.inlets[0];
  const double floor_z = out.region.hi.z;  // particles below it are discharged
  const int types = m.materials.size();
  // meshes at their pose of t0
  std::size_t shaft = 0;
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const dem::Wall& wall = m.walls[w];
    if (wall.name == sc.machine->wall_name) shaft = w;
    std::vector<Vec3> v;
    for (const Vec3& p : wall.mesh->vertices()) v.push_back(s0.walls[w].X_WB.to_world(p));
    geometry::write_stl_ascii(dem::TriMesh(std::move(v), wall.mesh->triangles()), dir.file("wall" + std::to_string(w) + ".stl"),
                              wall.name);
  }
  // particles above the floor (a particle on its way out at t0 is already discharged here)
  const dem::Particles& P = s0.particles;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.x[i].z > floor_z) keep.push_back(i);
  {
    std::ofstream f(dir.file("data.perlite"));
    f.precision(17);
    f << "perlite screw at t = " << s0.time_s << " s (augur bench perlite)\n\n"
      << keep.size() << " atoms\n" << types << " atom types\n\n"
      << D.lo.x << " " << D.hi.x << " xlo xhi\n" << D.lo.y << " " << D.hi.y << " ylo yhi\n" << floor_z << " " << D.hi.z
      << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const std::size_t i = keep[k];
      const double rho = P.mass[i] / (4.0 / 3.0 * M_PI * P.radius[i] * P.radius[i] * P.radius[i]);
      f << k + 1 << " " << P.material[i] + 1 << " " << 2 * P.radius[i] << " " << rho << " " << P.x[i].x << " "
        << P.x[i].y << " " << P.x[i].z << "\n";
    }
    f << "\nVelocities\n\n";
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const std::size_t i = keep[k];
      f << k + 1 << " " << P.v[i].x << " " << P.v[i].y << " " << P.v[i].z << " " << P.omega[i].x << " " << P.omega[i].y
        << " " << P.omega[i].z << "\n";
    }
    if (!f) {
      r.error = "cannot write " + dir.file("data.perlite");
      return r;
    }
  }
  const std::int64_t steps = std::llround((o.t1_s - o.t0_s) / m.dt_s);
  const Vec3 u = sc.machine->coupling.axis;  // the shaft axis (the drive turns the screw positively about it)
  const Vec3 a = sc.machine->coupling.axis_point_m;
  const double diameter = in.size.diameter_m;
  const double rho_in = m.materials.material(in.material).density_kg_m3;
  const std::string model = liggghts_model(sc);
  std::ofstream f(dir.file("in.perlite"));
  f.precision(10);
  f << "# perlite screw conveyor, generated by augur bench perlite from " << sc.path << "\n"
    << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
    << "units si\nprocessors 1 1 1\nread_data data.perlite\n"
    << "neighbor " << m.skin_m << " bin\nneigh_modify delay 0\n"
    << liggghts_materials(m.materials, sc.model.contact.rolling == "cdt") << "pair_style gran " << model
    << "\npair_coeff * *\ntimestep " << m.dt_s << "\n"
    << "fix grav all gravity " << norm(m.gravity_m_s2) << " vector " << m.gravity_m_s2.x << " " << m.gravity_m_s2.y
    << " " << m.gravity_m_s2.z << "\n";
  std::string names;
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const std::string id = "wall" + std::to_string(w);
    if (w == shaft)
      f << "fix " << id << " all mesh/surface/stress file " << id << ".stl type " << m.walls[w].material + 1
        << " reference_point " << a.x << " " << a.y << " " << a.z << "\n";
    else
      f << "fix " << id << " all mesh/surface file " << id << ".stl type " << m.walls[w].material + 1 << "\n";
    names += " " + id;
  }
  f << "fix walls all wall/gran " << model << " mesh n_meshes " << m.walls.size() << " meshes" << names << "\n"
    << "fix turn all move/mesh mesh wall" << shaft << " rotate origin " << a.x << " " << a.y << " " << a.z << " axis "
    << u.x << " " << u.y << " " << u.z << " period " << 60.0 / rpm << "\n"
    // the inlet: seeds must be primes above 10 000 (LIGGGHTS 3.8)
    << "fix pts all particletemplate/sphere 15485863 atom_type " << in.material + 1 << " density constant " << rho_in
    << " radius constant " << 0.5 * diameter << "\n"
    << "fix pdd all particledistribution/discrete 15485867 1 pts 1.0\n"
    << "region inlet block " << in.region.lo.x << " " << in.region.hi.x << " " << in.region.lo.y << " "
    << in.region.hi.y << " " << in.region.lo.z << " " << in.region.hi.z << " units box\n"
    << "fix ins all insert/rate/region seed 32452843 distributiontemplate pdd nparticles INF massrate "
    << in.mass_rate_kg_s << " insert_every 100 overlapcheck yes all_in yes vel constant " << in.velocity_m_s.x << " "
    << in.velocity_m_s.y << " " << in.velocity_m_s.z << " region inlet\n"
    << "fix integr all nve/sphere\n"
    << "fix tq all ave/time 1 " << steps << " " << steps << " f_wall" << shaft << "[4] f_wall" << shaft << "[5] f_wall"
    << shaft << "[6] file torque.txt\n"
    << "thermo_style custom step atoms ke\nthermo_modify lost ignore norm no\nthermo 100\n"
    << "run " << steps << "\n";
  if (!f) {
    r.error = "cannot write " + dir.file("in.perlite");
    return r;
  }
  f.close();
  const std::string cmd = "cd '" + dir.path() + "' && OMP_NUM_THREADS=1 stdbuf -oL " + o.liggghts +
                          " -in in.perlite -log log.liggghts > screen.txt 2>&1";
  const double cpu0 = children_cpu_seconds();
  const auto t0 = Clock::now();
  const int rc = std::system(cmd.c_str());
  const double cpu_use = std::min(1.0, (children_cpu_seconds() - cpu0) / std::max(1e-9, seconds_since(t0)));
  std::ifstream log(dir.file("screen.txt"));
  std::string line, last_error;
  bool table = false, looped = false;
  std::vector<std::pair<double, double>> atoms;  // (step, atoms)
  while (std::getline(log, line)) {
    double t = 0;
    int procs = 0;
    long long nsteps = 0, natoms = 0, builds = 0;
    if (line.find("ERROR") != std::string::npos) last_error = line;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms", &t, &procs, &nsteps,
                    &natoms) == 4) {
      r.loop_s = t;
      r.steps = nsteps;
      r.n_end = natoms;
      looped = true;
      table = false;
      continue;
    }
    if (std::sscanf(line.c_str(), "Neighbor list builds = %lld", &builds) == 1) r.list_builds = builds;
    if (line.find("Step") != std::string::npos && line.find("Atoms") != std::string::npos) {
      table = true;
      continue;
    }
    if (line.find("particle templates") != std::string::npos) {  // "INFO: Particle insertion ins: inserted N particle templates ..."
      const std::size_t p = line.find("inserted ");
      if (p != std::string::npos) r.inserted += std::atoll(line.c_str() + p + 9);
    }
    double st = 0, na = 0, ke = 0;
    if (table && std::sscanf(line.c_str(), "%lf %lf %lf", &st, &na, &ke) == 3) atoms.push_back({st, na});
  }
  if (rc != 0 || !looped || atoms.size() < 2) {
    r.error = "liggghts failed (exit " + std::to_string(rc) + ")" + (last_error.empty() ? "" : ": " + last_error) +
              (o.keep_dir.empty() ? "; rerun with --keep DIR to keep its files" : "; see " + dir.file("screen.txt"));
    return r;
  }
  for (std::size_t k = 1; k < atoms.size(); ++k)
    r.particle_steps += 0.5 * (atoms[k - 1].second + atoms[k].second) * (atoms[k].first - atoms[k - 1].first);
  r.n_start = static_cast<std::int64_t>(atoms.front().second);
  r.mean_particles = r.particle_steps / std::max(1.0, atoms.back().first - atoms.front().first);
  r.cpu_s = r.loop_s * cpu_use;
  std::ifstream tq(dir.file("torque.txt"));
  while (std::getline(tq, line)) {
    long long step = 0;
    Vec3 T;
    if (line.empty() || line[0] == '#') continue;
    if (std::sscanf(line.c_str(), "%lld %lf %lf %lf", &step, &T.x, &T.y, &T.z) == 4) r.torque_Nm = dot(T, u);  // the particles' torque on the screw about the axis, as Augur's shaft_torque_dem_Nm
  }
  r.ok = true;
  return r;
}

// the two-body checks of this case's laws: perlite on perlite and on steel (the wall material)
TwoBodyMaterial two_body_material(const app::Scenario& sc) {
  TwoBodyMaterial m;
  m.model = sc.model;
  m.particle_material = sc.model.inlets[0].material;
  m.wall_material = sc.model.walls[0].material;
  m.diameter_m = sc.model.inlets[0].size.diameter_m;
  m.types = sc.model.materials.size();
  m.particle_type = m.particle_material + 1;
  m.wall_type = m.wall_material + 1;
  m.liggghts_properties = liggghts_materials(sc.model.materials, sc.model.contact.rolling == "cdt");
  m.liggghts_model = liggghts_model(sc);
  return m;
}

std::vector<TwoBody> two_body_cases(const TwoBodyMaterial& m) {
  // 400 steps of 1e-4 s: the contacts last about 10 steps, and the spheres stay inside the 0.1 m box
  std::vector<TwoBody> c = standard_two_body_cases(m.diameter_m);
  // rolling without slip on the steel, 0.4 m/s: CDT decelerates it by 5/7 mu_r g
  const double r = 0.5 * m.diameter_m, v0 = 0.4;
  TwoBody roll{"rolling on the steel mesh, 0.4 m/s, 0.15 s: v_x (m/s)", {{0.01, 0.05, 0.01 + r}}, {{v0, 0, 0}},
               {{0, v0 / r, 0}}, true, 1500, TwoBody::Figure::rolling_speed, {0, 0, -9.81}};
  c.push_back(roll);
  return c;
}

}  // namespace

int perlite_command(const std::vector<std::string>& args) {
  Options o;
  const int pr = parse(args, o);
  if (pr == -1) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (pr != 0) return 2;
  if (!o.skip_liggghts && !program_available(o.liggghts)) {
    std::fprintf(stderr, "augur bench perlite: LIGGGHTS ('%s') not found; install it (Debian: apt-get install liggghts), "
                         "give --liggghts PATH, or run with --skip-liggghts\n", o.liggghts.c_str());
    return 1;
  }
  app::Scenario sc;
  try {
    sc = app::load_scenario(o.scenario);
    check_case(sc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench perlite: %s\n", e.what());
    return 2;
  }
  std::ostringstream md;
  auto out = [&](const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    md << s;
  };
  out("## perlite screw: " + o.scenario + ", timed from " + fmt("%.3g", o.t0_s) + " to " + fmt("%.3g", o.t1_s) +
      " s, dt " + fmt("%.3g", sc.model.dt_s * 1e6) + " us\n\n");
  if (!o.skip_liggghts) {
    out("two-body checks (the scenario's materials and contact law, no gravity but for the rolling check):\n\n"
        "| test | Augur | LIGGGHTS |\n|---|---:|---:|\n");
    const TwoBodyMaterial mat = two_body_material(sc);
    int k = 0;
    for (const TwoBody& tb : two_body_cases(mat)) {
      const std::string keep = o.keep_dir.empty() ? "" : o.keep_dir + "/twobody" + std::to_string(k++);
      out("| " + tb.name + " | " + two_body_figure(tb, two_body_augur(mat, tb)) + " | " +
          two_body_figure(tb, two_body_liggghts(mat, tb, o.liggghts, keep)) + " |\n");
    }
    out("\n");
  }
  WorkDir dir(o.keep_dir.empty() ? "" : o.keep_dir + "/augur", "perlite-augur");
  if (!dir.ok()) {
    std::fprintf(stderr, "augur bench perlite: cannot create a working folder\n");
    return 1;
  }
  const std::string load0 = load_average();
  AugurRun a0, a1;
  LiggghtsRun l;
  bool same = true;
  try {
    for (int rep = 0; rep < o.repeat; ++rep) {
      const AugurRun r0 = run_augur(o, o.t0_s, dir.file("to_start"));
      const AugurRun r1 = run_augur(o, o.t1_s, dir.file("to_end"));
      if (rep == 0) a0 = r0, a1 = r1;
      else {
        same = same && r1.hash == a1.hash;
        // the window's cost: the fastest difference
        if (r1.wall_s - r0.wall_s < a1.wall_s - a0.wall_s) a0.wall_s = r0.wall_s, a1.wall_s = r1.wall_s;
        if (r1.cpu_s - r0.cpu_s < a1.cpu_s - a0.cpu_s) a0.cpu_s = r0.cpu_s, a1.cpu_s = r1.cpu_s;
      }
      if (o.skip_liggghts) continue;
      const dem::State s0 = app::read_checkpoint(dir.file("to_start") + "/checkpoint.bin");
      const double rpm = Window{}.mean(a1.series, "shaft_speed_rpm", o.t0_s, o.t1_s);
      const LiggghtsRun rl = run_liggghts(o, sc, s0, rpm, o.keep_dir.empty() ? "" : o.keep_dir + "/liggghts");
      if (!rl.ok) throw std::runtime_error(rl.error);
      if (rep == 0 || rl.loop_s < l.loop_s) l = rl;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench perlite: %s\n", e.what());
    return 1;
  }
  const std::string load1 = load_average();
  const Window w = window(a1.series, o.t0_s, o.t1_s);
  const double a_wall = a1.wall_s - a0.wall_s, a_cpu = a1.cpu_s - a0.cpu_s;
  const double a_rate = w.particle_steps / a_wall, a_cpu_rate = w.particle_steps / a_cpu;
  const double rpm = w.mean(a1.series, "shaft_speed_rpm", o.t0_s, o.t1_s);
  const double a_torque = w.mean(a1.series, "shaft_torque_dem_Nm", o.t0_s, o.t1_s);
  const double a_flow = (column_at(a1.series, "mass_discharged_kg", o.t1_s) - column_at(a1.series, "mass_discharged_kg", o.t0_s)) /
                        (o.t1_s - o.t0_s);
  const double m_p = sc.model.materials.material(sc.model.inlets[0].material).density_kg_m3 * 4.0 / 3.0 * M_PI *
                     std::pow(0.5 * sc.model.inlets[0].size.diameter_m, 3);
  out("fastest of " + std::to_string(o.repeat) + " rounds; load average before: " + load0 + ", after: " + load1 + "\n" +
      machine_line() + "\n\n");
  out("| code | threads | particle-steps/s | by CPU time | mean particles | discharged (kg/s) | drive torque (N m) | screw (rpm) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|\n");
  out("| Augur (coupled drive, output) | " + std::to_string(o.threads) + " | " + mps(a_rate) + " | " + mps(a_cpu_rate) + " | " +
      fmt("%.0f", w.mean_particles) + " | " + fmt("%.3f", a_flow) + " | " + fmt("%.3f", a_torque) + " | " +
      fmt("%.2f", rpm) + " |\n");
  if (!o.skip_liggghts) {
    const double l_rate = l.particle_steps / l.loop_s, l_cpu_rate = l.particle_steps / std::max(1e-9, l.cpu_s);
    const double l_flow = m_p * static_cast<double>(l.inserted - (l.n_end - l.n_start)) / (o.t1_s - o.t0_s);
    out("| LIGGGHTS 3.8 (prescribed speed) | 1 | " + mps(l_rate) + " | " + mps(l_cpu_rate) + " | " +
        fmt("%.0f", l.mean_particles) + " | " + fmt("%.3f", l_flow) + " | " + fmt("%.3f", l.torque_Nm) + " | " +
        fmt("%.2f", rpm) + " |\n");
    out("| Augur / LIGGGHTS | | " + fmt("%.2f x", a_rate / l_rate) + " | " + fmt("%.2f x", a_cpu_rate / l_cpu_rate) +
        " | | " + fmt("%+.1f %%", 100 * (a_flow - l_flow) / l_flow) + " | " +
        fmt("%+.1f %%", 100 * (a_torque - l.torque_Nm) / l.torque_Nm) + " | |\n");
    out("\nLIGGGHTS: " + std::to_string(l.steps) + " steps, " + std::to_string(l.list_builds) + " list builds, " +
        std::to_string(l.inserted) + " particles inserted\n");
  }
  out("\nAugur: the window is the difference of two runs, to " + fmt("%g", o.t0_s) + " s (" + fmt("%.2f", a0.wall_s) +
      " s, CPU " + fmt("%.2f", a0.cpu_s) + " s) and to " + fmt("%g", o.t1_s) + " s (" + fmt("%.2f", a1.wall_s) + " s, CPU " +
      fmt("%.2f", a1.cpu_s) + " s); " + std::to_string(a1.list_builds) + " list builds in all, state hash " + a1.hash +
      (o.repeat > 1 ? (same ? " (identical in every round)" : " (DIFFERS between rounds)") : "") + "\n");
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << md.str();
    if (!f) {
      std::fprintf(stderr, "augur bench perlite: cannot write %s\n", o.out.c_str());
      return 1;
    }
  }
  return o.repeat > 1 && !same ? 3 : 0;  // the rounds' hashes differ: exit 3 (kHelp)
}

}  // namespace augur::bench
