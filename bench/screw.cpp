// `augur bench screw`: the moving-mesh case (bench/screw_case.hpp) in Augur
// and in LIGGGHTS, side by side.
//
//   1. Augur settles the bed round the resting screw (untimed)
//   2. Augur, 1 thread: the screw turns (prescribed rotation, ideal speed
//      source) for `steps` steps from the settled state; timed
//   3. LIGGGHTS from the very same positions and velocities, the same steps
//      (fix move/mesh rotate); its "Loop time"
//   4. physics cross-check: mean torque on the screw over the last window and
//      the shift of the centre of mass along the axis (material conveyed)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "bench/screw_case.hpp"
#include "bench/two_body.hpp"
#include "dem/simulation.hpp"
#include "geometry/mesh_io.hpp"

namespace augur::bench {

namespace {

struct Options {
  ScrewCase c;
  int repeat = 1;                    // rounds; the fastest counts
  bool skip_liggghts = false;
  std::string liggghts = "liggghts";
  std::string keep_dir, out;
  std::string coupling_scenario;     // non-empty: also the coupling-overhead measurement
  double coupling_end_s = 0.6;
  double coupling_feed = 1;           // inlet mass rates scaled by this in the coupling runs
};

const char* kHelp =
    "usage: augur bench screw [options]\n"
    "\n"
    "A parametric screw (D = 60 mm, shaft 24 mm, pitch 60 mm, 0.234 m long, 4 mm triangles) turning\n"
    "at 60 rpm in a closed box, half buried in 4000 settled spheres (d = 5 mm, rho = 1000 kg/m3,\n"
    "E = 5 MPa, nu = 0.3, e = 0.5, mu = 0.5, Hertz-Mindlin), dt = 20 us, 12 500 steps (0.25 s), in Augur\n"
    "(prescribed rotation of the mesh wall) and in LIGGGHTS (fix move/mesh rotate), from the same settled\n"
    "state; particle-steps per second, their ratio, and the mean torque on the screw and the material\n"
    "conveyed by both.  --coupling adds the coupling overhead of the conveyor scenario.\n"
    "\n"
    "options:\n"
    "  --count N            particles (4000)\n"
    "  --steps N            timed steps of the turning screw (12500); the torque is averaged over the last half,\n"
    "                       in 10 blocks (9 when half the steps is no multiple of 10); the torque difference's\n"
    "                       standard error is the spread of the blocks' paired\n"
    "                       differences (which cancels the growth of the torque as the box fills ahead)\n"
    "  --settle-steps N     steps of the untimed settle phase (10000)\n"
    "  --rpm X              screw speed (60)\n"
    "  --repeat R           rounds of both runs; the fastest counts (1)\n"
    "  --seed S             random seed of the fill\n"
    "  --skip-liggghts      Augur only\n"
    "  --energy-tally       Augur tallies the contact dissipation (the energy balance's kernel)\n"
    "  --coulomb-limit total|elastic\n"
    "                       Augur's Coulomb limit (total, LIGGGHTS's xmu |Fn|; elastic: the elastic normal force),\n"
    "                       in the settle phase, the timed run and the two-body checks (total)\n"
    "  --liggghts PATH      the LIGGGHTS binary (liggghts)\n"
    "  --keep DIR           write the LIGGGHTS input, data, mesh and log into DIR and keep them\n"
    "  --coupling FILE.yaml also time FILE (a scenario with a machine section) shortened to --coupling-end,\n"
    "                       coupled to its drive train and with the same wall prescribed (motion: rotate)\n"
    "  --coupling-end S     simulated time of the coupling runs (0.6 s)\n"
    "  --out FILE.md        also write the tables as Markdown\n"
    "  --help               this text\n"
    "\n"
    "exit status: 0 every goal met (the conveyed material within 5 %, the drive torque within 3 % of\n"
    "LIGGGHTS's with a standard error of at most 1 %, the state hash the same in every round); 3 the\n"
    "runs completed but a goal is missed (the line saying DIFFERS or NOT MEASURED names it); 1 a run\n"
    "failed; 2 bad options.\n";

// returns 0 ok, 2 bad, -1 help
int parse(const std::vector<std::string>& args, Options& o) {
  ArgReader r(args, "augur bench screw");
  while (r.next()) {
    if (r.help()) return -1;
    bool ok = true;
    int k = 0;
    if (r.is("--count")) ok = r.integer(o.c.count, 1);
    else if (r.is("--steps")) {
      ok = r.integer(o.c.steps, 2);
      o.c.window_steps = o.c.steps / 2;
    }
    else if (r.is("--settle-steps")) ok = r.integer(o.c.settle_steps, 0);
    else if (r.is("--rpm")) ok = r.positive(o.c.rpm);
    else if (r.is("--repeat")) ok = r.integer(o.repeat, 1);
    else if (r.is("--seed")) ok = r.seed(o.c.seed);
    else if (r.is("--skip-liggghts")) o.skip_liggghts = true;
    else if (r.is("--energy-tally")) o.c.energy_tally = true;
    else if (r.is("--coulomb-limit")) {
      ok = r.choice(k, {"total", "elastic"});
      o.c.coulomb_limit = k == 0 ? dem::CoulombLimit::total : dem::CoulombLimit::elastic;
    }
    else if (r.is("--liggghts")) ok = r.text(o.liggghts);
    else if (r.is("--keep")) ok = r.text(o.keep_dir);
    else if (r.is("--out")) ok = r.text(o.out);
    else if (r.is("--coupling")) ok = r.text(o.coupling_scenario);
    else if (r.is("--coupling-end")) ok = r.positive(o.coupling_end_s);
    else if (r.is("--coupling-feed")) ok = r.positive(o.coupling_feed);
    else return r.unknown();
    if (!ok) return 2;
  }
  return 0;
}

double centre_x(const std::vector<Vec3>& x) {
  double s = 0;
  for (const Vec3& p : x) s += p.x;
  return x.empty() ? 0 : s / static_cast<double>(x.size());
}

// The window's torque from its block means: their mean and standard error (the
// blocks' spread over sqrt(n)).  In a closed box the material piles up ahead of the
// screw and the torque grows over the run, so one code's blocks spread by that trend;
// both codes run the same case, so the blocks' paired differences cancel it, and their
// spread gives the difference's standard error.  (Blocks a tenth of the window each,
// taken as independent: approximate, with a once-a-turn cycle.)
struct BlockMean {
  double mean = std::nan(""), se = std::nan("");
  int blocks = 0;
};

BlockMean block_mean(const std::vector<double>& b) {
  BlockMean m;
  m.blocks = static_cast<int>(b.size());
  if (b.empty()) return m;
  double s = 0, s2 = 0;
  for (double v : b) s += v;
  m.mean = s / static_cast<double>(b.size());
  for (double v : b) s2 += (v - m.mean) * (v - m.mean);
  m.se = b.size() > 1 ? std::sqrt(s2 / static_cast<double>(b.size() - 1) / static_cast<double>(b.size())) : std::nan("");
  return m;
}

// the block ending at step e (a multiple of block_steps()) lies in the window
bool in_window(const ScrewCase& c, std::int64_t e) { return e - c.block_steps() >= c.steps - c.window_steps && e <= c.steps; }

struct Result {
  bool ok = false;
  std::string error;
  std::int64_t n = 0, steps = 0;
  double seconds = 0, cpu_seconds = 0;  // the timed phase
  std::vector<double> torque_blocks_Nm;  // drive torque, -(particles' torque on the screw) . rotation axis, per block
  BlockMean torque_Nm;                   // their mean
  double xcm_shift_m = 0;               // centre of mass along the axis, end - start
  std::int64_t list_builds = 0;
  std::uint64_t hash = 0;
  double rate() const { return seconds > 0 ? static_cast<double>(n * steps) / seconds : 0; }
  double cpu_rate() const { return cpu_seconds > 0 ? static_cast<double>(n * steps) / cpu_seconds : 0; }
};

}  // namespace

ScrewStart settle_screw_bed(const ScrewCase& c) {
  dem::Simulation sim(screw_model(c, false), c.seed);
  sim.fill(screw_fill(c));
  sim.run(c.settle_steps);
  const dem::Particles& P = sim.state().particles;
  return {P.x, P.v, P.omega};
}

namespace {

Result run_augur(const ScrewCase& c, const ScrewStart& s) {
  Result r;
  dem::Simulation sim(screw_model(c, true), c.seed);
  for (std::size_t i = 0; i < s.x.size(); ++i) sim.add_particle(0, 0.5 * c.diameter_m, s.x[i], s.v[i], s.w[i]);
  sim.set_threads(1);
  sim.refresh_forces();  // set-up (first lists and forces), untimed as in LIGGGHTS
  const std::size_t screw = sim.model().walls.size() - 1;
  const Vec3 u = c.rotation_axis();
  const double x0 = centre_x(sim.state().particles.x);
  const std::int64_t B = c.block_steps();
  std::vector<double> blocks;
  double block = 0;
  const double c0 = cpu_seconds();
  const auto t0 = Clock::now();
  for (std::int64_t k = 0; k < c.steps; ++k) {
    sim.step();
    block -= dot(sim.report().wall_loads[screw].torque_Nm, u);
    if ((k + 1) % B == 0) {
      if (in_window(c, k + 1)) blocks.push_back(block / static_cast<double>(B));
      block = 0;
    }
  }
  r.seconds = seconds_since(t0);
  r.cpu_seconds = cpu_seconds() - c0;
  r.n = static_cast<std::int64_t>(sim.state().particles.size());
  r.steps = c.steps;
  r.torque_blocks_Nm = blocks;
  r.torque_Nm = block_mean(blocks);
  r.xcm_shift_m = centre_x(sim.state().particles.x) - x0;
  r.list_builds = sim.state().list_builds;
  r.hash = sim.state_hash();
  r.ok = true;
  return r;
}

Result run_liggghts(const ScrewCase& c, const ScrewStart& s, const Options& o) {
  Result r;
  WorkDir dir(o.keep_dir, "screw");
  if (!dir.ok()) {
    r.error = "cannot create a working folder for LIGGGHTS";
    return r;
  }
  try {
    write_liggghts_case(c, s, dir.path());
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }
  // stdbuf -oL: LIGGGHTS 3.8 loses its error text unless stdout is line-buffered
  const std::string cmd = "cd '" + dir.path() + "' && OMP_NUM_THREADS=1 stdbuf -oL " + o.liggghts +
                          " -in in.screw -log log.liggghts > screen.txt 2>&1";
  // LIGGGHTS prints no "% CPU use": its share of a core is taken over the whole process
  const double cpu0 = children_cpu_seconds();
  const auto t0 = Clock::now();
  const int rc = std::system(cmd.c_str());
  const double cpu_use = std::min(1.0, (children_cpu_seconds() - cpu0) / std::max(1e-9, seconds_since(t0)));
  std::ifstream log(dir.file("screen.txt"));
  std::string line, last_error;
  std::vector<double> xcm;
  bool looped = false;
  while (std::getline(log, line)) {
    double t = 0, v = 0;
    int procs = 0;
    long long nsteps = 0, natoms = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms", &t, &procs, &nsteps,
                    &natoms) == 4) {
      r.seconds = t;
      r.steps = nsteps;
      r.n = natoms;
      looped = true;
    }
    if (std::sscanf(line.c_str(), "AUGUR_XCM %lf", &v) == 1) xcm.push_back(v);
    long long builds = 0;
    if (std::sscanf(line.c_str(), "Neighbor list builds = %lld", &builds) == 1) r.list_builds = builds;
    if (line.find("ERROR") != std::string::npos) last_error = line;
  }
  // torque.txt: comment lines, then "step Tx Ty Tz", the mean of the block ending at that step
  std::ifstream tq(dir.file("torque.txt"));
  std::vector<double> blocks;
  bool have_t = false;  // a torque line at all (none: LIGGGHTS failed)
  while (std::getline(tq, line)) {
    long long step = 0;
    Vec3 T;
    if (line.empty() || line[0] == '#') continue;
    if (std::sscanf(line.c_str(), "%lld %lf %lf %lf", &step, &T.x, &T.y, &T.z) != 4) continue;
    have_t = true;
    if (in_window(c, step)) blocks.push_back(-dot(T, c.rotation_axis()));
  }
  if (rc != 0 || !looped || xcm.size() != 2 || !have_t) {
    r.error = "liggghts failed (exit " + std::to_string(rc) + ")" + (last_error.empty() ? "" : ": " + last_error) +
              (o.keep_dir.empty() ? "; rerun with --keep DIR to keep its files" : "; see " + dir.file("screen.txt"));
    return r;
  }
  r.cpu_seconds = r.seconds * cpu_use;
  r.torque_blocks_Nm = blocks;
  r.torque_Nm = block_mean(blocks);
  r.xcm_shift_m = xcm[1] - xcm[0];
  r.ok = true;
  return r;
}

// ---- two-body checks: the contact laws of both codes, before trusting the comparison ----

TwoBodyMaterial two_body_material(const ScrewCase& c) {
  TwoBodyMaterial m;
  m.model = screw_model(c, false);
  m.diameter_m = c.diameter_m;
  std::ostringstream s;
  s.precision(10);
  s << "fix m1 all property/global youngsModulus peratomtype " << c.youngs_modulus_Pa << "\n"
    << "fix m2 all property/global poissonsRatio peratomtype " << c.poisson_ratio << "\n"
    << "fix m3 all property/global coefficientRestitution peratomtypepair 1 " << c.restitution << "\n"
    << "fix m4 all property/global coefficientFriction peratomtypepair 1 " << c.friction << "\n";
  m.liggghts_properties = s.str();
  m.liggghts_model = "model hertz tangential history";
  return m;
}

void keep_fastest(Result& best, const Result& r) {
  best.seconds = std::min(best.seconds, r.seconds);
  best.cpu_seconds = std::min(best.cpu_seconds, r.cpu_seconds);
}

}  // namespace

int screw_command(const std::vector<std::string>& args) {
  Options o;
  const int pr = parse(args, o);
  if (pr == -1) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (pr != 0) return 2;
  const ScrewCase& c = o.c;
  if (!o.skip_liggghts && !program_available(o.liggghts)) {
    std::fprintf(stderr, "augur bench screw: LIGGGHTS ('%s') not found; install it (Debian: apt-get install liggghts), "
                         "give --liggghts PATH, or run with --skip-liggghts\n", o.liggghts.c_str());
    return 1;
  }
  std::ostringstream md;
  auto out = [&](const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    md << s;
  };
  out("## screw: " + std::to_string(c.count) + " spheres d " + fmt("%.3g", c.diameter_m * 1e3) + " mm round a screw D " +
      fmt("%.3g", c.outer_diameter_m * 1e3) + " mm turning at " + fmt("%.4g", c.rpm) + " rpm, dt " +
      fmt("%.3g", c.dt_s * 1e6) + " us, " + std::to_string(c.steps) + " steps timed; Augur coulomb_limit " +
      dem::coulomb_limit_name(c.coulomb_limit) + "\n\n");
  if (!o.skip_liggghts) {
    out("two-body checks (no gravity, dt " + fmt("%.3g", c.dt_s * 1e6) + " us, the case's material):\n\n"
        "| test | Augur | LIGGGHTS |\n|---|---:|---:|\n");
    int k = 0;
    const TwoBodyMaterial mat = two_body_material(c);
    for (const TwoBody& tb : standard_two_body_cases(c.diameter_m)) {
      const std::string keep = o.keep_dir.empty() ? "" : o.keep_dir + "/twobody" + std::to_string(k++);
      out("| " + tb.name + " | " + two_body_figure(tb, two_body_augur(mat, tb)) + " | " +
          two_body_figure(tb, two_body_liggghts(mat, tb, o.liggghts, keep)) + " |\n");
    }
    out("\n");
  }
  ScrewStart start;
  try {
    start = settle_screw_bed(c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench screw: settling the bed failed: %s\n", e.what());
    return 1;
  }
  const std::string load0 = load_average();
  Result a, l;
  bool same = true;
  for (int rep = 0; rep < o.repeat; ++rep) {
    const Result ra = run_augur(c, start);
    if (rep == 0) a = ra;
    else { same = same && ra.hash == a.hash; keep_fastest(a, ra); }
    if (o.skip_liggghts) continue;
    const Result rl = run_liggghts(c, start, o);
    if (!rl.ok) {
      std::fprintf(stderr, "augur bench screw: %s\n", rl.error.c_str());
      return 1;
    }
    if (rep == 0) l = rl;
    else keep_fastest(l, rl);
  }
  const std::string load1 = load_average();
  out("fastest of " + std::to_string(o.repeat) + " rounds; load average before: " + load0 + ", after: " + load1 + "\n" +
      machine_line() + "\n\n");
  out("| code (1 thread) | particle-steps/s | by CPU time | drive torque, last " + fmt("%.3g", static_cast<double>(c.window_steps) * c.dt_s) +
      " s (N m, mean +- the spread of " + std::to_string(a.torque_Nm.blocks) + " blocks' means over sqrt(n)) | centre of mass moved along the axis (mm) |\n|---|---:|---:|---:|---:|\n");
  auto row = [&](const char* name, const Result& r) {
    out(std::string("| ") + name + " | " + mps(r.rate()) + " | " + mps(r.cpu_rate()) + " | " + fmt("%.4f", r.torque_Nm.mean) + " +- " + fmt("%.4f", r.torque_Nm.se) +
        " | " + fmt("%.3f", r.xcm_shift_m * 1e3) + " |\n");
  };
  row("Augur", a);
  // the torque difference and its standard error, from the blocks' paired differences
  const double T_l = l.torque_Nm.mean;
  std::vector<double> diff;
  for (std::size_t b = 0; b < a.torque_blocks_Nm.size() && b < l.torque_blocks_Nm.size(); ++b)
    diff.push_back((a.torque_blocks_Nm[b] - l.torque_blocks_Nm[b]) / std::fabs(T_l));
  const BlockMean d = a.torque_blocks_Nm.size() == l.torque_blocks_Nm.size() ? block_mean(diff) : BlockMean{};
  const double dT = d.mean, dT_se = d.se;
  if (!o.skip_liggghts) {
    row("LIGGGHTS 3.8", l);
    out("| Augur / LIGGGHTS | " + fmt("%.2f x", a.rate() / l.rate()) + " | " + fmt("%.2f x", a.cpu_rate() / l.cpu_rate()) +
        " | " + fmt("%+.1f %%", 100 * dT) + " +- " + fmt("%.1f %%", 100 * dT_se) + " (paired blocks) | " +
        fmt("%+.1f %%", 100 * (a.xcm_shift_m - l.xcm_shift_m) / l.xcm_shift_m) + " |\n");
  }
  bool missed = false;  // a goal or the rounds' reproducibility missed: exit 3 (kHelp)
  if (!o.skip_liggghts) {
    // goals: the conveyed material is set by the flights' kinematics (5 %); the torque,
    // friction at the flights and the shaft, with the physics matched (coulomb_limit
    // total, LIGGGHTS's): 3 % (issue 10 item 3; docs/validation/contact_models.md)
    const double dx = std::fabs(a.xcm_shift_m - l.xcm_shift_m) / std::fabs(l.xcm_shift_m);
    // the torque agrees only where the window measures it to a third of the goal
    const double dt = std::fabs(dT);
    const bool judged = dT_se <= 0.01;
    missed = missed || !(dx <= 0.05) || !(dt <= 0.03) || !judged;  // a NaN (no samples) misses too
    out("\nconveyed material " + std::string(dx <= 0.05 ? "agrees within" : "DIFFERS by more than") + " 5 %: " +
        fmt("%.1f %%", 100 * dx) + "; drive torque " +
        (!judged ? "NOT MEASURED to" : dt <= 0.03 ? "agrees within" : "DIFFERS by more than") + " 3 %: " +
        fmt("%.1f %%", 100 * dt) + " +- " + fmt("%.1f %%", 100 * dT_se) + " (coulomb_limit " +
        dem::coulomb_limit_name(c.coulomb_limit) + "); LIGGGHTS " + std::to_string(l.list_builds) + " list builds\n");
    if (!judged)
      out("the torque's standard error (" + fmt("%.1f %%", 100 * dT_se) +
          ") is above 1 %: this window cannot judge the 3 % goal; a longer run (--steps) narrows it\n");
  }
  missed = missed || (o.repeat > 1 && !same);
  out("\nAugur: " + std::to_string(a.n) + " particles, " + std::to_string(a.list_builds) + " list builds, energy tally " +
      (c.energy_tally ? "on" : "off") + ", state hash " +
      hex_hash(a.hash) + (o.repeat > 1 ? (same ? " (identical in every round)" : " (DIFFERS between rounds)") : "") + "\n");
  if (!o.coupling_scenario.empty()) {
    const int rc = coupling_overhead(o.coupling_scenario, o.coupling_end_s, o.coupling_feed, o.repeat, out);
    if (rc != 0) return rc;
  }
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << md.str();
    if (!f) {
      std::fprintf(stderr, "augur bench screw: cannot write %s\n", o.out.c_str());
      return 1;
    }
  }
  return missed ? 3 : 0;
}

}  // namespace augur::bench
