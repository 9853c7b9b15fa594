// The three kinds of data of a DEM run, kept apart (MuJoCo style):
//   Model     parameters, constant during the run
//   State     everything that evolves; a checkpoint is exactly this
//   Workspace scratch the step reuses; never saved, rebuilt on demand
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/insertion.hpp"
#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/region.hpp"
#include "dem/rng.hpp"
#include "dem/walls.hpp"

namespace augur::dem {

// Names of the contact-law pieces (see dem/contact/registry.hpp for the choices).
struct ContactModelSpec {
  std::string normal = "hertz";
  std::string damping = "restitution";
  std::string tangential = "mindlin";
  std::string rolling = "none";
  std::string cohesion = "none";
  // whether a wall feels the rolling moment's reaction in its torque (Newton's third law, and
  // the angular momentum balance); EDEM leaves it out of geometry torque by default since 2018
  bool rolling_torque_on_walls = true;
  // which normal force caps the sliding friction (dem/material.hpp CoulombLimit): elastic, the
  // default (the rigid-body result, YADE); total, as LIGGGHTS, LAMMPS and EDEM (its energy tally
  // is not exact: docs/validation/contact_models.md).  A coefficient of every pair
  // (PairCoeffs::coulomb_total, set by Simulation), not a compiled piece
  CoulombLimit coulomb_limit = CoulombLimit::elastic;
};

struct Model {
  MaterialTable materials;
  ContactModelSpec contact;
  Domain domain;
  Vec3 gravity_m_s2{0, 0, -9.81};
  double dt_s = 1e-6;
  double skin_m = 0;        // Verlet skin (0: 0.2 x the largest diameter)
  std::vector<Wall> walls;
  std::vector<Inlet> inlets;
  std::vector<Outlet> outlets;
  double max_radius_m = 0;  // largest particle radius the run will hold (sets the cell size)
  // tally the contact dissipation into State::energy (the energy balance); off, the
  // force kernel is compiled without it (about a tenth faster) and the tallies stay 0
  bool energy_tally = false;
};

// Image code of a periodic shift: (sx+1) + 3 (sy+1) + 9 (sz+1), s in {-1, 0, 1};
// packed with an index into the top bits of a uint32.
constexpr std::uint32_t kImageShift = 27;
constexpr std::uint32_t kIndexMask = (1u << kImageShift) - 1;
constexpr std::uint32_t kNoImage = 13;
inline std::uint32_t pack(std::uint32_t index, std::uint32_t image) { return index | (image << kImageShift); }

// Particle-particle contact candidates (half list, j > i) and their history.
struct PairList {
  std::vector<std::int64_t> offset;  // row of particle i: [offset[i], offset[i+1]) (n+1)
  std::vector<std::uint32_t> j;      // partner index | image code << 27 (npairs)
  std::vector<Vec3> xi;              // tangential spring displacement (npairs, or empty)
  std::vector<Vec3> m_roll;          // rolling history: EPSD's spring, the held moments (slots x npairs, or empty)
  std::vector<double> cohesion;      // the cohesion piece's history (npairs x its kHistorySize, or empty)
};

// Particle-wall contact candidates and their history.
struct WallList {
  std::vector<std::int64_t> offset;   // (n+1)
  std::vector<std::uint32_t> wall;    // wall index | image code << 27 (nentries)
  std::vector<std::int32_t> feature;  // mesh triangle, or -1 (nentries)
  std::vector<std::uint8_t> active;   // touching at the end of the last step (nentries)
  std::vector<Vec3> xi;               // (nentries, or empty)
  std::vector<Vec3> m_roll;           // (slots x nentries, or empty)
  std::vector<double> cohesion;       // (nentries x the cohesion piece's kHistorySize, or empty)
};

// Where every kilogram went.  inserted = present + discharged + lost, always.
struct MassLedger {
  double inserted_kg = 0;
  double discharged_kg = 0;   // through outlets
  double lost_kg = 0;         // left the domain (or a non-finite state), or crossed a wall
  std::int64_t inserted = 0, discharged = 0, lost = 0;
  std::int64_t crossed = 0;            // of the lost: particles found on a wall's solid side (Crossing)
  std::vector<double> crossed_kg;      // per wall: mass lost through it (included in lost_kg)
  std::vector<double> outlet_kg;       // per outlet
  std::vector<double> inlet_kg;        // per inlet
  std::vector<double> inlet_debt_kg;   // per inlet: mass due but not yet placed
  std::vector<double> inlet_next_diameter_m;  // per inlet: size drawn for the next particle (0: none yet)
};

// Where the particles' mechanical energy went (J, integrals since the start of the run).
// Contact dissipation per contact and step, from the contact law as the kernel
// evaluates it (v: relative velocity of the contact points at the half step,
// f_n: normal force, m*: effective mass, U_t, U_r: spring energies; the
// pieces' headers in dem/contact/ give each):
//   normal      c_n v_n (v_n + dt/2 f_n / m*) dt      dashpot power F_d.v_n, v_n taken at the end of the
//                                                    step through the contact's own half kick (exact for
//                                                    an isolated impact under velocity Verlet)
//   tangential  sticking: c_t |v_t|^2 dt              the dashpot
//               sliding:  -F_t.v_t dt - (U_t' - U_t)  work not kept by the capped spring: mu F_el x slip
//   rolling     CDT: -M_r.w_r dt; EPSD: as tangential (dashpot while elastic, work not kept once plastic)
//   cohesion    its force is conservative, its potential in the elastic energy (dem/contact/cohesion.hpp);
//               a JKR contact's breaking (the energy it held, the JKR hysteresis) and the step's error
//               at the jumps of its force (formation, break) count as normal; the springs' energy at a
//               break as tangential and rolling
// Every term is >= 0 up to O(dt^2) (the cohesion jumps: of either sign, O(dt)); the sums are reduced per thread, then in
// thread order (bitwise identical for a thread count).
struct EnergyLedger {
  double pair_normal_J = 0, pair_tangential_J = 0, pair_rolling_J = 0;  // particle-particle contacts
  double wall_normal_J = 0, wall_tangential_J = 0, wall_rolling_J = 0;  // particle-wall contacts
  double inserted_J = 0;     // kinetic + gravitational energy of particles placed by fills and inlets
  double discharged_J = 0;   // ... carried away by particles leaving through outlets
  double lost_J = 0;         // ... by particles leaving the domain (non-finite states count 0)
  std::vector<double> wall_work_J;  // per wall: work its motion did on the particles, sum dt F.v_wall
  double dissipated_J() const {
    return pair_normal_J + pair_tangential_J + pair_rolling_J + wall_normal_J + wall_tangential_J + wall_rolling_J;
  }
};

struct State {
  double time_s = 0;
  std::int64_t step = 0;
  Particles particles;
  PairList pairs;
  WallList wall_contacts;
  std::vector<WallState> walls;
  MassLedger ledger;
  EnergyLedger energy;
  Rng rng;
  std::int64_t next_id = 0;
  std::int64_t list_builds = 0;
  bool lists_valid = false;   // false forces a rebuild before the next force evaluation
};

// A particle whose centre is on the solid side of a wall: behind a plane, beyond
// a cylinder's surface on the side away from the particles, or in the solid of a
// closed mesh.  It gets no force from that wall (a push through it would grow
// with the depth) and is removed after the step, counted as lost through the wall.
struct Crossing {
  std::uint32_t particle = 0, wall = 0;
};

// What one step measured (derived; recomputed every step).
struct StepReport {
  std::int64_t pair_contacts = 0;
  std::int64_t wall_contacts = 0;
  double max_overlap_ratio = 0;     // max delta / radius over contacts
  std::vector<WallLoad> wall_loads;
  bool rebuilt = false;
};

// The dissipative parts of a particle's contact forces, summed over contacts (ContactForce::
// f_dn, f_dt, m_d): the normal dashpots' force, the tangential force's dissipative part and
// its torque about the centre, the rolling moments' dissipative part.
struct TallySums {
  Vec3 n, t, tq, r;
};

// Scratch: per-chunk outputs, per-member buffers and the cell grid.  Never checkpointed.
class Team;
struct Workspace {
  // One chunk of rows of the force evaluation (dem/forces.hpp): what it adds
  // beyond its own particles, and its totals.  The chunks depend on the thread
  // count only; any team member runs any chunk.
  struct Chunk {
    std::vector<Vec3> f, t;           // force/torque contributions to particles beyond the chunk's rows
    std::vector<TallySums> tally;     // the same for Workspace::tally's pair sums (the tally kernels only)
    std::int64_t lo = 0, hi = 0;      // particles [lo, hi) are covered by f, t
    std::vector<WallLoad> wall_loads;
    std::int64_t pair_contacts = 0, wall_contacts = 0;
    double max_overlap_ratio = 0;
    double dissipated_J[6] = {};      // this step: pair normal, tangential, rolling; wall normal, tangential, rolling
    // particles whose centre this step is on a wall's solid side (Crossing); removed after the step
    std::vector<Crossing> crossed;
  };
  // Scratch of one team member (the chunk it runs uses it).
  struct Member {
    std::vector<ClosestPoint> cps;        // mesh candidates of one particle
    std::vector<std::uint8_t> accepted;
    std::vector<int> tris;                // list build: triangles near a particle
  };
  // The tally kernels' dissipative contact forces on each particle, summed over its pair and
  // over its wall contacts (TallySums); with the step's velocity change they give the second
  // half of the dissipated work (dem/forces.hpp chunk_finish).  One particle's sums lie together.
  struct ParticleTally {
    TallySums pair, wall;
  };
  std::vector<ParticleTally> tally;
  std::vector<Chunk> chunks;
  std::vector<std::int64_t> row_begin;  // first row of each chunk (chunks+1)
  std::vector<Member> members;          // one per team member
  Team* team = nullptr;                 // runs the chunks (dem/team.hpp)
  // this step's wall data (dem/forces.hpp prepare_walls): moment points (world), periodic translations (mesh frame)
  struct WallShifts {
    Vec3 shift[26];
    int count = 0;
  };
  std::vector<Vec3> wall_moment_point;
  std::vector<double> wall_cos_smooth;  // cosine of each mesh wall's smooth angle (> 1: none)
  std::vector<WallShifts> wall_shifts;
  // the drift's chunks: largest squared displacement and particles leaving, per chunk
  std::vector<double> drift_d2;
  std::vector<int> drift_leaving;
  // cell grid of the last build
  std::vector<std::int32_t> cell_start;
  std::vector<std::int32_t> order;
  // previous lists while transferring history
  PairList old_pairs;
  WallList old_walls;
  std::array<Vec3, 27> image_shift{};  // periodic shift of each image code (m)
  double kick_half_dt = 0;  // > 0: the force kernel also applies the closing half kick (s), one parallel region less
  // how far beyond touching a contact may hold in tension (m; the cohesion piece's reach at the
  // largest radius, 0 for most laws): added to the lists' cut-off and the mesh contacts' radius
  double contact_reach_m = 0;
};

}  // namespace augur::dem
