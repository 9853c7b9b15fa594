// Benchmarks of Augur against the peer codes (`augur bench ...`).
#pragma once

#include <string>
#include <vector>

namespace augur::bench {

// `augur bench settle [options]`: the settle case (bench/settle_case.hpp) in
// Augur and in LAMMPS in one invocation; prints particle-steps per second in
// the dilute and the dense phase, the final solid fractions and the ratios,
// then cost and memory per particle over a list of particle counts and the
// 2-thread speed-up.  args are the options after "settle".
// Returns 0 on success, 2 for bad arguments, 1 on failure (e.g. lmp missing).
int settle_command(const std::vector<std::string>& args);

}  // namespace augur::bench
