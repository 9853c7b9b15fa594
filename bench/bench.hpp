// Benchmarks of Augur against the peer codes (`augur bench ...`).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/pour_case.hpp"
#include "bench/screw_case.hpp"

namespace augur::bench {

// `augur bench settle [options]`: the settle case (bench/settle_case.hpp) in
// Augur and in LAMMPS in one invocation; prints particle-steps per second in
// the dilute and the dense phase, the final solid fractions and the ratios,
// then cost and memory per particle over a list of particle counts and the
// 2-thread speed-up.  args are the options after "settle".
// Returns 0 on success, 2 for bad arguments, 1 on failure (e.g. lmp missing).
int settle_command(const std::vector<std::string>& args);

// `augur bench pour [options]`: the poured measuring cylinder (bench/pour_case.hpp)
// in Augur and in LAMMPS from the very same pour, per seed: bulk density and
// interior solid fraction.  Returns 0 (within 1 %), 3 (they differ), 1 or 2.
int pour_command(const std::vector<std::string>& args);
// Augur's side of the pour: the final positions
std::vector<Vec3> run_augur_pour(const PourCase& c, const std::vector<PouredParticle>& pour);
// the same pour by Augur's own inlet (dem::Inlet) in the pour region at the case's rate:
// velocity_m_s the case's pour speed, with or without fall_from_top
std::vector<Vec3> run_augur_inlet(const PourCase& c, bool fall_from_top);

// `augur bench screw [options]`: the moving-mesh case (bench/screw_case.hpp)
// in Augur and in LIGGGHTS in one invocation: particle-steps per second, the
// ratio, and the mean torque on the screw and the material conveyed by both;
// with --coupling SCENARIO also the coupling overhead.  Same return codes.
int screw_command(const std::vector<std::string>& args);

// `augur bench threads [options]`: a scenario with 1 and N threads, on the
// machine as it is and with other processes keeping cores busy; N threads
// must never be slower than one, and give the same state hash either way.
int threads_command(const std::vector<std::string>& args);

// `augur bench perlite [options]`: the perlite screw conveyor scenario, coupled
// drive and output, in Augur and in LIGGGHTS on the same case (generated from
// the scenario, from Augur's state at the window's start).
int perlite_command(const std::vector<std::string>& args);

// The settle phase of the screw case (screw at rest): the start of both codes' runs.
ScrewStart settle_screw_bed(const ScrewCase& c);

// Times the scenario at `path` (with a machine section) shortened to end_s,
// its inlets' mass rates times feed_factor, coupled and with its shaft wall
// prescribed, alternating, the fastest of max(2, repeat) each; writes a table
// through `out`.  Returns 0, 1 (a run failed) or 2 (not such a scenario).
int coupling_overhead(const std::string& path, double end_s, double feed_factor, int repeat,
                      const std::function<void(const std::string&)>& out);

}  // namespace augur::bench
