// `augur bench settle`: the settle case in Augur and in LAMMPS, side by side.
//
//   1. Augur, 1 thread: fill, time the dilute phase and the dense phase
//   2. LAMMPS (`lmp`, pair granular) from the very same initial positions and
//      velocities, the same split into two `run` commands; "Loop time" per phase
//   3. the solid fraction of both final beds, by bench::solid_fraction
//   4. Augur with 2 threads: the same case, speed-up per phase
//   5. scaling: the settled bed tiled over wider boxes (N ~ 1e3 .. 1e6), each in
//      a fresh child process: time per particle-step and peak memory per particle
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "bench/settle_case.hpp"
#include "dem/simulation.hpp"

namespace augur::bench {

namespace {

struct Options {
  std::int64_t steps = -1, dilute_steps = -1;  // -1: the case's
  std::int64_t count = 4096;
  double friction = -1;              // -1: the case's
  int threads = 2;                   // second Augur run (speed-up); 1 skips it
  std::vector<std::int64_t> n_list{1000, 10000, 100000, 1000000};
  std::int64_t scaling_steps = 1000;  // (a third of it from 5e5 particles on)
  int repeat = 2;                      // rounds of every run; the fastest counts
  bool skip_lammps = false;
  bool energy_tally = false;
  std::string lmp = "lmp";
  std::string out;
  std::string keep_dir;               // keep the LAMMPS files here
  std::uint64_t seed = 0;
};

const char* kHelp =
    "usage: augur bench settle [options]\n"
    "\n"
    "The settle case (4096 spheres d = 2 mm, rho = 250 kg/m3, E = 5 MPa, nu = 0.3, e = 0.5, mu = 0.5,\n"
    "released from a jittered lattice into a closed 40 x 40 x 40 mm box, dt = 7.5 us, 33 334 steps,\n"
    "skin 0.4 mm) in Augur and in LAMMPS (pair granular); particle-steps per second in the dilute and\n"
    "the dense phase, final solid fractions, ratios; then cost and memory per particle against N and\n"
    "the 2-thread speed-up.\n"
    "\n"
    "options:\n"
    "  --steps N           total steps (33334)\n"
    "  --dilute-steps N    steps of the dilute phase (8334); the rest is the dense phase\n"
    "  --count N           particles of the comparison case (4096)\n"
    "  --friction MU       sliding friction, particle-particle and particle-wall (0.5)\n"
    "  --threads N         thread count of the speed-up run (2; 1 skips it)\n"
    "  --n-list A,B,..     particle counts of the scaling table (1000,10000,100000,1000000; 'none' skips)\n"
    "  --scaling-steps N   steps timed per scaling run (1000; a third of it from 5e5 particles on)\n"
    "  --repeat R          rounds of every run (Augur, LAMMPS, each scaling N); the fastest counts (2)\n"
    "  --seed S            random seed of the fill\n"
    "  --skip-lammps       Augur only\n"
    "  --energy-tally      Augur tallies the contact dissipation (the energy balance's kernel)\n"
    "  --lmp PATH          the LAMMPS binary (lmp)\n"
    "  --keep DIR          write the LAMMPS input, data, log and dump into DIR and keep them\n"
    "  --out FILE.md       also write the tables as Markdown\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 every goal met (the solid fractions within 1 % of LAMMPS's, the state hashes the same\n"
    "in every round); 3 the runs completed but a goal is missed (the line saying DIFFER names it); 1 a run\n"
    "failed; 2 bad options.\n";

// returns 0 ok, 2 bad, -1 help
int parse(const std::vector<std::string>& args, Options& o) {
  ArgReader r(args, "augur bench settle");
  while (r.next()) {
    if (r.help()) return -1;
    bool ok = true;
    if (r.is("--steps")) ok = r.integer(o.steps, 1);
    else if (r.is("--dilute-steps")) ok = r.integer(o.dilute_steps, 0);
    else if (r.is("--count")) ok = r.integer(o.count, 1);
    else if (r.is("--friction")) ok = r.number(o.friction, 0, 10);
    else if (r.is("--threads")) ok = r.integer(o.threads, 1);
    else if (r.is("--scaling-steps")) ok = r.integer(o.scaling_steps, 1);
    else if (r.is("--repeat")) ok = r.integer(o.repeat, 1);
    else if (r.is("--seed")) ok = r.seed(o.seed);
    else if (r.is("--skip-lammps")) o.skip_lammps = true;
    else if (r.is("--energy-tally")) o.energy_tally = true;
    else if (r.is("--lmp")) ok = r.text(o.lmp);
    else if (r.is("--keep")) ok = r.text(o.keep_dir);
    else if (r.is("--out")) ok = r.text(o.out);
    else if (r.is("--n-list")) ok = r.integers(o.n_list, 1, "none");
    else return r.unknown();
    if (!ok) return 2;
  }
  return 0;
}

// ---- memory ----

long status_kib(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  return -1;
}

template <class T>
double bytes_of(const std::vector<T>& v) { return static_cast<double>(v.capacity() * sizeof(T)); }

// bytes held by the state's arrays (particles, lists, history)
double state_bytes(const dem::State& s) {
  double b = 0;
  const_cast<dem::Particles&>(s.particles).for_each_field([&](const char*, const auto& f) { b += bytes_of(f); });
  b += bytes_of(s.pairs.offset) + bytes_of(s.pairs.j) + bytes_of(s.pairs.xi) + bytes_of(s.pairs.m_roll) + bytes_of(s.pairs.cohesion);
  const dem::WallList& W = s.wall_contacts;
  b += bytes_of(W.offset) + bytes_of(W.wall) + bytes_of(W.feature) + bytes_of(W.active) + bytes_of(W.xi) +
       bytes_of(W.m_roll) + bytes_of(W.cohesion);
  return b;
}

// ---- Augur ----

struct PhaseTimes {
  double dilute_s = 0, dense_s = 0;          // wall time
  double dilute_cpu_s = 0, dense_cpu_s = 0;  // CPU time
  std::int64_t dilute_steps = 0, dense_steps = 0;
  std::int64_t n = 0;
  double solid_fraction = 0;
  std::int64_t list_builds = 0, contacts = 0;
  std::uint64_t hash = 0;
  double dilute_rate() const { return dilute_s > 0 ? static_cast<double>(n * dilute_steps) / dilute_s : 0; }
  double dense_rate() const { return dense_s > 0 ? static_cast<double>(n * dense_steps) / dense_s : 0; }
  double dilute_cpu_rate() const { return dilute_cpu_s > 0 ? static_cast<double>(n * dilute_steps) / dilute_cpu_s : 0; }
  double dense_cpu_rate() const { return dense_cpu_s > 0 ? static_cast<double>(n * dense_steps) / dense_cpu_s : 0; }
};

struct Initial {
  std::vector<Vec3> x, v;
};

PhaseTimes run_augur(const SettleCase& c, int threads, Initial* initial, std::vector<Vec3>* final_x) {
  dem::Simulation sim(settle_model(c), c.seed);
  sim.fill(settle_fill(c));
  if (initial) {
    initial->x = sim.state().particles.x;
    initial->v = sim.state().particles.v;
  }
  sim.set_threads(threads);
  sim.refresh_forces();  // set-up (first lists and forces), untimed as in LAMMPS
  PhaseTimes t;
  t.n = static_cast<std::int64_t>(sim.state().particles.size());
  t.dilute_steps = std::min(c.dilute_steps, c.steps);
  t.dense_steps = c.steps - t.dilute_steps;
  auto t0 = Clock::now();
  double c0 = cpu_seconds();
  sim.run(t.dilute_steps);
  t.dilute_s = seconds_since(t0);
  t.dilute_cpu_s = cpu_seconds() - c0;
  c0 = cpu_seconds();
  t0 = Clock::now();
  sim.run(t.dense_steps);
  t.dense_s = seconds_since(t0);
  t.dense_cpu_s = cpu_seconds() - c0;
  t.solid_fraction = solid_fraction(c, sim.state().particles.x);
  t.list_builds = sim.state().list_builds;
  t.contacts = sim.report().pair_contacts;
  t.hash = sim.state_hash();
  if (final_x) *final_x = sim.state().particles.x;
  return t;
}

// ---- LAMMPS ----

struct LammpsResult {
  bool ok = false;
  std::string error;
  PhaseTimes t;
};

// The LAMMPS input for the case: the pair style and the walls get the material
// numbers (bench::lammps_granular, with the traps of this build)
std::string lammps_input(const SettleCase& c, const LammpsGranular& g) {
  const double L = c.side_m(), H = c.height_m;
  std::ostringstream s;
  s.precision(10);
  s << "# settle benchmark, generated by augur bench settle\n"
    << "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
    << "read_data data.settle\n"
    << "neighbor " << c.skin_m << " bin\nneigh_modify delay 0 every 1 check yes\n"
    << "pair_style granular\n"
    << "pair_coeff * * " << g.pair << "\n";
  const char* planes[3][2] = {{"wx", "xplane"}, {"wy", "yplane"}, {"wz", "zplane"}};
  const double hi[3] = {L, L, H};
  for (int d = 0; d < 3; ++d)
    s << "fix " << planes[d][0] << " all wall/gran granular " << g.wall << " " << planes[d][1] << " 0.0 " << hi[d] << "\n";
  s << "fix integ all nve/sphere\n"
    << "fix grav all gravity 9.81 vector 0 0 -1\n"
    << "timestep " << c.dt_s << "\n"
    << "thermo 5000\n"
    << "run " << std::min(c.dilute_steps, c.steps) << "\n"
    << "run " << c.steps - std::min(c.dilute_steps, c.steps) << "\n"
    << "write_dump all custom final.dump id x y z modify sort id\n";
  return s.str();
}

void write_data(const std::string& path, const SettleCase& c, const Initial& ini) {
  std::ofstream f(path);
  f.precision(17);
  f << "settle benchmark initial state (augur bench settle)\n\n"
    << ini.x.size() << " atoms\n1 atom types\n\n"
    << "0 " << c.side_m() << " xlo xhi\n0 " << c.side_m() << " ylo yhi\n0 " << c.height_m << " zlo zhi\n\n"
    << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < ini.x.size(); ++i)
    f << i + 1 << " 1 " << c.diameter_m << " " << c.density_kg_m3 << " " << ini.x[i].x << " " << ini.x[i].y << " "
      << ini.x[i].z << "\n";
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < ini.v.size(); ++i)
    f << i + 1 << " " << ini.v[i].x << " " << ini.v[i].y << " " << ini.v[i].z << " 0 0 0\n";
}

LammpsResult run_lammps(const SettleCase& c, const Initial& ini, const Options& o) {
  LammpsResult r;
  const LammpsGranular g = lammps_granular(c.youngs_modulus_Pa, c.poisson_ratio, c.restitution, c.friction);
  if (!g.error.empty()) {
    r.error = g.error;
    return r;
  }
  WorkDir work(o.keep_dir, "settle");
  if (!work.ok()) {
    r.error = "cannot create a working folder for LAMMPS";
    return r;
  }
  const std::filesystem::path dir = work.path();
  write_data((dir / "data.settle").string(), c, ini);
  std::ofstream((dir / "in.settle").string()) << lammps_input(c, g);
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 " + o.lmp +
                          " -in in.settle -log log.lammps -screen none > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  // per-phase loop times
  std::ifstream log((dir / "log.lammps").string());
  std::string line;
  std::vector<double> loop;
  std::vector<std::int64_t> steps;
  std::vector<double> cpu_use;  // "% CPU use" after each loop
  std::string last_error;
  while (std::getline(log, line)) {
    double t = 0;
    int procs = 0;
    long long nsteps = 0, natoms = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms", &t, &procs, &nsteps,
                    &natoms) == 4) {
      loop.push_back(t);
      steps.push_back(nsteps);
      r.t.n = natoms;
    }
    double pct = 0;
    if (std::sscanf(line.c_str(), "%lf%% CPU use", &pct) == 1) cpu_use.push_back(pct / 100.0);
    if (line.rfind("ERROR", 0) == 0) last_error = line;
  }
  if (rc != 0 || loop.size() != 2) {
    r.error = "lmp failed (exit " + std::to_string(rc) + ")" + (last_error.empty() ? "" : ": " + last_error) +
              "; see " + (dir / "log.lammps").string();
    work.keep_files();
    return r;
  }
  r.t.dilute_s = loop[0];
  r.t.dense_s = loop[1];
  r.t.dilute_cpu_s = loop[0] * (cpu_use.size() == 2 ? cpu_use[0] : 1.0);
  r.t.dense_cpu_s = loop[1] * (cpu_use.size() == 2 ? cpu_use[1] : 1.0);
  r.t.dilute_steps = steps[0];
  r.t.dense_steps = steps[1];
  // final positions
  std::ifstream dump((dir / "final.dump").string());
  std::vector<Vec3> x;
  bool atoms = false;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) { atoms = true; continue; }
    if (!atoms) continue;
    long long id = 0;
    Vec3 p;
    if (std::sscanf(line.c_str(), "%lld %lf %lf %lf", &id, &p.x, &p.y, &p.z) == 4) x.push_back(p);
  }
  if (static_cast<std::int64_t>(x.size()) != r.t.n) {
    r.error = "could not read the final positions from " + (dir / "final.dump").string();
    work.keep_files();
    return r;
  }
  r.t.solid_fraction = solid_fraction(c, x);
  r.ok = true;
  return r;
}

// ---- scaling: the settled bed tiled over a wider box, in a child process ----

struct ScalingRow {
  std::int64_t n_target = 0, n = 0, steps = 0;
  double ns_per_particle_step = 0;
  double cpu_ns_per_particle_step = 0;  // by CPU time
  double peak_bytes_per_particle = 0;   // VmHWM growth of the child / n
  double state_bytes_per_particle = 0;  // arrays of the state / n
  std::int64_t contacts = 0;
  bool ok = false;
};

// Tiles the settled bed `bed` (box side c.side_m()) over a square box of side
// L: the positions repeat with period c.side_m(); particles whose centre is
// closer than a radius to the new side walls are dropped.
std::vector<Vec3> tile_bed(const SettleCase& c, const std::vector<Vec3>& bed, double L) {
  const double p = c.side_m(), r = 0.5 * c.diameter_m;
  const int k = static_cast<int>(std::ceil(L / p));
  std::vector<Vec3> out;
  for (int ty = 0; ty < k; ++ty)
    for (int tx = 0; tx < k; ++tx)
      for (const Vec3& x : bed) {
        const Vec3 q{x.x + tx * p, x.y + ty * p, x.z};
        if (q.x > L - r || q.y > L - r) continue;
        out.push_back(q);
      }
  return out;
}

ScalingRow scaling_child(const SettleCase& base, const std::vector<Vec3>& bed, std::int64_t n_target,
                         std::int64_t steps) {
  // reset the peak resident size to the current one (Linux >= 4.0)
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  const long rss0 = status_kib("VmRSS:");
  SettleCase c = base;
  c.count = n_target;
  const double L = base.side_m() * std::sqrt(static_cast<double>(n_target) / static_cast<double>(bed.size()));
  dem::Model m = settle_model(c);
  // settle_model sized the box by the lattice; resize it to L
  m.domain.hi = {L, L, c.height_m};
  m.walls[1] = dem::Wall::plane("x+", {L, 0, 0}, {-1, 0, 0}, 0);
  m.walls[3] = dem::Wall::plane("y+", {0, L, 0}, {0, -1, 0}, 0);
  dem::Simulation sim(std::move(m), c.seed);
  for (const Vec3& x : tile_bed(base, bed, L)) sim.add_particle(0, 0.5 * c.diameter_m, x);
  sim.set_threads(1);
  sim.refresh_forces();
  sim.run(10);  // warm up
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  sim.run(steps);
  const double s = seconds_since(t0);
  const double cs = cpu_seconds() - c0;
  ScalingRow row;
  row.n_target = n_target;
  row.n = static_cast<std::int64_t>(sim.state().particles.size());
  row.steps = steps;
  row.ns_per_particle_step = 1e9 * s / static_cast<double>(row.n * steps);
  row.cpu_ns_per_particle_step = 1e9 * cs / static_cast<double>(row.n * steps);
  const long hwm = status_kib("VmHWM:");
  row.peak_bytes_per_particle = 1024.0 * static_cast<double>(hwm - rss0) / static_cast<double>(row.n);
  row.state_bytes_per_particle = state_bytes(sim.state()) / static_cast<double>(row.n);
  row.contacts = sim.report().pair_contacts;
  row.ok = true;
  return row;
}

ScalingRow scaling_run(const SettleCase& base, const std::vector<Vec3>& bed, std::int64_t n_target,
                       std::int64_t steps) {
  std::fflush(stdout);
  std::fflush(stderr);
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    close(fd[0]);
    ScalingRow row;
    try {
      row = scaling_child(base, bed, n_target, steps);
    } catch (...) {
      row.ok = false;
    }
    const ssize_t w = write(fd[1], &row, sizeof row);
    _exit(w == static_cast<ssize_t>(sizeof row) ? 0 : 1);
  }
  close(fd[1]);
  ScalingRow row;
  std::size_t got = 0;
  auto* p = reinterpret_cast<char*>(&row);
  while (got < sizeof row) {
    const ssize_t k = read(fd[0], p + got, sizeof row - got);
    if (k <= 0) break;
    got += static_cast<std::size_t>(k);
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof row) return {};
  return row;
}

}  // namespace

int settle_command(const std::vector<std::string>& args) {
  Options o;
  const int pr = parse(args, o);
  if (pr == -1) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (pr != 0) return 2;
  SettleCase c;
  c.count = o.count;
  if (o.friction >= 0) c.friction = o.friction;
  if (o.steps > 0) c.steps = o.steps;
  if (o.dilute_steps >= 0) c.dilute_steps = o.dilute_steps;
  if (o.steps > 0 && o.dilute_steps < 0) c.dilute_steps = c.steps / 4;
  c.dilute_steps = std::min(c.dilute_steps, c.steps);
  if (o.seed) c.seed = o.seed;
  c.energy_tally = o.energy_tally;
  if (!o.skip_lammps && !program_available(o.lmp)) {
    std::fprintf(stderr, "augur bench settle: LAMMPS ('%s') not found; install it (Debian: apt-get install lammps), "
                         "give --lmp PATH, or run with --skip-lammps\n", o.lmp.c_str());
    return 1;
  }

  std::ostringstream md;
  auto out = [&](const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    md << s;
  };
  out("## settle: " + std::to_string(c.count) + " spheres, " + std::to_string(c.steps) + " steps (dilute " +
      std::to_string(c.dilute_steps) + ", dense " + std::to_string(c.steps - c.dilute_steps) + "), dt " +
      fmt("%.3g", c.dt_s * 1e6) + " us, box " + fmt("%.1f", c.side_m() * 1e3) + " x " +
      fmt("%.1f", c.side_m() * 1e3) + " x " + fmt("%.1f", c.height_m * 1e3) + " mm\n\n");

  // each round runs Augur (1 thread), LAMMPS and Augur (N threads) in turn, so
  // all see the same machine; the fastest time of each phase counts
  Initial ini;
  std::vector<Vec3> bed;
  PhaseTimes a1, a2;
  LammpsResult lm;
  bool same1 = true, same2 = true;  // state hashes of the repeats agree (determinism)
  auto keep_best = [](PhaseTimes& best, const PhaseTimes& t) {
    best.dilute_s = std::min(best.dilute_s, t.dilute_s);
    best.dense_s = std::min(best.dense_s, t.dense_s);
    best.dilute_cpu_s = std::min(best.dilute_cpu_s, t.dilute_cpu_s);
    best.dense_cpu_s = std::min(best.dense_cpu_s, t.dense_cpu_s);
  };
  char load0[128] = "";
  { std::ifstream("/proc/loadavg").getline(load0, sizeof load0); }
  for (int rep = 0; rep < o.repeat; ++rep) {
    try {
      const PhaseTimes t = run_augur(c, 1, rep == 0 ? &ini : nullptr, rep == 0 ? &bed : nullptr);
      if (rep == 0) a1 = t;
      else { same1 = same1 && t.hash == a1.hash; keep_best(a1, t); }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "augur bench settle: Augur run failed: %s\n", e.what());
      return 1;
    }
    if (!o.skip_lammps) {
      const LammpsResult r = run_lammps(c, ini, o);
      if (!r.ok) {
        std::fprintf(stderr, "augur bench settle: %s\n", r.error.c_str());
        return 1;
      }
      if (rep == 0) lm = r;
      else keep_best(lm.t, r.t);
    }
    if (o.threads > 1) {
      try {
        const PhaseTimes t = run_augur(c, o.threads, nullptr, nullptr);
        if (rep == 0) a2 = t;
        else { same2 = same2 && t.hash == a2.hash; keep_best(a2, t); }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "augur bench settle: Augur run failed: %s\n", e.what());
        return 1;
      }
    }
  }
  char load1[128] = "";
  { std::ifstream("/proc/loadavg").getline(load1, sizeof load1); }
  out("fastest of " + std::to_string(o.repeat) + " rounds; load average before: " + load0 + ", after: " + load1 +
      "\n" + machine_line() + "\n\n");
  out("| code (1 thread) | dilute p-steps/s | dense p-steps/s | solid fraction | dilute, by CPU time | dense, by CPU time |\n"
      "|---|---:|---:|---:|---:|---:|\n");
  out("| Augur | " + mps(a1.dilute_rate()) + " | " + mps(a1.dense_rate()) + " | " + fmt("%.4f", a1.solid_fraction) +
      " | " + mps(a1.dilute_cpu_rate()) + " | " + mps(a1.dense_cpu_rate()) + " |\n");
  if (!o.skip_lammps) {
    out("| LAMMPS granular | " + mps(lm.t.dilute_rate()) + " | " + mps(lm.t.dense_rate()) + " | " +
        fmt("%.4f", lm.t.solid_fraction) + " | " + mps(lm.t.dilute_cpu_rate()) + " | " + mps(lm.t.dense_cpu_rate()) +
        " |\n");
    out("| Augur / LAMMPS | " + fmt("%.2f x", a1.dilute_rate() / lm.t.dilute_rate()) + " | " +
        fmt("%.2f x", a1.dense_rate() / lm.t.dense_rate()) + " | " +
        fmt("%+.2f %%", 100.0 * (a1.solid_fraction - lm.t.solid_fraction) / lm.t.solid_fraction) + " | " +
        fmt("%.2f x", a1.dilute_cpu_rate() / lm.t.dilute_cpu_rate()) + " | " +
        fmt("%.2f x", a1.dense_cpu_rate() / lm.t.dense_cpu_rate()) + " |\n");
  }
  bool missed = o.repeat > 1 && (!same1 || (o.threads > 1 && !same2));  // exit 3 (kHelp)
  {
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(a1.hash));
    out("\nAugur: " + std::to_string(a1.list_builds) + " list builds, " + std::to_string(a1.contacts) +
        " pair contacts at the end, energy tally " + (c.energy_tally ? "on" : "off") + ", state hash " + hash +
        (o.repeat > 1 ? (same1 ? " (identical in every round)" : " (DIFFERS between rounds)") : "") + "\n");
  }
  if (!o.skip_lammps) {
    const double dphi = std::fabs(a1.solid_fraction - lm.t.solid_fraction) / lm.t.solid_fraction;
    missed = missed || !(dphi <= 0.01);  // a NaN misses too
    out("solid fractions " + std::string(dphi <= 0.01 ? "agree" : "DIFFER") + " within 1 %: " +
        fmt("%.2f %%", 100 * dphi) + "\n");
  }

  if (o.threads > 1) {
    out("\n| Augur threads | dilute p-steps/s | dense p-steps/s | solid fraction |\n|---|---:|---:|---:|\n");
    out("| 1 | " + mps(a1.dilute_rate()) + " | " + mps(a1.dense_rate()) + " | " + fmt("%.4f", a1.solid_fraction) + " |\n");
    out("| " + std::to_string(o.threads) + " | " + mps(a2.dilute_rate()) + " | " + mps(a2.dense_rate()) + " | " +
        fmt("%.4f", a2.solid_fraction) + " |\n");
    out("| speed-up | " + fmt("%.2f x", a2.dilute_rate() / a1.dilute_rate()) + " | " +
        fmt("%.2f x", a2.dense_rate() / a1.dense_rate()) + " | |\n");
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(a2.hash));
    out(std::string("\n") + std::to_string(o.threads) + " threads: state hash " + hash +
        (o.repeat > 1 ? (same2 ? " (identical in every round)" : " (DIFFERS between rounds)") : "") + "\n");
  }

  if (!o.n_list.empty()) {
    out("\nscaling (1 thread): the settled bed tiled over a " + fmt("%.0f", c.height_m * 1e3) +
        " mm high box widened with N, " + std::to_string(o.scaling_steps) +
        " steps timed (a third of it from 5e5 particles on), each run in a fresh process, the fastest of " +
        std::to_string(o.repeat) + "\n\n"
        "| N | steps | ns / particle-step | ns / particle-step, by CPU time | peak memory B / particle | state arrays B / particle |\n"
        "|---:|---:|---:|---:|---:|---:|\n");
    for (std::int64_t n : o.n_list) {
      const std::int64_t steps = n >= 500000 ? std::max<std::int64_t>(1, o.scaling_steps / 3) : o.scaling_steps;
      ScalingRow r;
      for (int rep = 0; rep < o.repeat; ++rep) {
        const ScalingRow q = scaling_run(c, bed, n, steps);
        if (q.ok && (!r.ok || q.ns_per_particle_step < r.ns_per_particle_step)) {
          const double best_cpu = r.ok ? std::min(r.cpu_ns_per_particle_step, q.cpu_ns_per_particle_step) : q.cpu_ns_per_particle_step;
          r = q;
          r.cpu_ns_per_particle_step = best_cpu;
        } else if (q.ok) {
          r.cpu_ns_per_particle_step = std::min(r.cpu_ns_per_particle_step, q.cpu_ns_per_particle_step);
        }
      }
      if (!r.ok) {
        out("| " + std::to_string(n) + " | failed | | | | |\n");
        continue;
      }
      out("| " + std::to_string(r.n) + " | " + std::to_string(r.steps) + " | " + fmt("%.1f", r.ns_per_particle_step) +
          " | " + fmt("%.1f", r.cpu_ns_per_particle_step) + " | " + fmt("%.0f", r.peak_bytes_per_particle) + " | " + fmt("%.0f", r.state_bytes_per_particle) + " |\n");
    }
  }
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << md.str();
    if (!f) {
      std::fprintf(stderr, "augur bench settle: cannot write %s\n", o.out.c_str());
      return 1;
    }
  }
  return missed ? 3 : 0;
}

}  // namespace augur::bench
