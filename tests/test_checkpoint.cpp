// The checkpoint (app/checkpoint.cpp) and the state hash (Simulation::state_hash)
// read one description of dem::State (dem/state_visit.hpp): a round trip gives
// the same hash, the hash is of the checkpoint's own bytes, every member of
// State is listed, every field moves the hash; every missing, damaged, foreign,
// outdated or misplaced file is refused with one message that names it, and
// `augur run --resume` on such a folder exits 2 with that message.  The machine
// states (drive train, coupling) are typed structs whose visit() gives save()/load().
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/checkpoint.hpp"
#include "app/scenario.hpp"
#include "coupling/dem_shaft_exchange.hpp"
#include "dem/simulation.hpp"
#include "dem/state_visit.hpp"
#include "machine/shaft_train.hpp"
#include "machine/state_numbers.hpp"

namespace fs = std::filesystem;
using augur::app::kCheckpointVersion;
using augur::app::kCheckpointHeaderBytes;
using augur::app::read_checkpoint;
using augur::app::ScenarioError;
using augur::app::write_checkpoint;
using augur::dem::Simulation;
using augur::dem::State;

namespace {

// A small case with every part of the state in use: a bed in a box (pair and
// wall contacts with history), an inlet feeding it and an outlet draining it.
const std::string kCase = R"(augur: 1
name: ckpt
seed: 5
time:
  end_s: 0.01
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: none}
materials:
  - name: grains
    youngs_modulus_Pa: 5.0e6
    poisson_ratio: 0.3
    density_kg_m3: 1000
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain:
  lo_m: [0, 0, 0]
  hi_m: [0.02, 0.02, 0.04]
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - name: bed
    region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.02]}}
    count: 200
    material: grains
    size: {diameter_m: 0.002}
    pattern: random
    velocity_jitter_m_s: 0.1
inlets:
  - {name: feed, material: grains, mass_rate_kg_s: 0.005, size: {diameter_m: 0.002},
     region: {box: {lo_m: [0.002, 0.002, 0.03], hi_m: [0.018, 0.018, 0.038]}}}
outlets:
  - {name: sink, region: {box: {lo_m: [0.0, 0.0, 0.0], hi_m: [0.02, 0.004, 0.04]}}}
output:
  snapshot_interval_s: 0.005
  series_interval_s: 0.001
)";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("augur_test_checkpoint_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes; }

const augur::app::Scenario& scenario() {
  static const augur::app::Scenario sc = augur::app::parse_scenario(kCase, "ckpt.yaml");
  return sc;
}

// the case after `steps` steps
Simulation run_case(int steps) {
  const auto& sc = scenario();
  Simulation sim(sc.model, sc.seed);
  for (const auto& f : sc.fills) sim.fill(f);
  sim.refresh_forces();
  sim.run(steps);
  return sim;
}

const std::vector<double> kExtra = {1.5, -2.25, 3.0};

// The message read_checkpoint refuses `path` with ("(accepted)" if it does not).
std::string refusal(const fs::path& path, std::uint64_t fingerprint = 0) {
  try {
    read_checkpoint(path.string(), nullptr, fingerprint);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(accepted)";
}

// Records every field the visit names: group, name, in order.
struct FieldList {
  std::vector<std::pair<std::string, std::string>> fields;
  template <class T>
  void operator()(const char* group, const char* name, T&) {
    fields.emplace_back(group, name);
  }
};

// Changes field number `target` of the visit: a byte of a value, the first
// element of a vector (one appended to an empty vector), a bool negated.
struct ChangeField {
  int target, at = 0;
  std::string changed;
  static void flip(void* p) { *static_cast<unsigned char*>(p) ^= 1; }
  template <class T>
  void operator()(const char* group, const char* name, T& x) {
    if (at++ == target) flip(&x), changed = std::string(group) + "." + name;
  }
  void operator()(const char* group, const char* name, bool& x) {
    if (at++ == target) x = !x, changed = std::string(group) + "." + name;
  }
  template <class T>
  void operator()(const char* group, const char* name, std::vector<T>& v) {
    if (at++ != target) return;
    if (v.empty()) v.emplace_back();
    else flip(v.data());
    changed = std::string(group) + "." + name;
  }
};

// Number of members of an aggregate: the most initializers T{a, b, ...} takes
// (one more is ill-formed).  Not the first that fails: fewer than all can fail
// too, where an omitted member has an explicit default constructor (Rng).
struct AnyMember {
  template <class T>
  operator T() const;  // only named in unevaluated contexts
};
template <class T, std::size_t... I>
constexpr bool brace_init_with(std::index_sequence<I...>) {
  return requires { T{(static_cast<void>(I), AnyMember{})...}; };
}
template <class T, std::size_t... N>
constexpr std::size_t largest_brace_init(std::index_sequence<N...>) {
  std::size_t n = 0;
  ((n = brace_init_with<T>(std::make_index_sequence<N>{}) ? N : n), ...);
  return n;
}
template <class T>
constexpr std::size_t member_count() {
  return largest_brace_init<T>(std::make_index_sequence<40>{});
}

}  // namespace

// Write, read back, restore: the same state hash, and the two runs go on bitwise together.
TEST(Checkpoint, RoundTripGivesTheSameStateHash) {
  const fs::path d = scratch("round_trip");
  Simulation a = run_case(600);
  ASSERT_GT(a.state().ledger.discharged + a.state().ledger.inserted, 200);
  ASSERT_GT(a.state().pairs.j.size(), 0u);
  write_checkpoint((d / "c.bin").string(), a.state(), kExtra, 42);
  std::vector<double> extra;
  const State s = read_checkpoint((d / "c.bin").string(), &extra, 42);
  EXPECT_EQ(extra, kExtra);
  EXPECT_EQ(augur::dem::state_hash(s), a.state_hash());
  Simulation b(scenario().model, 999);  // another seed: the generator's state comes from the file
  b.restore(s);
  EXPECT_EQ(b.state_hash(), a.state_hash());
  a.run(300);
  b.run(300);
  EXPECT_EQ(b.state_hash(), a.state_hash());
}

// The hash is FNV-1a of exactly the bytes the checkpoint holds for the state:
// a field the checkpoint saves and the hash misses (or the reverse) cannot exist.
TEST(Checkpoint, StateHashIsOfTheCheckpointsOwnBytes) {
  const fs::path d = scratch("own_bytes");
  const Simulation a = run_case(300);
  write_checkpoint((d / "c.bin").string(), a.state(), kExtra);
  const std::string file = slurp(d / "c.bin");
  const std::size_t extra_bytes = 8 + 8 * kExtra.size();
  ASSERT_GT(file.size(), kCheckpointHeaderBytes + extra_bytes);
  augur::dem::Fnv1a h;
  h(file.data() + kCheckpointHeaderBytes, file.size() - kCheckpointHeaderBytes - extra_bytes);
  EXPECT_EQ(h.value, a.state_hash());
  // the fields both archives see: the writer and the hash are one ByteWriter on two sinks,
  // the reader the same visit on a mutable State
  struct Sizes {
    std::uint64_t bytes = 0;
    void operator()(const void*, std::size_t n) { bytes += n; }
  } sizes;
  augur::dem::Fnv1a sum;
  augur::dem::ByteWriter<Sizes> to_file{sizes};
  augur::dem::ByteWriter<augur::dem::Fnv1a> to_hash{sum};
  augur::dem::visit(to_file, a.state());
  augur::dem::visit(to_hash, a.state());
  FieldList read, written;
  State mutable_state = a.state();
  augur::dem::visit(read, mutable_state);
  augur::dem::visit(written, a.state());
  EXPECT_EQ(to_file.fields, to_hash.fields);
  EXPECT_EQ(static_cast<std::size_t>(to_file.fields), read.fields.size());
  EXPECT_EQ(read.fields, written.fields);
  EXPECT_EQ(sizes.bytes + extra_bytes, file.size() - kCheckpointHeaderBytes);
  std::printf("%lld fields, %llu bytes: checkpoint and hash alike\n", static_cast<long long>(to_file.fields),
              static_cast<unsigned long long>(sizes.bytes));
}

// Every member of State, and of each aggregate it holds, is in the visit: a
// member added to State without a line in dem/state_visit.hpp fails here.
TEST(Checkpoint, VisitListsEveryMemberOfState) {
  State s;
  FieldList list;
  augur::dem::visit(list, s);
  std::vector<std::string> groups;
  std::map<std::string, std::size_t> per_group;
  for (const auto& [group, name] : list.fields) {
    if (per_group[group]++ == 0) groups.push_back(group);
  }
  EXPECT_EQ(groups.size(), member_count<State>()) << "a State member is not in dem/state_visit.hpp";
  EXPECT_EQ(per_group["particles"], member_count<augur::dem::Particles>());
  EXPECT_EQ(per_group["pairs"], member_count<augur::dem::PairList>());
  EXPECT_EQ(per_group["wall_contacts"], member_count<augur::dem::WallList>());
  EXPECT_EQ(per_group["ledger"], member_count<augur::dem::MassLedger>());
  EXPECT_EQ(per_group["energy"], member_count<augur::dem::EnergyLedger>());
  // walls are saved as their bytes; dem/state_visit.hpp asserts WallState's size from its members
  EXPECT_EQ(member_count<augur::dem::WallState>(), 5u);
  for (const auto& [group, n] : per_group) {
    if (group != "particles" && group != "pairs" && group != "wall_contacts" && group != "ledger" && group != "energy") {
      EXPECT_EQ(n, 1u) << group;
    }
  }
}

// Each field, changed alone, changes the hash, and comes back from the checkpoint.
TEST(Checkpoint, EveryFieldMovesTheHash) {
  const fs::path d = scratch("every_field");
  const Simulation a = run_case(300);
  FieldList list;
  State probe = a.state();
  augur::dem::visit(list, probe);
  for (int k = 0; k < static_cast<int>(list.fields.size()); ++k) {
    State s = a.state();
    ChangeField change{k, 0, {}};
    augur::dem::visit(change, s);
    ASSERT_FALSE(change.changed.empty());
    EXPECT_NE(augur::dem::state_hash(s), a.state_hash()) << change.changed << " is not in the hash";
    write_checkpoint((d / "c.bin").string(), s);
    EXPECT_EQ(augur::dem::state_hash(read_checkpoint((d / "c.bin").string())), augur::dem::state_hash(s))
        << change.changed << " does not come back from the checkpoint";
  }
}

// The inlets' debt and the size drawn for their next particle steer the future:
// both are in the hash (neither was before the one description of state).
TEST(Checkpoint, InletDebtAndNextDiameterChangeTheHash) {
  const Simulation a = run_case(300);
  ASSERT_EQ(a.state().ledger.inlet_debt_kg.size(), 1u);
  ASSERT_GT(a.state().ledger.inlet_next_diameter_m[0], 0.0);
  State debt = a.state(), next = a.state();
  debt.ledger.inlet_debt_kg[0] += 1e-12;
  next.ledger.inlet_next_diameter_m[0] *= 1.0 + 1e-12;
  EXPECT_NE(augur::dem::state_hash(debt), a.state_hash());
  EXPECT_NE(augur::dem::state_hash(next), a.state_hash());
  EXPECT_NE(augur::dem::state_hash(debt), augur::dem::state_hash(next));
}

// Each way a checkpoint can be wrong is refused with one message (one line)
// that names the file, what is wrong and the fix.
TEST(Checkpoint, DamagedForeignAndMisplacedFilesAreRefused) {
  const fs::path d = scratch("refused");
  const Simulation a = run_case(200);
  const std::uint64_t fp = augur::app::scenario_fingerprint(scenario().text);
  const fs::path good = d / "good.bin", bad = d / "bad.bin";
  write_checkpoint(good.string(), a.state(), kExtra, fp);
  const std::string bytes = slurp(good);
  ASSERT_EQ(refusal(good, fp), "(accepted)");
  ASSERT_EQ(refusal(good), "(accepted)");  // no fingerprint asked for: not checked
  auto expect = [&](const std::string& what, const std::string& message, const std::string& part) {
    EXPECT_EQ(message.rfind("checkpoint '" + bad.string() + "' ", 0), 0u) << what << ": " << message;
    EXPECT_NE(message.find(part), std::string::npos) << what << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
    EXPECT_TRUE(message.find("start the run again") != std::string::npos ||
                message.find("give the checkpoint.bin of an augur run folder") != std::string::npos)
        << what << " names no fix: " << message;
  };
  fs::remove(bad);
  expect("missing", refusal(bad), "does not exist");
  for (const std::size_t n : {std::size_t{0}, std::size_t{3}, std::size_t{7}, std::size_t{8}, std::size_t{31},
                              std::size_t{32}, std::size_t{33}, bytes.size() / 2, bytes.size() - 1}) {
    spit(bad, bytes.substr(0, n));
    expect("cut to " + std::to_string(n) + " bytes", refusal(bad, fp), "is truncated: it holds " + std::to_string(n) + " bytes");
  }
  spit(bad, bytes + "x");
  expect("one byte more", refusal(bad, fp), "is damaged");
  for (const std::size_t at : {std::size_t{8}, kCheckpointHeaderBytes, bytes.size() / 2, bytes.size() - 1}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    spit(bad, flipped);
    expect("byte " + std::to_string(at) + " flipped", refusal(bad, fp), "is corrupt: the checksum of its contents");
  }
  spit(bad, kCase);
  expect("a scenario file", refusal(bad, fp), "is not an Augur checkpoint");
  spit(bad, std::string("\x89PNG\r\n\x1a\n", 8) + std::string(100, '\0'));
  expect("an image", refusal(bad, fp), "is not an Augur checkpoint");
  for (const char v : {static_cast<char>(kCheckpointVersion - 1), static_cast<char>(kCheckpointVersion + 1)}) {
    std::string other = bytes;
    other[7] = v;
    spit(bad, other);
    expect(std::string("version ") + v, refusal(bad, fp),
           std::string("has format version ") + v + " (written by an " + (v < kCheckpointVersion ? "older" : "newer") +
               " build); this build reads version " + kCheckpointVersion);
  }
  spit(bad, bytes);
  expect("another scenario", refusal(bad, fp + 1), "was written by another scenario");
  write_checkpoint(bad.string(), a.state(), kExtra);  // no fingerprint recorded
  expect("no fingerprint", refusal(bad, fp), "was written by another scenario");
}

// `augur run --resume` of a folder whose checkpoint.bin is damaged, or whose
// scenario.yaml was changed since, exits 2 with one line naming the checkpoint.
TEST(CheckpointCli, ResumeOfABadCheckpointExits2WithOneMessage) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const fs::path d = scratch("cli");
  spit(d / "ckpt.yaml", kCase);
  const fs::path out = d / "run", err = d / "err.txt";
  auto sh = [&](const std::string& args) {
    const int s = std::system((augur + " " + args + " --quiet >/dev/null 2>" + err.string()).c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  ASSERT_EQ(sh("run " + (d / "ckpt.yaml").string() + " --out " + out.string() + " --threads 1"), 0) << slurp(err);
  const fs::path ckpt = out / "checkpoint.bin";
  const std::string good = slurp(ckpt);
  ASSERT_GT(good.size(), kCheckpointHeaderBytes);
  EXPECT_EQ(sh("run --resume " + out.string()), 0) << slurp(err);  // the run had ended: nothing more to do
  auto one_line = [&](const std::string& what, const std::string& part) {
    const std::string e = slurp(err);
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << what << ":\n" << e;
    EXPECT_EQ(e.rfind("augur: error: checkpoint '" + ckpt.string() + "' ", 0), 0u) << what << ":\n" << e;
    EXPECT_NE(e.find(part), std::string::npos) << what << ":\n" << e;
  };
  std::string corrupt = good;
  corrupt[good.size() / 2] = static_cast<char>(corrupt[good.size() / 2] ^ 0x01);
  spit(ckpt, corrupt);
  EXPECT_EQ(sh("run --resume " + out.string()), 2);
  one_line("a flipped byte", "is corrupt");
  spit(ckpt, good.substr(0, good.size() / 3));
  EXPECT_EQ(sh("run --resume " + out.string()), 2);
  one_line("cut short", "is truncated");
  spit(ckpt, good);
  const std::string yaml = slurp(out / "scenario.yaml");
  const auto at = yaml.find("seed: 5");
  ASSERT_NE(at, std::string::npos) << yaml;
  spit(out / "scenario.yaml", std::string(yaml).replace(at, 7, "seed: 6"));
  EXPECT_EQ(sh("run --resume " + out.string()), 2);
  one_line("another scenario", "was written by another scenario");
}

// The machine states are typed structs; save() and load() are their visit().
TEST(MachineState, SaveAndLoadAreTheTypedStatesVisit) {
  using augur::machine::ShaftTrain;
  using augur::machine::ShaftTrainParams;
  EXPECT_EQ(augur::machine::field_count<augur::machine::ShaftTrainState>(), 15u);
  EXPECT_EQ(augur::machine::field_count<augur::coupling::ShaftCouplingState>(), 8u);
  ShaftTrainParams p;
  p.limiter = {augur::machine::TorqueLimiterKind::slip_clutch, 0.5};
  ShaftTrain a(p), b(p);
  for (int k = 0; k < 200; ++k) a.step(1e-4, 2.0, -0.3);
  const std::vector<double> saved = a.save();
  ASSERT_EQ(saved.size(), 15u);
  EXPECT_EQ(saved[0], a.rotor_angle_rad());
  EXPECT_EQ(saved[3], a.screw_speed_rad_s());
  EXPECT_EQ(saved[14], a.coupling_torque_Nm());
  b.load(saved);
  EXPECT_EQ(b.save(), saved);
  for (int k = 0; k < 50; ++k) a.step(1e-4, 2.0, -0.3), b.step(1e-4, 2.0, -0.3);
  EXPECT_EQ(b.save(), a.save());
  EXPECT_THROW(b.load(std::vector<double>(14, 0.0)), std::invalid_argument);
  augur::coupling::ShaftCouplingState c;
  c.omega_rad_s = 1.5, c.angle_rad = 2.5, c.impulse_Nms = -3, c.last_torque_Nm = 4, c.steps = 7;
  c.load_torque_Nm = 5, c.motor_torque_Nm = 6, c.dem_work_J = 8;
  const std::vector<double> numbers = augur::machine::to_numbers(c);
  EXPECT_EQ(numbers, (std::vector<double>{1.5, 2.5, -3, 4, 7, 5, 6, 8}));
  const auto back = augur::machine::from_numbers<augur::coupling::ShaftCouplingState>(numbers, "coupling state");
  EXPECT_EQ(augur::machine::to_numbers(back), numbers);
}
