// One description of dem::State: the list of its fields, in order, that the
// checkpoint writes and reads (app/checkpoint.cpp) and that the state hash
// covers (Simulation::state_hash).  The hash is FNV-1a of exactly the bytes
// the checkpoint holds for the state, so the two cannot drift: a field listed
// here is saved, restored and hashed; a field not listed is none of the three
// (tests/test_checkpoint.cpp counts State's members against this list).
//
// The hash covers every field.  Most of them steer the future (positions,
// contact history, the inlets' debts, the random generator, lists_valid); the
// tallies (mass and energy ledgers, list_builds) only record the past, but
// summary.json reports them, and equal hashes promise equal summaries.
//
// Archive protocol: ar(group, name, field) once per field, where group is the
// State member the field belongs to (a plain member is its own group), name the
// field's own name, and field a trivially copyable value or a std::vector of
// them; const when the archive only reads the state (the checkpoint writer,
// the hash), mutable when it fills it (the checkpoint reader).
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "dem/model.hpp"

namespace augur::dem {

// Walls are saved as raw bytes: no padding (it would hash undefined bytes), and
// a member added to WallState must be added here.
static_assert(sizeof(WallState) == 2 * sizeof(Pose) + 2 * sizeof(Vec3) + sizeof(double),
              "WallState: saved and hashed as its bytes; list every member in this sum (and pad nothing)");

template <class Archive, class S>
  requires std::same_as<std::remove_const_t<S>, State>
void visit(Archive& ar, S& s) {
  ar("time_s", "time_s", s.time_s);
  ar("step", "step", s.step);
  s.particles.for_each_field([&](const char* name, auto& f) { ar("particles", name, f); });
  ar("pairs", "offset", s.pairs.offset);
  ar("pairs", "j", s.pairs.j);
  ar("pairs", "xi", s.pairs.xi);
  ar("pairs", "m_roll", s.pairs.m_roll);
  ar("pairs", "cohesion", s.pairs.cohesion);
  ar("wall_contacts", "offset", s.wall_contacts.offset);
  ar("wall_contacts", "wall", s.wall_contacts.wall);
  ar("wall_contacts", "feature", s.wall_contacts.feature);
  ar("wall_contacts", "active", s.wall_contacts.active);
  ar("wall_contacts", "xi", s.wall_contacts.xi);
  ar("wall_contacts", "m_roll", s.wall_contacts.m_roll);
  ar("wall_contacts", "cohesion", s.wall_contacts.cohesion);
  ar("walls", "walls", s.walls);
  ar("ledger", "inserted_kg", s.ledger.inserted_kg);
  ar("ledger", "discharged_kg", s.ledger.discharged_kg);
  ar("ledger", "lost_kg", s.ledger.lost_kg);
  ar("ledger", "inserted", s.ledger.inserted);
  ar("ledger", "discharged", s.ledger.discharged);
  ar("ledger", "lost", s.ledger.lost);
  ar("ledger", "crossed", s.ledger.crossed);
  ar("ledger", "crossed_kg", s.ledger.crossed_kg);
  ar("ledger", "outlet_kg", s.ledger.outlet_kg);
  ar("ledger", "inlet_kg", s.ledger.inlet_kg);
  ar("ledger", "inlet_debt_kg", s.ledger.inlet_debt_kg);
  ar("ledger", "inlet_next_diameter_m", s.ledger.inlet_next_diameter_m);
  ar("energy", "pair_normal_J", s.energy.pair_normal_J);
  ar("energy", "pair_tangential_J", s.energy.pair_tangential_J);
  ar("energy", "pair_rolling_J", s.energy.pair_rolling_J);
  ar("energy", "wall_normal_J", s.energy.wall_normal_J);
  ar("energy", "wall_tangential_J", s.energy.wall_tangential_J);
  ar("energy", "wall_rolling_J", s.energy.wall_rolling_J);
  ar("energy", "inserted_J", s.energy.inserted_J);
  ar("energy", "discharged_J", s.energy.discharged_J);
  ar("energy", "lost_J", s.energy.lost_J);
  ar("energy", "wall_work_J", s.energy.wall_work_J);
  if constexpr (std::is_const_v<S>) {
    ar("rng", "rng", s.rng.state());
  } else {
    Rng::State r = s.rng.state();
    ar("rng", "rng", r);
    s.rng.set_state(r);
  }
  ar("next_id", "next_id", s.next_id);
  ar("list_builds", "list_builds", s.list_builds);
  ar("lists_valid", "lists_valid", s.lists_valid);
}

// FNV-1a, 64 bits (Fowler, Noll, Vo): h = (h xor byte) * 1099511628211 per byte,
// from 14695981039346656037.  The state hash and the checkpoint's checksum.
struct Fnv1a {
  std::uint64_t value = 14695981039346656037ULL;
  void operator()(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      value ^= c[k];
      value *= 1099511628211ULL;
    }
  }
};

// The byte form of the fields (the checkpoint's, and what the hash reads), into
// any sink(const void*, std::size_t): a value as its bytes, a vector as its
// length (uint64) and then its elements' bytes; the writing machine's byte
// order (little-endian on x86-64 and aarch64).
template <class Sink>
struct ByteWriter {
  Sink& sink;
  std::int64_t fields = 0;  // fields written so far
  template <class T>
  void operator()(const char*, const char*, const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    sink(&x, sizeof x);
    ++fields;
  }
  template <class T>
  void operator()(const char*, const char*, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = v.size();
    sink(&n, sizeof n);
    if (n) sink(v.data(), n * sizeof(T));
    ++fields;
  }
};

// The state hash: FNV-1a of the state's bytes as the checkpoint holds them.
inline std::uint64_t state_hash(const State& s) {
  Fnv1a h;
  ByteWriter<Fnv1a> w{h};
  visit(w, s);
  return h.value;
}

}  // namespace augur::dem
