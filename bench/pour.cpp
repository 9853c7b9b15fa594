// `augur bench pour`: the poured measuring cylinder (bench/pour_case.hpp) in
// Augur and in LAMMPS, side by side, for one or more seeds.
//
//   1. the pour is drawn once per seed: every particle, where and when it
//      appears and how fast it falls (as LAMMPS's `fix pour` would insert it)
//   2. Augur inserts those particles at those steps (Simulation::add_particle)
//   3. LAMMPS (`lmp`, pair granular) creates the same particles at the same
//      steps (`create_atoms single` and `set` between `run` commands)
//   4. both beds measured by bench::measure_pour: bulk density by strike-off
//      at the rim, the interior solid fraction away from walls and top
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "bench/pour_case.hpp"
#include "dem/simulation.hpp"

namespace augur::bench {

namespace {

struct Options {
  PourCase c;
  std::vector<std::uint64_t> seeds{11, 12, 13};
  bool skip_lammps = false;
  bool skip_inlet = false;
  std::string lmp = "lmp";
  std::string keep_dir, out;
};

const char* kHelp =
    "usage: augur bench pour [options]\n"
    "\n"
    "A 1 dm^3 measuring cylinder (R 54.2 mm, rim at 108.4 mm) filled by pouring, in Augur and in LAMMPS\n"
    "(pair granular) from the very same pour: 1400 spheres d = 10 mm, rho 200 kg/m3, E 5 MPa, nu 0.25,\n"
    "e 0.5, mu 0.5, mu_r 0.3 (Augur epsd, LAMMPS rolling sds with the same spring at the bed's typical\n"
    "load, no rolling dashpot in either), inserted as LAMMPS's fix pour inserts them: batches in a\n"
    "cylinder R 35 mm between 250 and 300 mm, one every time a particle takes to fall through it, each\n"
    "particle falling at the speed it would have from the region's top, 0.1 kg/s; dt 25 us; 0.6 s to\n"
    "settle after the last batch.  Prints the bulk density (strike-off at the rim: the particles whose centre\n"
    "is below it; and by volume: each sphere's part below it) and the interior solid fraction of both codes\n"
    "per seed and their means; then the same pour by Augur's own inlet in the same\n"
    "region at the same rate (inlets: in a scenario), with its particles starting at the pour speed and\n"
    "with fall_from_top (each at the speed of a fall from the region's top, as fix pour inserts).\n"
    "\n"
    "options:\n"
    "  --seeds A,B,..       seeds of the pour (11,12,13)\n"
    "  --friction MU        sliding friction, particle-particle and particle-wall (0.5)\n"
    "  --rolling-friction M rolling friction mu_r (0.3; 0: none in either code)\n"
    "  --diameter M         particle diameter (0.01)\n"
    "  --count N            particles poured (1400)\n"
    "  --coulomb-limit L    Augur's cap on the sliding friction: total (as LAMMPS; the default here) or elastic\n"
    "  --rate KG_S          mass rate of the pour (0.1)\n"
    "  --pour-height M      the pour region's bottom above the floor (0.25; the region stays 0.05 m tall)\n"
    "  --skip-lammps        Augur only\n"
    "  --skip-inlet         no runs of Augur's own inlet\n"
    "  --lmp PATH           the LAMMPS binary (lmp)\n"
    "  --keep DIR           write the LAMMPS input, log and dump of each seed into DIR/seed-S and keep them\n"
    "  --out FILE.md        also write the tables as Markdown\n"
    "  --help               this text\n"
    "\n"
    "exit status: 0 the mean interior solid fractions and the mean bulk densities (strike-off) agree within\n"
    "1 %; 3 the runs completed and one does not (the line saying DIFFER); 1 a run failed; 2 bad options.\n";

int parse(const std::vector<std::string>& args, Options& o) {
  ArgReader r(args, "augur bench pour");
  while (r.next()) {
    if (r.help()) return -1;
    bool ok = true;
    int k = 0;
    std::vector<std::int64_t> seeds;
    if (r.is("--friction")) ok = r.number(o.c.friction, 0, 10);
    else if (r.is("--rolling-friction")) ok = r.number(o.c.rolling_friction, 0, 10);
    else if (r.is("--diameter")) ok = r.number(o.c.diameter_m, 1e-3, 0.03);
    else if (r.is("--rate")) ok = r.number(o.c.mass_rate_kg_s, 1e-3, 10);
    else if (r.is("--pour-height")) {  // the region keeps its height
      const double h = o.c.pour_hi_m - o.c.pour_lo_m;
      ok = r.number(o.c.pour_lo_m, 0.12, 10);
      o.c.pour_hi_m = o.c.pour_lo_m + h;
    }
    else if (r.is("--count")) ok = r.integer(o.c.count, 1);
    else if (r.is("--seeds")) {
      ok = r.integers(seeds, 1);
      if (ok) o.seeds.assign(seeds.begin(), seeds.end());
    }
    else if (r.is("--skip-lammps")) o.skip_lammps = true;
    else if (r.is("--skip-inlet")) o.skip_inlet = true;
    else if (r.is("--coulomb-limit")) {
      ok = r.choice(k, {"total", "elastic"});
      o.c.coulomb_limit = k == 0 ? dem::CoulombLimit::total : dem::CoulombLimit::elastic;
    }
    else if (r.is("--lmp")) ok = r.text(o.lmp);
    else if (r.is("--keep")) ok = r.text(o.keep_dir);
    else if (r.is("--out")) ok = r.text(o.out);
    else return r.unknown();
    if (!ok) return 2;
  }
  return 0;
}

struct CodeRun {
  bool ok = false;
  std::string error;
  PourBed bed;
  double wall_s = 0;
};

// ---- LAMMPS ----

// The LAMMPS input of the pour: the particles created batch by batch between runs
std::string lammps_input(const PourCase& c, const std::vector<PouredParticle>& pour, const LammpsGranular& g) {
  const double R = c.cylinder_radius_m, d = c.diameter_m;
  std::ostringstream s;
  s.precision(17);
  s << "# pour benchmark, generated by augur bench pour\n"
    << "units si\natom_style sphere\nboundary f f f\natom_modify map array\nnewton off\ncomm_modify vel yes\n"
    << "region box block " << -R - d << " " << R + d << " " << -R - d << " " << R + d << " " << -d << " "
    << c.pour_hi_m + d << " units box\ncreate_box 1 box\n"
    << "neighbor " << c.skin_m << " bin\nneigh_modify delay 0 every 1 check yes\n"
    << "pair_style granular\n"
    << "pair_coeff * * " << g.pair << "\n"
    << "fix floor all wall/gran granular " << g.wall << " zplane 0.0 NULL\n"
    << "fix cylinder all wall/gran granular " << g.wall << " zcylinder " << R << "\n"
    << "fix integ all nve/sphere\n"
    << "fix grav all gravity 9.81 vector 0 0 -1\n"
    << "timestep " << c.dt_s << "\nthermo 10000\n";
  std::int64_t now = 0;
  for (std::size_t k = 0; k < pour.size();) {
    if (pour[k].step > now) {
      s << "run " << pour[k].step - now << "\n";
      now = pour[k].step;
    }
    const std::size_t first = k;
    for (; k < pour.size() && pour[k].step == now; ++k)
      s << "create_atoms 1 single " << pour[k].x.x << " " << pour[k].x.y << " " << pour[k].x.z << " units box\n";
    s << "set atom " << first + 1 << "*" << k << " diameter " << d << " density " << c.density_kg_m3 << "\n";
    for (std::size_t q = first; q < k; ++q)
      s << "set atom " << q + 1 << " vx " << pour[q].v.x << " vy " << pour[q].v.y << " vz " << pour[q].v.z << "\n";
  }
  s << "run " << pour_steps(c, pour) - now << "\n"
    << "write_dump all custom final.dump id x y z modify sort id\n";
  return s.str();
}

CodeRun run_lammps(const PourCase& c, const std::vector<PouredParticle>& pour, const Options& o) {
  CodeRun r;
  std::ostringstream rolling;
  rolling.precision(10);
  if (c.rolling_friction > 0) rolling << " rolling sds " << c.lammps_k_roll_N_m() << " 0.0 " << c.rolling_friction;
  const LammpsGranular g = lammps_granular(c.youngs_modulus_Pa, c.poisson_ratio, c.restitution, c.friction, rolling.str());
  if (!g.error.empty()) {
    r.error = g.error;
    return r;
  }
  WorkDir work(o.keep_dir.empty() ? "" : o.keep_dir + "/seed-" + std::to_string(c.seed), "pour");
  if (!work.ok()) {
    r.error = "cannot create a working folder for LAMMPS";
    return r;
  }
  const std::filesystem::path dir = work.path();
  std::ofstream((dir / "in.pour").string()) << lammps_input(c, pour, g);
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 " + o.lmp +
                          " -in in.pour -log log.lammps -screen none > /dev/null 2>&1";
  const auto t0 = Clock::now();
  const int rc = std::system(cmd.c_str());
  r.wall_s = seconds_since(t0);
  std::ifstream log((dir / "log.lammps").string());
  std::string line, last_error;
  while (std::getline(log, line))
    if (line.rfind("ERROR", 0) == 0) last_error = line;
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
  if (rc != 0 || x.empty()) {
    r.error = "lmp failed (exit " + std::to_string(rc) + ")" + (last_error.empty() ? "" : ": " + last_error) +
              "; see " + (dir / "log.lammps").string();
    work.keep_files();
    return r;
  }
  r.bed = measure_pour(c, x);
  r.ok = true;
  return r;
}

}  // namespace

// ---- Augur ----

std::vector<Vec3> run_augur_pour(const PourCase& c, const std::vector<PouredParticle>& pour) {
  dem::Simulation sim(pour_model(c), c.seed);
  sim.set_threads(1);
  std::int64_t now = 0;
  for (std::size_t k = 0; k < pour.size();) {
    sim.run(pour[k].step - now);
    now = pour[k].step;
    for (; k < pour.size() && pour[k].step == now; ++k) sim.add_particle(0, 0.5 * c.diameter_m, pour[k].x, pour[k].v);
    sim.refresh_forces();
  }
  sim.run(pour_steps(c, pour) - now);
  return sim.state().particles.x;
}

std::vector<Vec3> run_augur_inlet(const PourCase& c, bool fall_from_top) {
  dem::Model m = pour_model(c);
  dem::Inlet in;
  in.name = "pour";
  in.region = dem::Region::cylinder({0, 0, c.pour_lo_m}, {0, 0, 1}, c.pour_radius_m, c.pour_hi_m - c.pour_lo_m);
  in.mass_rate_kg_s = c.mass_rate_kg_s;
  in.total_mass_kg = (static_cast<double>(c.count) + 0.5) * c.particle_mass_kg();  // count particles, not one more
  in.size.kind = dem::SizeDistribution::Kind::fixed;
  in.size.diameter_m = c.diameter_m;
  in.velocity_m_s = {0, 0, -c.pour_speed_m_s};
  in.fall_from_top = fall_from_top;
  m.inlets.push_back(in);
  dem::Simulation sim(std::move(m), c.seed);
  sim.set_threads(1);
  // as long as the pour takes to run out, plus the same settling time
  sim.run(std::llround((in.total_mass_kg / c.mass_rate_kg_s + c.settle_s) / c.dt_s));
  return sim.state().particles.x;
}

int pour_command(const std::vector<std::string>& args) {
  Options o;
  const int pr = parse(args, o);
  if (pr == -1) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (pr != 0) return 2;
  if (!o.skip_lammps && !program_available(o.lmp)) {
    std::fprintf(stderr, "augur bench pour: LAMMPS ('%s') not found; install it (Debian: apt-get install lammps), "
                         "give --lmp PATH, or run with --skip-lammps\n", o.lmp.c_str());
    return 1;
  }
  std::ostringstream md;
  auto out = [&](const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    md << s;
  };
  const PourCase& c0 = o.c;
  out("## pour: " + std::to_string(c0.count) + " spheres d " + fmt("%.3g", c0.diameter_m * 1e3) + " mm into a " +
      fmt("%.4g", c0.cylinder_volume_m3() * 1e3) + " dm3 cylinder, mu " + fmt("%.3g", c0.friction) + ", mu_r " +
      fmt("%.3g", c0.rolling_friction) + ", Augur's Coulomb cap " + dem::coulomb_limit_name(c0.coulomb_limit) +
      (c0.rolling_friction > 0 ? " (Augur epsd; LAMMPS sds, k_roll " +
      fmt("%.4g", c0.lammps_k_roll_N_m()) + " N/m)" : "") + ", " + fmt("%.3g", c0.mass_rate_kg_s) +
      " kg/s from " + fmt("%.3g", c0.pour_lo_m) + "-" + fmt("%.3g", c0.pour_hi_m) + " m, dt " + fmt("%.3g", c0.dt_s * 1e6) + " us\n" + machine_line() + "\n\n");
  out("| seed | Augur bulk kg/m3 | LAMMPS bulk kg/m3 | by volume, Augur | by volume, LAMMPS | Augur interior phi | LAMMPS interior phi | interior difference | Augur s | LAMMPS s |\n"
      "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  double a_rho = 0, l_rho = 0, a_phi = 0, l_phi = 0, a_vol = 0, l_vol = 0;
  for (std::uint64_t seed : o.seeds) {
    PourCase c = o.c;
    c.seed = seed;
    CodeRun a, l;
    try {
      const std::vector<PouredParticle> pour = pour_particles(c);
      const auto t0 = Clock::now();
      a.bed = measure_pour(c, run_augur_pour(c, pour));
      a.wall_s = seconds_since(t0);
      a.ok = true;
      if (!o.skip_lammps) l = run_lammps(c, pour, o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "augur bench pour: %s\n", e.what());
      return 1;
    }
    if (!o.skip_lammps && !l.ok) {
      std::fprintf(stderr, "augur bench pour: %s\n", l.error.c_str());
      return 1;
    }
    a_rho += a.bed.bulk_density_kg_m3, a_phi += a.bed.interior_solid_fraction;
    l_rho += l.bed.bulk_density_kg_m3, l_phi += l.bed.interior_solid_fraction;
    a_vol += a.bed.bulk_density_by_volume_kg_m3, l_vol += l.bed.bulk_density_by_volume_kg_m3;
    const std::string dash = "-";
    out("| " + std::to_string(seed) + " | " + fmt("%.1f", a.bed.bulk_density_kg_m3) + " | " +
        (l.ok ? fmt("%.1f", l.bed.bulk_density_kg_m3) : dash) + " | " + fmt("%.1f", a.bed.bulk_density_by_volume_kg_m3) +
        " | " + (l.ok ? fmt("%.1f", l.bed.bulk_density_by_volume_kg_m3) : dash) + " | " + fmt("%.4f", a.bed.interior_solid_fraction) +
        " | " + (l.ok ? fmt("%.4f", l.bed.interior_solid_fraction) : dash) + " | " +
        (l.ok ? fmt("%+.2f %%", 100 * (a.bed.interior_solid_fraction / l.bed.interior_solid_fraction - 1)) : dash) +
        " | " + fmt("%.1f", a.wall_s) + " | " + (l.ok ? fmt("%.1f", l.wall_s) : dash) + " |\n");
  }
  // Augur's own inlet on the same pour region and rate
  struct InletRow {
    PourBed plain, fall;
  };
  std::vector<InletRow> inlet;
  if (!o.skip_inlet) {
    for (std::uint64_t seed : o.seeds) {
      PourCase c = o.c;
      c.seed = seed;
      try {
        inlet.push_back({measure_pour(c, run_augur_inlet(c, false)), measure_pour(c, run_augur_inlet(c, true))});
      } catch (const std::exception& e) {
        std::fprintf(stderr, "augur bench pour: %s\n", e.what());
        return 1;
      }
    }
  }
  const double n = static_cast<double>(o.seeds.size());
  a_rho /= n, a_phi /= n, l_rho /= n, l_phi /= n, a_vol /= n, l_vol /= n;
  bool missed = false;
  if (!o.skip_lammps) {
    out("| mean | " + fmt("%.1f", a_rho) + " | " + fmt("%.1f", l_rho) + " | " + fmt("%.1f", a_vol) + " | " +
        fmt("%.1f", l_vol) + " | " + fmt("%.4f", a_phi) + " | " + fmt("%.4f", l_phi) + " | " +
        fmt("%+.2f %%", 100 * (a_phi / l_phi - 1)) + " | | |\n");
    const double dphi = std::fabs(a_phi / l_phi - 1), drho = std::fabs(a_rho / l_rho - 1);
    missed = !(dphi <= 0.01) || !(drho <= 0.01);  // a NaN misses too
    auto verdict = [](double d) { return std::string(d <= 0.01 ? "agree within 1 %: " : "DIFFER by more than 1 %: "); };
    out("\nmean interior solid fractions " + verdict(dphi) + fmt("%+.2f %%", 100 * (a_phi / l_phi - 1)) +
        "; bulk densities (strike-off) " + verdict(drho) + fmt("%+.2f %%", 100 * (a_rho / l_rho - 1)) +
        " (by volume " + fmt("%+.2f %%", 100 * (a_vol / l_vol - 1)) + ")\n");
  } else {
    out("| mean | " + fmt("%.1f", a_rho) + " | - | " + fmt("%.1f", a_vol) + " | - | " + fmt("%.4f", a_phi) +
        " | - | - | | |\n");
  }
  if (!inlet.empty()) {
    out("\nthe same pour by Augur's inlet (same region, rate and seeds; its own places and batches):\n\n"
        "| seed | at the pour speed: bulk kg/m3 | interior phi | fall_from_top: bulk kg/m3 | interior phi |\n"
        "|---:|---:|---:|---:|---:|\n");
    InletRow mean;
    for (std::size_t k = 0; k < inlet.size(); ++k) {
      const InletRow& r = inlet[k];
      out("| " + std::to_string(o.seeds[k]) + " | " + fmt("%.1f", r.plain.bulk_density_kg_m3) + " | " +
          fmt("%.4f", r.plain.interior_solid_fraction) + " | " + fmt("%.1f", r.fall.bulk_density_kg_m3) + " | " +
          fmt("%.4f", r.fall.interior_solid_fraction) + " |\n");
      mean.plain.bulk_density_kg_m3 += r.plain.bulk_density_kg_m3 / n;
      mean.plain.interior_solid_fraction += r.plain.interior_solid_fraction / n;
      mean.fall.bulk_density_kg_m3 += r.fall.bulk_density_kg_m3 / n;
      mean.fall.interior_solid_fraction += r.fall.interior_solid_fraction / n;
    }
    out("| mean | " + fmt("%.1f", mean.plain.bulk_density_kg_m3) + " | " + fmt("%.4f", mean.plain.interior_solid_fraction) +
        " | " + fmt("%.1f", mean.fall.bulk_density_kg_m3) + " | " + fmt("%.4f", mean.fall.interior_solid_fraction) + " |\n");
    if (!o.skip_lammps)
      out("| against LAMMPS | " + fmt("%+.2f %%", 100 * (mean.plain.bulk_density_kg_m3 / l_rho - 1)) + " | " +
          fmt("%+.2f %%", 100 * (mean.plain.interior_solid_fraction / l_phi - 1)) + " | " +
          fmt("%+.2f %%", 100 * (mean.fall.bulk_density_kg_m3 / l_rho - 1)) + " | " +
          fmt("%+.2f %%", 100 * (mean.fall.interior_solid_fraction / l_phi - 1)) + " |\n");
  }
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << md.str();
    if (!f) {
      std::fprintf(stderr, "augur bench pour: cannot write %s\n", o.out.c_str());
      return 1;
    }
  }
  return missed ? 3 : 0;
}

}  // namespace augur::bench
