#include "app/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>

namespace augur::app {
namespace {

constexpr char kMagic[8] = {'A', 'U', 'G', 'C', 'K', 'P', 'T', '3'};  // 3: the cohesion history

// One traversal of every State field serves both directions.
template <class IO>
void visit(IO& io, dem::State& s) {
  io.pod(s.time_s);
  io.pod(s.step);
  s.particles.for_each_field([&](const char*, auto& f) { io.vec(f); });
  io.vec(s.pairs.offset);
  io.vec(s.pairs.j);
  io.vec(s.pairs.xi);
  io.vec(s.pairs.m_roll);
  io.vec(s.pairs.cohesion);
  io.vec(s.wall_contacts.offset);
  io.vec(s.wall_contacts.wall);
  io.vec(s.wall_contacts.feature);
  io.vec(s.wall_contacts.active);
  io.vec(s.wall_contacts.xi);
  io.vec(s.wall_contacts.m_roll);
  io.vec(s.wall_contacts.cohesion);
  io.vec(s.walls);
  dem::MassLedger& L = s.ledger;
  io.pod(L.inserted_kg);
  io.pod(L.discharged_kg);
  io.pod(L.lost_kg);
  io.pod(L.inserted);
  io.pod(L.discharged);
  io.pod(L.lost);
  io.vec(L.outlet_kg);
  io.vec(L.inlet_kg);
  io.vec(L.inlet_debt_kg);
  io.vec(L.inlet_next_diameter_m);
  dem::EnergyLedger& E = s.energy;
  for (double* x : {&E.pair_normal_J, &E.pair_tangential_J, &E.pair_rolling_J, &E.wall_normal_J, &E.wall_tangential_J,
                    &E.wall_rolling_J, &E.inserted_J, &E.discharged_J, &E.lost_J})
    io.pod(*x);
  io.vec(E.wall_work_J);
  auto rng = s.rng.state();
  io.pod(rng);
  s.rng.set_state(rng);
  io.pod(s.next_id);
  io.pod(s.list_builds);
  io.pod(s.lists_valid);
}

struct Writer {
  std::ofstream& out;
  template <class T>
  void pod(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.write(reinterpret_cast<const char*>(&x), sizeof x);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = v.size();
    pod(n);
    if (n) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  }
};

struct Reader {
  std::ifstream& in;
  const std::string& path;
  std::uint64_t left;  // bytes remaining in the file
  void need(std::uint64_t n) {
    if (n > left) throw std::runtime_error("checkpoint '" + path + "' is truncated or corrupt");
    left -= n;
  }
  template <class T>
  void pod(T& x) {
    need(sizeof x);
    in.read(reinterpret_cast<char*>(&x), sizeof x);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > left / sizeof(T)) throw std::runtime_error("checkpoint '" + path + "' is truncated or corrupt");
    need(n * sizeof(T));
    v.resize(n);
    if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  }
};

}  // namespace

void write_checkpoint(const std::string& path, const dem::State& s_in, const std::vector<double>& extra) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write checkpoint '" + tmp + "'");
    out.write(kMagic, sizeof kMagic);
    Writer w{out};
    visit(w, const_cast<dem::State&>(s_in));  // the writer only reads
    w.vec(extra);
    out.flush();
    if (!out) throw std::runtime_error("writing checkpoint '" + tmp + "' failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

dem::State read_checkpoint(const std::string& path, std::vector<double>* extra) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint '" + path + "' does not exist or cannot be read");
  const std::uint64_t size = std::filesystem::file_size(path);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (size >= sizeof magic && std::memcmp(magic, kMagic, sizeof magic - 1) == 0 && magic[7] != kMagic[7])
    throw std::runtime_error("checkpoint '" + path + "' has format version " + magic[7] + ", this build reads " +
                             kMagic[7] + ": resume it with the build that wrote it, or start the run again");
  if (size < sizeof magic || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error("'" + path + "' is not an Augur checkpoint");
  Reader r{in, path, size - sizeof magic};
  dem::State s;
  visit(r, s);
  std::vector<double> more;
  r.vec(more);
  if (extra) *extra = std::move(more);
  if (!in || r.left != 0) throw std::runtime_error("checkpoint '" + path + "' is truncated or corrupt");
  return s;
}

}  // namespace augur::app
