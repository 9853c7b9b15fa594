#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "dem/contact/registry.hpp"
#include "dem/state_visit.hpp"

namespace augur::dem {

Simulation::Simulation(Model model, std::uint64_t seed) : model_(std::move(model)), isa_(isa::active()) {
  validate();
  model_.materials.set_coulomb_limit(model_.contact.coulomb_limit);  // the spec's choice, into every pair
  const ContactKernels k = find_contact_kernels(model_.contact, isa_);
  forces_ = model_.energy_tally ? k.forces_tally : k.forces;
  elastic_energy_ = k.elastic_energy;
  tangential_history_ = k.tangential_history;
  rolling_history_ = k.rolling_history;
  cohesion_history_ = k.cohesion_history;
  contact_reach_ = k.contact_reach;
  if (model_.skin_m <= 0) model_.skin_m = 0.4 * model_.max_radius_m;
  ws_.contact_reach_m = contact_reach_(model_.materials, largest_contact_radius(model_.walls, model_.max_radius_m));
  state_.rng.reseed(seed);
  state_.walls.resize(model_.walls.size());
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    prescribe_motion(model_.walls[w], state_.walls[w], 0.0);
    state_.walls[w].X_WB_build = state_.walls[w].X_WB;
    wall_reach_.push_back(model_.walls[w].reach(model_.domain.lo, model_.domain.hi));
  }
  state_.ledger.outlet_kg.assign(model_.outlets.size(), 0.0);
  state_.ledger.crossed_kg.assign(model_.walls.size(), 0.0);
  state_.ledger.inlet_kg.assign(model_.inlets.size(), 0.0);
  state_.ledger.inlet_debt_kg.assign(model_.inlets.size(), 0.0);
  state_.ledger.inlet_next_diameter_m.assign(model_.inlets.size(), 0.0);
  state_.energy.wall_work_J.assign(model_.walls.size(), 0.0);
  set_threads(1);
}

void Simulation::validate() const {
  auto fail = [](const std::string& s) { throw std::invalid_argument(s); };
  if (!(model_.dt_s > 0)) fail("time step must be positive");
  if (model_.materials.size() == 0) fail("at least one material is needed");
  for (int d = 0; d < 3; ++d)
    if (!(model_.domain.hi[d] > model_.domain.lo[d])) fail("domain: hi must exceed lo on every axis");
  if (model_.skin_m <= 0 && model_.max_radius_m <= 0) fail("give the neighbour skin or the largest particle radius");
  for (const auto& w : model_.walls) {
    if (w.material < 0 || w.material >= model_.materials.size()) fail("wall '" + w.name + "': unknown material");
    if (w.kind == Wall::Kind::mesh && (!w.mesh || w.mesh->num_triangles() == 0)) fail("wall '" + w.name + "': empty mesh");
    if (w.kind == Wall::Kind::cylinder && !(w.radius > 0)) fail("wall '" + w.name + "': cylinder radius must be positive");
  }
}

void Simulation::set_threads(int n) {
  threads_ = std::max(1, n);
  if (!team_ || team_->size() != threads_) team_ = std::make_unique<Team>(threads_);
  ws_.team = team_.get();
  ws_.members.resize(static_cast<std::size_t>(threads_));
  ws_.chunks.resize(static_cast<std::size_t>(chunk_count()));
  if (state_.lists_valid) partition_threads();
}

// Chunks of the parallel phases: one for one thread (no side buffers), else
// kChunksPerThread per thread, so that a member that runs slower (its core
// shared with another process) takes fewer of them.
int Simulation::chunk_count() const { return threads_ == 1 ? 1 : kChunksPerThread * threads_; }

// Split the rows into contiguous chunks of about equal work (one unit per
// particle, per candidate pair and per wall candidate), then size each
// chunk's side buffer for the partners beyond its range.
void Simulation::partition_threads() {
  const std::size_t n = state_.particles.size();
  const PairList& L = state_.pairs;
  const WallList& W = state_.wall_contacts;
  const int nc = chunk_count();
  ws_.chunks.resize(static_cast<std::size_t>(nc));
  ws_.row_begin.assign(static_cast<std::size_t>(nc) + 1, static_cast<std::int64_t>(n));
  ws_.row_begin[0] = 0;
  const double total = static_cast<double>(n + L.j.size() + W.wall.size());
  int t = 1;
  for (std::size_t i = 0; i < n && t < nc; ++i) {
    const double done = static_cast<double>(i + L.offset[i] + W.offset[i]);
    while (t < nc && done >= total * t / nc) ws_.row_begin[static_cast<std::size_t>(t++)] = static_cast<std::int64_t>(i);
  }
  for (std::size_t k = 0; k < ws_.chunks.size(); ++k) {
    auto& th = ws_.chunks[k];
    const std::int64_t a = ws_.row_begin[k], b = ws_.row_begin[k + 1];
    std::int64_t hi = b;
    if (nc > 1)
      for (std::int64_t i = a; i < b; ++i)
        for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q)
          hi = std::max<std::int64_t>(hi, static_cast<std::int64_t>(L.j[q] & kIndexMask) + 1);
    th.lo = b;
    th.hi = hi;
    th.f.assign(static_cast<std::size_t>(th.hi - th.lo), Vec3{});
    th.t.assign(static_cast<std::size_t>(th.hi - th.lo), Vec3{});
    const std::size_t side = model_.energy_tally ? static_cast<std::size_t>(th.hi - th.lo) : 0;
    th.tally.assign(side, TallySums{});
    th.wall_loads.assign(model_.walls.size(), WallLoad{});
  }
  if (model_.energy_tally) ws_.tally.resize(n);
  const Vec3 len = model_.domain.length();
  for (std::uint32_t code = 0; code < 27; ++code)
    ws_.image_shift[code] = {(static_cast<int>(code % 3) - 1) * len.x, (static_cast<int>(code / 3 % 3) - 1) * len.y,
                             (static_cast<int>(code / 9) - 1) * len.z};
}

std::size_t Simulation::add_particle(int material, double radius_m, const Vec3& x, const Vec3& v, const Vec3& w) {
  const double rho = model_.materials.material(material).density_kg_m3;
  const std::size_t i = state_.particles.add(state_.next_id++, material, radius_m, rho, x, v, w);
  state_.ledger.inserted_kg += state_.particles.mass[i];
  ++state_.ledger.inserted;
  state_.energy.inserted_J += mechanical_energy(i);
  state_.lists_valid = false;
  return i;
}

// The forces of the current configuration, which the last step (if any) has
// already evaluated and whose contact history it has already advanced: the
// kernel runs with dt = 0, so the tangential and rolling springs are not
// incremented a second time (xi += v_t dt, M_k -= k_r w dt).  With dt it
// would add one extra increment per call: after every add_particle / fill /
// restore between steps, changing sticking contacts' forces (a stick-regime
// oblique impact's spin changed by 3 % with a particle added every 7 steps).
void Simulation::refresh_forces() {
  const double dt = model_.dt_s;
  do {
    rebuild_lists();
    model_.dt_s = 0.0;
    forces_(model_, state_, ws_, report_);
    model_.dt_s = dt;
  } while (remove_crossed());
  report_.rebuilt = true;
}

// Removes the particles the force kernel found on a wall's solid side
// (Crossing), counted as lost through that wall; true if there were any.
bool Simulation::remove_crossed() {
  Particles& P = state_.particles;
  std::vector<std::uint8_t> keep;
  MassLedger& M = state_.ledger;
  for (const auto& th : ws_.chunks)
    for (const Crossing& c : th.crossed) {
      if (keep.empty()) keep.assign(P.size(), 1);
      if (!keep[c.particle]) continue;  // two periodic images, or two walls
      keep[c.particle] = 0;
      const double m = P.mass[c.particle];
      M.lost_kg += m;
      ++M.lost;
      ++M.crossed;
      M.crossed_kg[c.wall] += m;
      state_.energy.lost_J += mechanical_energy(c.particle);
    }
  if (keep.empty()) return false;
  P.compact(keep);
  state_.lists_valid = false;
  return true;
}

// kinetic (translation, rotation) + gravitational energy of particle i (J); 0 for a non-finite state
double Simulation::mechanical_energy(std::size_t i) const {
  const Particles& P = state_.particles;
  const double e = 0.5 * P.mass[i] * norm2(P.v[i]) + 0.5 / P.inv_inertia[i] * norm2(P.omega[i]) -
                   P.mass[i] * dot(model_.gravity_m_s2, P.x[i]);
  return std::isfinite(e) ? e : 0.0;
}

namespace {

// The opening half kick and drift of particles [lo, hi); returns the largest
// squared displacement since the last list build; `leaving` > 0 if a particle
// is now outside the domain, non-finite or inside an outlet.  One loop without
// branches (the compiler vectorises it), then the outlets' scan if there are any.
double kick_drift(const Model& model, Particles& P, std::int64_t lo, std::int64_t hi, int& leaving) {
  const double dt = model.dt_s, h = 0.5 * dt;
  const Vec3 g = model.gravity_m_s2;
  const Domain& D = model.domain;
  // the domain's bounds, open along periodic axes
  Vec3 blo, bhi;
  for (int d = 0; d < 3; ++d) {
    blo[d] = D.periodic[static_cast<std::size_t>(d)] ? -INFINITY : D.lo[d];
    bhi[d] = D.periodic[static_cast<std::size_t>(d)] ? INFINITY : D.hi[d];
  }
  Vec3* const __restrict x = P.x.data();
  Vec3* const __restrict v = P.v.data();
  Vec3* const __restrict w = P.omega.data();
  const Vec3* const __restrict f = P.f.data();
  const Vec3* const __restrict t = P.torque.data();
  const Vec3* const __restrict xb = P.x_build.data();
  const double* const __restrict inv_mass = P.inv_mass.data();
  const double* const __restrict inv_inertia = P.inv_inertia.data();
  double d2max = 0;
  int found = 0;
  for (std::int64_t i = lo; i < hi; ++i) {
    v[i] += h * (inv_mass[i] * f[i] + g);
    w[i] += (h * inv_inertia[i]) * t[i];
    x[i] += dt * v[i];
    const Vec3 p = x[i];
    const double d2 = norm2(p - xb[i]);
    d2max = d2max < d2 ? d2 : d2max;
    const bool in = std::isfinite(p.x + p.y + p.z) & (p.x >= blo.x) & (p.x <= bhi.x) & (p.y >= blo.y) & (p.y <= bhi.y) &
                    (p.z >= blo.z) & (p.z <= bhi.z);
    found += in ? 0 : 1;
  }
  for (const auto& o : model.outlets)
    for (std::int64_t i = lo; i < hi; ++i) found += o.region.contains(x[i]) ? 1 : 0;
  leaving = found;
  return d2max;
}

using KickDrift = isa::Clones<&kick_drift>;

}  // namespace

double Simulation::drift(int& leaving) {
  const std::int64_t n = static_cast<std::int64_t>(state_.particles.size());
  const int nc = chunk_count();
  ws_.drift_d2.assign(static_cast<std::size_t>(nc), 0.0);
  ws_.drift_leaving.assign(static_cast<std::size_t>(nc), 0);
  // equal contiguous ranges; the maximum and the count do not depend on the split
  auto job = [&](int, int c, int) {
    const std::int64_t lo = n * c / nc, hi = n * (c + 1) / nc;
    int& mine = ws_.drift_leaving[static_cast<std::size_t>(c)];
    double& d2 = ws_.drift_d2[static_cast<std::size_t>(c)];
    switch (isa_) {
      case isa::Path::avx512: d2 = KickDrift::avx512(model_, state_.particles, lo, hi, mine); break;
      case isa::Path::avx2: d2 = KickDrift::avx2(model_, state_.particles, lo, hi, mine); break;
      case isa::Path::baseline: d2 = KickDrift::baseline(model_, state_.particles, lo, hi, mine); break;
    }
  };
  team_->run(job, {nc});
  double d2max = 0;
  int found = 0;
  for (int c = 0; c < nc; ++c) {
    d2max = std::max(d2max, ws_.drift_d2[static_cast<std::size_t>(c)]);
    found += ws_.drift_leaving[static_cast<std::size_t>(c)];
  }
  leaving = found;
  return std::sqrt(d2max);
}

void Simulation::move_walls() {
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    WallState& s = state_.walls[w];
    if (model_.walls[w].motion.kind == WallMotion::Kind::load)
      s.X_WB.p += model_.dt_s * s.v_WBo;  // drift; its kick is push_loaded_walls()
    else
      prescribe_motion(model_.walls[w], state_.walls[w], state_.time_s);
  }
}

// A servo lid, after the forces of the step: its speed along the axis for the next step is set by
// the force error at this step's positions, max_speed x (target + the particles' force along the
// axis) / force_N within +-max_speed.  The stable gain is max_speed / force_N < 2 / (k dt) for
// the bed's stiffness k; first order, it settles without oscillating.  Only the wall's velocity
// carries the force to the next step, so a state restored from a checkpoint continues exactly.
void Simulation::push_loaded_walls() {
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    const WallMotion& m = model_.walls[w].motion;
    if (m.kind != WallMotion::Kind::load) continue;
    WallState& s = state_.walls[w];
    const double pushed = w < report_.wall_loads.size() ? dot(report_.wall_loads[w].force_N, m.axis) : 0.0;
    const double error = (m.applied_force_N(state_.time_s) + pushed) / m.force_N;
    s.v_WBo = (m.max_speed_m_s * std::clamp(error, -1.0, 1.0)) * m.axis;
  }
}

double Simulation::wall_displacement_bound() const {
  double d = 0;
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    if (model_.walls[w].motion.kind == WallMotion::Kind::fixed) continue;
    d = std::max(d, surface_travel(wall_reach_[w], state_.walls[w]));
  }
  return d;
}

// `leaving`: > 0 if drift() found a particle outside the domain or in an outlet
void Simulation::remove_sinks(int leaving) {
  Particles& P = state_.particles;
  const std::size_t n = P.size();
  const Domain& D = model_.domain;
  if (leaving == 0) return;
  std::vector<std::uint8_t> keep(n, 1);
  MassLedger& M = state_.ledger;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = P.x[i];
    if (!std::isfinite(x.x + x.y + x.z) || !D.contains(x)) {
      keep[i] = 0;
      M.lost_kg += P.mass[i];
      ++M.lost;
      state_.energy.lost_J += mechanical_energy(i);
      continue;
    }
    for (std::size_t k = 0; k < model_.outlets.size(); ++k)
      if (model_.outlets[k].region.contains(x)) {
        keep[i] = 0;
        M.discharged_kg += P.mass[i];
        M.outlet_kg[k] += P.mass[i];
        ++M.discharged;
        state_.energy.discharged_J += mechanical_energy(i);
        break;
      }
  }
  P.compact(keep);
  state_.lists_valid = false;
}

void Simulation::step() {
  const double dt = model_.dt_s;
  if (!state_.lists_valid) refresh_forces();
  // 1. half kick and drift
  int leaving = 0;
  const double moved = drift(leaving);
  ++state_.step;
  state_.time_s = static_cast<double>(state_.step) * dt;
  // 2. walls
  move_walls();
  // 3-4. sinks and sources
  remove_sinks(leaving);
  feed_inlets();
  // 5. lists
  const double skin = model_.skin_m;
  report_.rebuilt = false;
  if (!state_.lists_valid || 2 * moved > skin || moved + wall_displacement_bound() > skin) {
    rebuild_lists();
    report_.rebuilt = true;
  }
  // 6. forces at t + dt, 7. second half kick
  ws_.kick_half_dt = 0.5 * dt;  // the kernel kicks each thread's particles once their forces are summed
  forces_(model_, state_, ws_, report_);
  ws_.kick_half_dt = 0;
  // particles found on a wall's solid side go; the rest get their forces again at
  // once, so that the state between steps (energies, checkpoints, a coupled wall
  // moved before the next step) has valid lists, as after any step
  if (remove_crossed()) refresh_forces();
  push_loaded_walls();
}

double Simulation::particle_mass_kg() const {
  double m = 0;
  for (double x : state_.particles.mass) m += x;
  return m;
}

Energies Simulation::energies() const {
  const Particles& P = state_.particles;
  Energies e;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e.kinetic_translational_J += 0.5 * P.mass[i] * norm2(P.v[i]);
    e.kinetic_rotational_J += 0.5 / P.inv_inertia[i] * norm2(P.omega[i]);
    e.gravitational_J -= P.mass[i] * dot(model_.gravity_m_s2, P.x[i]);
  }
  if (state_.lists_valid) e.elastic_J = elastic_energy_(model_, state_, ws_);
  return e;
}

// the largest radius the lists hold: the model's, or a larger particle's
double Simulation::largest_radius() const {
  double r = model_.max_radius_m;
  for (double x : state_.particles.radius) r = std::max(r, x);
  return r;
}

void Simulation::restore(State s) {
  state_ = std::move(s);
  if (state_.walls.size() != model_.walls.size() || state_.energy.wall_work_J.size() != model_.walls.size() ||
      state_.ledger.crossed_kg.size() != model_.walls.size())
    throw std::invalid_argument("checkpoint has a different number of walls");
  ws_.contact_reach_m = contact_reach_(model_.materials, largest_contact_radius(model_.walls, largest_radius()));
  partition_threads();
}

// FNV-1a of the state's checkpoint bytes (dem/state_visit.hpp)
std::uint64_t Simulation::state_hash() const { return dem::state_hash(state_); }

}  // namespace augur::dem
