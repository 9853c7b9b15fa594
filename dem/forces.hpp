// The contact force loop, compiled once per contact law (see contact/registry.cpp).
//
// The rows are split into chunks, contiguous ranges [row_begin[c], row_begin[c+1])
// whose number depends on the thread count only; any member of the team
// (dem/team.hpp) runs any chunk.  A pair (i, j > i) adds to j directly when j
// is in the same chunk, otherwise into the chunk's side buffer, which is
// summed in chunk order afterwards: the result depends on the thread count but
// never on scheduling.  One chunk (one thread) has no side buffer.
//
// kTally: the contact dissipation (EnergyLedger) is tallied; compiled out
// otherwise (only the energy balance asks for it).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/contact/law.hpp"
#include "dem/isa.hpp"
#include "dem/mesh_contact.hpp"
#include "dem/model.hpp"
#include "dem/team.hpp"

namespace augur::dem::detail {

// Touching wall contacts, gathered like the pairs (PairBatch below): the
// kinematics when a contact is found, the law over the batch in one vector
// loop, the results added in the order found.  A particle's wall forces are
// summed in that order into its row sums (fi, ti), which are added to the
// particle once its row has ended, before the next pair batch is added
// (flush with close_row): the same sums, in the same order, as evaluating
// one contact at a time.
struct WallBatch {
  static constexpr int kSize = 32;
  int n = 0;
  std::uint32_t i[kSize], wall[kSize];
  std::int64_t entry[kSize];                     // wall-list slot (history)
  const PairCoeffs* pc[kSize];
  double nx[kSize], ny[kSize], nz[kSize], delta[kSize];     // normal (wall -> centre), overlap
  double vx[kSize], vy[kSize], vz[kSize], wx[kSize], wy[kSize], wz[kSize];  // contact-point velocity, spin, relative to the wall
  double owx[kSize], owy[kSize], owz[kSize];      // the particle's own spin (with rolling resistance only)
  double m[kSize], inv_m[kSize], r[kSize], arm[kSize];
  double r_eff[kSize];                           // R* (wall_contact_radius: R for flat walls)
  double cx[kSize], cy[kSize], cz[kSize];        // centre (image): the torque about the wall's moment point
  Vec3 xi[kSize], m_roll[2 * kSize];             // history, copied in and out (m_roll: kRollingSlots per contact)
  double coh[kSize];                             // the cohesion piece's history (kCohesionHistory <= 1)
  double fx[kSize], fy[kSize], fz[kSize], tx[kSize], ty[kSize], tz[kSize];  // force on the particle, torque about its centre
  double rx[kSize], ry[kSize], rz[kSize];        // the part of that torque the wall feels back (with rolling resistance only)
  double d_n[kSize], d_t[kSize], d_r[kSize];     // dissipated this step (J), kTally only
  // kTally only: the dissipative forces on the particle (normal dashpot, tangential) and the
  // tangential one's torque, and the rolling moment's, summed per particle into Workspace::tally (wall)
  double dnx[kSize], dny[kSize], dnz[kSize], dtx[kSize], dty[kSize], dtz[kSize], dqx[kSize], dqy[kSize], dqz[kSize];
  double drx[kSize], dry[kSize], drz[kSize];
  Workspace::ParticleTally* tally = nullptr;
  bool rolling_on_wall = true;  // the wall feels the rolling moment's reaction (ContactModelSpec::rolling_torque_on_walls)
  // the row whose sums are open across flushes
  std::int64_t row = -1;
  Vec3 fi, ti;
};

template <class Law, bool kTally>
void evaluate_walls(WallBatch& __restrict bt, double dt) {
  const int n = bt.n;
  const bool rolling_on_wall = bt.rolling_on_wall;
#pragma GCC ivdep
  for (int c = 0; c < n; ++c) {
    ContactKinematics k;
    k.n = {bt.nx[c], bt.ny[c], bt.nz[c]};
    k.delta = bt.delta[c];
    k.inv_delta = k.delta > 0.0 ? 1.0 / k.delta : 0.0;
    k.v_rel = {bt.vx[c], bt.vy[c], bt.vz[c]};
    k.w_rel = {bt.wx[c], bt.wy[c], bt.wz[c]};
    k.m_eff = bt.m[c];
    k.inv_m_eff = bt.inv_m[c];
    k.r_eff = bt.r_eff[c];
    if constexpr (Law::kNeedsInertia) k.i_eff = 1.4 * bt.m[c] * bt.r[c] * bt.r[c];
    if constexpr (Law::kHasRolling) {
      k.w_i = {bt.owx[c], bt.owy[c], bt.owz[c]};
      k.w_j = k.w_i - k.w_rel;  // the wall's
    }
    if constexpr (Law::kNeedsSpin) {
      k.arm_i = bt.arm[c];
      k.inv_inertia_i = 2.5 * bt.inv_m[c] / (bt.r[c] * bt.r[c]);  // solid sphere
    }
    ContactHistory h;
    if constexpr (Law::kTangentialHistory) h.xi = &bt.xi[c];
    if constexpr (Law::kRollingHistory) h.m_roll = &bt.m_roll[Law::kRollingSlots * c];
    if constexpr (Law::kCohesionHistory > 0) h.cohesion = &bt.coh[c];
    const ContactForce cf = Law::eval(*bt.pc[c], k, dt, h);
    const Vec3 tf = bt.arm[c] * cross(cf.f_t, k.n);  // friction's torque about the centre
    const Vec3 tc = tf + cf.m_roll;
    bt.fx[c] = cf.force.x, bt.fy[c] = cf.force.y, bt.fz[c] = cf.force.z;
    bt.tx[c] = tc.x, bt.ty[c] = tc.y, bt.tz[c] = tc.z;
    if constexpr (kTally) {
      bt.d_n[c] = cf.d_n, bt.d_t[c] = cf.d_t, bt.d_r[c] = cf.d_r;
      const Vec3 dn = cf.f_dn * k.n, dq = bt.arm[c] * cross(cf.f_dt, k.n);
      bt.dnx[c] = dn.x, bt.dny[c] = dn.y, bt.dnz[c] = dn.z;
      bt.dtx[c] = cf.f_dt.x, bt.dty[c] = cf.f_dt.y, bt.dtz[c] = cf.f_dt.z;
      bt.dqx[c] = dq.x, bt.dqy[c] = dq.y, bt.dqz[c] = dq.z;
      bt.drx[c] = cf.m_d.x, bt.dry[c] = cf.m_d.y, bt.drz[c] = cf.m_d.z;
    }
    if constexpr (Law::kHasRolling) {
      // the wall feels friction's reaction and the rolling moment's (m_roll_j), unless the choice is
      // EDEM's (rolling_torque_on_walls false): then the moment's work against the wall's rotation is
      // no longer the wall's, and the particle's loss is -m_roll.omega_i
      const Vec3 r = rolling_on_wall ? tf - cf.m_roll_j : tf;
      bt.rx[c] = r.x, bt.ry[c] = r.y, bt.rz[c] = r.z;
      if constexpr (kTally)
        if (!rolling_on_wall) bt.d_r[c] += dot(cf.m_roll_j, k.w_j) * dt;
    }
  }
}

// The batch's wall contacts: evaluated, added to their rows' sums and the
// walls' loads in order, history stored back; close_row: the last row has
// ended, its sums are added to the particle.
template <class Law, bool kTally>
void flush_walls(WallBatch& bt, double dt, State& st, const Workspace& ws, Workspace::Chunk& th, bool close_row) {
  Particles& P = st.particles;
  WallList& L = st.wall_contacts;
  evaluate_walls<Law, kTally>(bt, dt);
  auto close = [&] {
    if (bt.row < 0) return;
    P.f[bt.row] += bt.fi;
    P.torque[bt.row] += bt.ti;
    bt.row = -1;
  };
  for (int c = 0; c < bt.n; ++c) {
    if (static_cast<std::int64_t>(bt.i[c]) != bt.row) {
      close();
      bt.row = bt.i[c];
      bt.fi = bt.ti = {};
    }
    const Vec3 f{bt.fx[c], bt.fy[c], bt.fz[c]}, tc{bt.tx[c], bt.ty[c], bt.tz[c]};
    bt.fi += f;
    bt.ti += tc;
    WallLoad& load = th.wall_loads[bt.wall[c]];
    load.force_N -= f;
    // the reaction of the torque about the centre: all of it, or (rolling resistance) its part bt.r
    Vec3 tr = tc;
    if constexpr (Law::kHasRolling) tr = {bt.rx[c], bt.ry[c], bt.rz[c]};
    load.torque_Nm -= cross(Vec3{bt.cx[c], bt.cy[c], bt.cz[c]} - ws.wall_moment_point[bt.wall[c]], f) + tr;
    if constexpr (kTally) {
      th.dissipated_J[3] += bt.d_n[c];
      th.dissipated_J[4] += bt.d_t[c];
      th.dissipated_J[5] += bt.d_r[c];
      TallySums& sw = bt.tally[bt.i[c]].wall;
      sw.n += Vec3{bt.dnx[c], bt.dny[c], bt.dnz[c]};
      sw.t += Vec3{bt.dtx[c], bt.dty[c], bt.dtz[c]};
      sw.tq += Vec3{bt.dqx[c], bt.dqy[c], bt.dqz[c]};
      sw.r += Vec3{bt.drx[c], bt.dry[c], bt.drz[c]};
    }
    ++th.wall_contacts;
    th.max_overlap_ratio = std::max(th.max_overlap_ratio, bt.delta[c] / bt.r[c]);
    if constexpr (Law::kTangentialHistory) L.xi[bt.entry[c]] = bt.xi[c];
    if constexpr (Law::kRollingHistory)
      for (int q = 0; q < Law::kRollingSlots; ++q) L.m_roll[Law::kRollingSlots * bt.entry[c] + q] = bt.m_roll[Law::kRollingSlots * c + q];
    if constexpr (Law::kCohesionHistory > 0) L.cohesion[bt.entry[c]] = bt.coh[c];
  }
  bt.n = 0;
  if (close_row) close();
}

// Queues the contact between particle i (centre c, possibly a periodic image)
// and wall w at `touch` (flushing the batch first if it is full: the row stays open).
template <class Law, bool kTally>
inline void wall_contact(const Model& model, State& st, const Workspace& ws, Workspace::Chunk& th, WallBatch& bt,
                         std::size_t i, const Vec3& c, std::size_t entry, std::uint32_t wall, const WallState& wst,
                         const WallTouch& touch) {
  if (bt.n == WallBatch::kSize) flush_walls<Law, kTally>(bt, model.dt_s, st, ws, th, false);
  const Particles& P = st.particles;
  const WallList& L = st.wall_contacts;
  const double R = P.radius[i];
  const double arm = touch.gap;  // centre to contact point
  const Vec3 v_rel = P.v[i] - cross(arm * P.omega[i], touch.n) - wst.velocity_at(touch.point);
  const Vec3 w_rel = P.omega[i] - wst.w_WB;
  const int q = bt.n++;
  bt.i[q] = static_cast<std::uint32_t>(i);
  bt.wall[q] = wall;
  bt.entry[q] = static_cast<std::int64_t>(entry);
  bt.pc[q] = &model.materials.pair(P.material[i], model.walls[wall].material);
  bt.nx[q] = touch.n.x, bt.ny[q] = touch.n.y, bt.nz[q] = touch.n.z;
  bt.delta[q] = R - touch.gap;
  bt.vx[q] = v_rel.x, bt.vy[q] = v_rel.y, bt.vz[q] = v_rel.z;
  bt.wx[q] = w_rel.x, bt.wy[q] = w_rel.y, bt.wz[q] = w_rel.z;
  if constexpr (Law::kHasRolling) bt.owx[q] = P.omega[i].x, bt.owy[q] = P.omega[i].y, bt.owz[q] = P.omega[i].z;
  bt.m[q] = P.mass[i], bt.inv_m[q] = P.inv_mass[i], bt.r[q] = R, bt.arm[q] = arm;
  bt.r_eff[q] = wall_contact_radius(R, touch.curvature_1_m);
  bt.cx[q] = c.x, bt.cy[q] = c.y, bt.cz[q] = c.z;
  if constexpr (Law::kTangentialHistory) bt.xi[q] = L.xi[entry];
  if constexpr (Law::kRollingHistory)
    for (int s = 0; s < Law::kRollingSlots; ++s) bt.m_roll[Law::kRollingSlots * q + s] = L.m_roll[Law::kRollingSlots * entry + s];
  if constexpr (Law::kCohesionHistory > 0) bt.coh[q] = L.cohesion[entry];
}

// rolling history moments per wall entry (Rolling::kHistorySlots)
inline std::size_t rolling_slots(const WallList& L) { return L.m_roll.empty() ? 0 : L.m_roll.size() / L.wall.size(); }

inline void clear_history(WallList& L, std::size_t e) {
  if (!L.xi.empty()) L.xi[e] = {};
  for (std::size_t nr = rolling_slots(L), s = 0; s < nr; ++s) L.m_roll[nr * e + s] = {};
  if (!L.cohesion.empty()) L.cohesion[e] = 0;
}

// A newly touching mesh entry inherits the history of an entry of the same
// mesh that stopped touching this step: the contact slid onto a neighbouring
// triangle of the same surface patch.
inline void carry_patch_history(WallList& L, std::size_t k0, std::size_t k1, const std::uint8_t* accepted) {
  if (L.xi.empty() && L.m_roll.empty() && L.cohesion.empty()) return;
  for (std::size_t k = k0; k < k1; ++k) {
    if (!accepted[k - k0] || L.active[k]) continue;
    for (std::size_t q = k0; q < k1; ++q) {
      if (!L.active[q] || accepted[q - k0]) continue;
      if (!L.xi.empty()) { L.xi[k] = L.xi[q]; L.xi[q] = {}; }
      for (std::size_t nr = rolling_slots(L), s = 0; s < nr; ++s) {
        L.m_roll[nr * k + s] = L.m_roll[nr * q + s];
        L.m_roll[nr * q + s] = {};
      }
      if (!L.cohesion.empty()) { L.cohesion[k] = L.cohesion[q]; L.cohesion[q] = 0; }
      L.active[q] = 0;
      break;
    }
  }
}

// true if the nearest accepted contact of a closed mesh has the centre c_B in
// the solid (TriMesh::side); a centre on the surface is not
inline bool in_solid_side(const TriMesh& mesh, const Vec3& c_B, const std::int32_t* tris, int n, const ClosestPoint* cps,
                          const std::uint8_t* accepted) {
  int best = -1;
  for (int q = 0; q < n; ++q)
    if (accepted[q] && (best < 0 || cps[q].dist2 < cps[best].dist2)) best = q;
  return best >= 0 && cps[best].dist2 > 0 && mesh.side(tris[best], cps[best], c_B) < 0;
}

// The wall contacts of particle i: found, and queued in bt.  A law whose
// contacts hold in tension (Law::kTension) keeps a contact whose history says
// it holds (the law breaks it beyond its reach); its mesh contacts are
// resolved within the radius plus that reach, so that a contact in tension
// carries its history onto the next triangle as one that touches does.
template <class Law, bool kTally>
void wall_forces(const Model& model, State& st, const Workspace& ws, Workspace::Chunk& th, Workspace::Member& me,
                 WallBatch& bt, std::size_t i) {
  Particles& P = st.particles;
  WallList& L = st.wall_contacts;
  const std::int64_t b = L.offset[i], e = L.offset[i + 1];
  if (b == e) return;
  const double R = P.radius[i];
  for (std::int64_t k = b; k < e;) {
    const std::uint32_t code = L.wall[k];
    const std::uint32_t wi = code & kIndexMask;
    const Wall& w = model.walls[wi];
    const WallState& wst = st.walls[wi];
    const Vec3 c = P.x[i] + ws.image_shift[code >> kImageShift];
    if (w.kind != Wall::Kind::mesh) {
      const WallTouch touch = touch_analytic(w, wst, c);
      if (touch.gap < 0) {  // the centre is on the wall's solid side
        th.crossed.push_back({static_cast<std::uint32_t>(i), wi});
        if (L.active[k]) clear_history(L, static_cast<std::size_t>(k));
        L.active[k] = 0;
        ++k;
        continue;
      }
      bool touching = touch.gap < R;
      if constexpr (Law::kTension) touching = touch.gap < R || L.cohesion[k] > 0.0;
      if (touching) {
        wall_contact<Law, kTally>(model, st, ws, th, bt, i, c, static_cast<std::size_t>(k), wi, wst, touch);
        L.active[k] = 1;
      } else if (L.active[k]) {
        clear_history(L, static_cast<std::size_t>(k));
        L.active[k] = 0;
      }
      ++k;
      continue;
    }
    // a mesh: its candidate triangles for this image are consecutive
    std::int64_t kend = k + 1;
    while (kend < e && L.wall[kend] == code) ++kend;
    const int n = static_cast<int>(kend - k);
    if (me.cps.size() < static_cast<std::size_t>(n)) {
      me.cps.resize(static_cast<std::size_t>(n));
      me.accepted.resize(static_cast<std::size_t>(n));
    }
    const Vec3 c_B = wst.X_WB.to_body(c);
    // periodic translations of the domain, mesh frame (this step's): seams of a mesh spanning the period
    const Workspace::WallShifts& sh = ws.wall_shifts[wi];
    const double radius = Law::kTension ? R + ws.contact_reach_m : R;
    resolve_mesh_contacts(*w.mesh, c_B, radius, &L.feature[k], n, me.cps.data(), me.accepted.data(), ws.wall_cos_smooth[wi],
                          sh.shift, sh.count);
    if (w.mesh->closed() && in_solid_side(*w.mesh, c_B, &L.feature[k], n, me.cps.data(), me.accepted.data())) {
      th.crossed.push_back({static_cast<std::uint32_t>(i), wi});
      for (std::int64_t q = k; q < kend; ++q) {
        if (L.active[q]) clear_history(L, static_cast<std::size_t>(q));
        L.active[q] = 0;
      }
      k = kend;
      continue;
    }
    carry_patch_history(L, static_cast<std::size_t>(k), static_cast<std::size_t>(kend), me.accepted.data());
    for (int q = 0; q < n; ++q) {
      const std::size_t entry = static_cast<std::size_t>(k + q);
      if (!me.accepted[q]) {
        if (L.active[entry]) {
          clear_history(L, entry);
          L.active[entry] = 0;
        }
        continue;
      }
      const ClosestPoint& cp = me.cps[q];
      WallTouch touch;
      touch.gap = std::sqrt(cp.dist2);
      if constexpr (Law::kTension) {
        if (!(touch.gap < R || L.cohesion[entry] > 0.0)) {  // within the reach, but not holding
          if (L.active[entry]) {
            clear_history(L, entry);
            L.active[entry] = 0;
          }
          continue;
        }
      }
      Vec3 n_B = c_B - cp.point;
      if (touch.gap > 0) {
        n_B *= 1.0 / touch.gap;
      } else {  // centre on the surface: use the face normal
        const int t = L.feature[entry];
        n_B = normalized(cross(w.mesh->vertex(t, 1) - w.mesh->vertex(t, 0), w.mesh->vertex(t, 2) - w.mesh->vertex(t, 0)));
      }
      touch.n = rotate(wst.X_WB.q, n_B);
      touch.point = wst.X_WB.to_world(cp.point);
      wall_contact<Law, kTally>(model, st, ws, th, bt, i, c, entry, wi, wst, touch);
      L.active[entry] = 1;
    }
    k = kend;
  }
}

// This step's wall data the contacts read: each wall's moment point (world)
// and, in a periodic domain, the periodic translations in each mesh's frame.
inline void prepare_walls(const Model& model, const State& st, Workspace& ws) {
  const std::size_t nw = model.walls.size();
  ws.wall_moment_point.resize(nw);
  ws.wall_cos_smooth.resize(nw);
  ws.wall_shifts.resize(nw);
  for (std::size_t w = 0; w < nw; ++w) {
    const WallState& s = st.walls[w];
    const Quat& q = s.X_WB.q;  // unturned body frame (every fixed wall): no rotation
    ws.wall_moment_point[w] = q.w != 1.0 || q.x != 0.0 || q.y != 0.0 || q.z != 0.0
                                  ? s.X_WB.to_world(model.walls[w].moment_point)
                                  : s.X_WB.p + model.walls[w].moment_point;
    const double smooth = model.walls[w].smooth_angle_deg;
    ws.wall_cos_smooth[w] = smooth > 0 ? std::cos(smooth * (std::numbers::pi / 180)) : 2.0;
    Workspace::WallShifts& sh = ws.wall_shifts[w];
    sh.count = 0;
    if (model.walls[w].kind != Wall::Kind::mesh || !model.domain.any_periodic()) continue;
    for (std::uint32_t img = 0; img < 27; ++img) {
      const int sgn[3] = {static_cast<int>(img % 3) - 1, static_cast<int>(img / 3 % 3) - 1, static_cast<int>(img / 9) - 1};
      bool ok = img != kNoImage;
      for (int d = 0; d < 3; ++d) ok = ok && (sgn[d] == 0 || model.domain.periodic[static_cast<std::size_t>(d)]);
      if (ok) sh.shift[sh.count++] = rotate_inv(q, ws.image_shift[img]);
    }
  }
}

// Touching pairs gathered in structure-of-arrays form, so that the contact
// law runs as one branch-free loop over the batch, which the compiler turns
// into vector instructions (several contacts per instruction); the results
// are then added to the particles in the order the pairs were found.
//
// The candidates are sorted into touching and apart without a branch: each is
// written to the next slot of both lists and only one count advances.  Whether
// a candidate touches is unpredictable (about half do in a dense bed), and a
// mispredicted branch per candidate would serialise the loads of the next
// candidates' positions behind it.
struct PairBatch {
  static constexpr int kSize = 64;
  int n = 0;
  std::uint32_t i[kSize], j[kSize];
  std::int64_t k[kSize];                         // list slot (history)
  const PairCoeffs* pc[kSize];                   // several materials only
  double dx[kSize], dy[kSize], dz[kSize], r2[kSize];  // d = x_i - x_j (image)
  double ri[kSize], rj[kSize], mi[kSize], mj[kSize];
  double vx[kSize], vy[kSize], vz[kSize];        // v_i - v_j
  double wix[kSize], wiy[kSize], wiz[kSize], wjx[kSize], wjy[kSize], wjz[kSize];
  Vec3 xi[kSize], m_roll[2 * kSize];             // history, copied in and out (m_roll: kRollingSlots per contact)
  double coh[kSize];                             // the cohesion piece's history (kCohesionHistory <= 1)
  // force on i, torques on i and j, overlap / min radius
  double fx[kSize], fy[kSize], fz[kSize], tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  double ratio[kSize];
  double d_n[kSize], d_t[kSize], d_r[kSize];     // dissipated this step (J), kTally only
  // kTally only: the dissipative forces on i (normal dashpot, tangential) and the tangential one's
  // torques on i and j (Workspace::tally)
  double dnx[kSize], dny[kSize], dnz[kSize], dtx[kSize], dty[kSize], dtz[kSize];
  double dqix[kSize], dqiy[kSize], dqiz[kSize], dqjx[kSize], dqjy[kSize], dqjz[kSize];
  double drix[kSize], driy[kSize], driz[kSize], drjx[kSize], drjy[kSize], drjz[kSize];  // rolling (dissipative part)
  std::int64_t apart[kSize];                     // list slots of candidates found apart (history cleared)
};

template <class Law, bool kSingleMaterial, bool kTally>
void evaluate_pairs(PairBatch& __restrict bt, const PairCoeffs& pc0, double dt) {
  const int n = bt.n;
#pragma GCC ivdep
  for (int c = 0; c < n; ++c) {
    const double ri = bt.ri[c], rj = bt.rj[c], mi = bt.mi[c], mj = bt.mj[c];
    const double rsum = ri + rj;
    // 1/r = r (1/r2): the division runs beside the square root, not after it
    const double inv_r2 = 1.0 / bt.r2[c];
    const double r = std::sqrt(bt.r2[c]);
    ContactKinematics kin;
    kin.n = (r * inv_r2) * Vec3{bt.dx[c], bt.dy[c], bt.dz[c]};
    kin.delta = rsum - r;
    const double ai = ri - 0.5 * kin.delta, aj = rj - 0.5 * kin.delta;  // centre-to-contact arms
    const Vec3 wi{bt.wix[c], bt.wiy[c], bt.wiz[c]}, wj{bt.wjx[c], bt.wjy[c], bt.wjz[c]};
    kin.v_rel = Vec3{bt.vx[c], bt.vy[c], bt.vz[c]} - cross(ai * wi + aj * wj, kin.n);
    kin.w_rel = wi - wj;
    // m* = m_i m_j / (m_i + m_j), 1 / m* and 1 / delta from one division (delta rounds to 0
    // at first touch far from the origin, r2 < rsum^2 but r = rsum: 1 / delta is then not used)
    const double dq = kin.delta > 0.0 ? kin.delta : 1.0;
    const double mm = mi * mj, ms = mi + mj, q = 1.0 / (mm * ms * dq), qd = q * dq;
    kin.m_eff = mm * mm * qd;
    kin.inv_m_eff = ms * ms * qd;
    kin.inv_delta = kin.delta > 0.0 ? mm * ms * q : 0.0;
    kin.r_eff = ri * rj / rsum;
    if constexpr (Law::kNeedsInertia) kin.i_eff = 1.0 / (1.0 / (1.4 * mi * ri * ri) + 1.0 / (1.4 * mj * rj * rj));
    if constexpr (Law::kNeedsRadiusSum) kin.inv_r_sum = 1.0 / rsum;
    if constexpr (Law::kNeedsSpin) {
      kin.w_i = wi;
      kin.w_j = wj;
      kin.arm_i = ai;
      kin.arm_j = aj;
      kin.inv_inertia_i = 2.5 / (mi * ri * ri);  // solid spheres
      kin.inv_inertia_j = 2.5 / (mj * rj * rj);
    }
    ContactHistory h;
    if constexpr (Law::kTangentialHistory) h.xi = &bt.xi[c];
    if constexpr (Law::kRollingHistory) h.m_roll = &bt.m_roll[Law::kRollingSlots * c];
    if constexpr (Law::kCohesionHistory > 0) h.cohesion = &bt.coh[c];
    const PairCoeffs& pc = kSingleMaterial ? pc0 : *bt.pc[c];
    const ContactForce cf = Law::eval(pc, kin, dt, h);
    const Vec3 ftxn = cross(cf.f_t, kin.n);
    const Vec3 ti = ai * ftxn + cf.m_roll;
    Vec3 tj = aj * ftxn - cf.m_roll;  // (without rolling as before, to the sign of a zero)
    if constexpr (Law::kHasRolling) tj = aj * ftxn + cf.m_roll_j;
    bt.fx[c] = cf.force.x, bt.fy[c] = cf.force.y, bt.fz[c] = cf.force.z;
    bt.tix[c] = ti.x, bt.tiy[c] = ti.y, bt.tiz[c] = ti.z;
    bt.tjx[c] = tj.x, bt.tjy[c] = tj.y, bt.tjz[c] = tj.z;
    bt.ratio[c] = kin.delta / std::min(ri, rj);
    // (without the tally its terms are never read, and the compiler drops them)
    if constexpr (kTally) {
      bt.d_n[c] = cf.d_n, bt.d_t[c] = cf.d_t, bt.d_r[c] = cf.d_r;
      const Vec3 dn = cf.f_dn * kin.n, dxn = cross(cf.f_dt, kin.n), dqi = ai * dxn, dqj = aj * dxn;
      bt.dnx[c] = dn.x, bt.dny[c] = dn.y, bt.dnz[c] = dn.z;
      bt.dtx[c] = cf.f_dt.x, bt.dty[c] = cf.f_dt.y, bt.dtz[c] = cf.f_dt.z;
      bt.dqix[c] = dqi.x, bt.dqiy[c] = dqi.y, bt.dqiz[c] = dqi.z;
      bt.dqjx[c] = dqj.x, bt.dqjy[c] = dqj.y, bt.dqjz[c] = dqj.z;
      bt.drix[c] = cf.m_d.x, bt.driy[c] = cf.m_d.y, bt.driz[c] = cf.m_d.z;
      bt.drjx[c] = cf.m_d_j.x, bt.drjy[c] = cf.m_d_j.y, bt.drjz[c] = cf.m_d_j.z;
    }
  }
}

// One chunk of a force evaluation: the pair and wall contacts of its rows
// [row_begin[chunk], row_begin[chunk+1]); `member` is the team member running it (scratch).
template <class Law, bool kTally>
void chunk_contacts(const Model& model, State& st, Workspace& ws, int chunk, int member) {
  Particles& P = st.particles;
  PairList& L = st.pairs;
  const double dt = model.dt_s;
  const bool single_material = model.materials.size() == 1;
  const PairCoeffs& pc0 = model.materials.pair(0, 0);
  Workspace::Chunk& th = ws.chunks[static_cast<std::size_t>(chunk)];
  Workspace::Member& me = ws.members[static_cast<std::size_t>(member)];
  const std::int64_t a = ws.row_begin[static_cast<std::size_t>(chunk)], b = ws.row_begin[static_cast<std::size_t>(chunk) + 1];
  // clear this chunk's particles, side buffer and wall loads
  for (std::int64_t i = a; i < b; ++i) {
    P.f[i] = {};
    P.torque[i] = {};
  }
  std::fill(th.f.begin(), th.f.end(), Vec3{});
  std::fill(th.t.begin(), th.t.end(), Vec3{});
  [[maybe_unused]] Workspace::ParticleTally* const T = ws.tally.data();
  if constexpr (kTally) {
    for (std::int64_t i = a; i < b; ++i) T[i] = {};
    std::fill(th.tally.begin(), th.tally.end(), TallySums{});
  }
  for (auto& wl : th.wall_loads) wl = {};
  th.pair_contacts = th.wall_contacts = 0;
  th.max_overlap_ratio = 0;
  th.crossed.clear();
  for (double& d : th.dissipated_J) d = 0;

  // raw pointers and local counters: stores into the force arrays cannot then
  // alias the list bounds or the counters, which stay in registers
  Vec3* const f = P.f.data();
  Vec3* const tq = P.torque.data();
  const Vec3* const x = P.x.data();
  const Vec3* const v = P.v.data();
  const Vec3* const w = P.omega.data();
  const double* const radius = P.radius.data();
  const double* const mass = P.mass.data();
  const std::int32_t* const material = P.material.data();
  const std::int64_t* const offset = L.offset.data();
  const std::uint32_t* const partner = L.j.data();
  Vec3* const hist_xi = L.xi.data();
  Vec3* const hist_roll = L.m_roll.data();
  double* const hist_coh = L.cohesion.data();
  const std::array<Vec3, 27> image_shift = ws.image_shift;
  Vec3* const side_f = th.f.data();  // side buffers of particles [th.lo, th.hi)
  Vec3* const side_t = th.t.data();
  const std::size_t side_lo = static_cast<std::size_t>(th.lo);
  constexpr bool kHistory = Law::kTangentialHistory || Law::kRollingHistory || Law::kCohesionHistory > 0;
  std::int64_t pair_contacts = 0;
  double max_overlap_ratio = 0;
  double d_n = 0, d_t = 0, d_r = 0;  // dissipated in pair contacts, summed in a fixed order
  PairBatch batch;
  WallBatch walls;
  walls.rolling_on_wall = model.contact.rolling_torque_on_walls;
  if constexpr (kTally) walls.tally = T;
  int nb = 0;  // touching pairs in the batch (a local: the stores into the batch cannot alias it)
  int na = 0;  // apart candidates in batch.apart
  // the batch's contacts: gathered, evaluated, then added to both particles, history stored back
  auto flush = [&] {
    // first the wall contacts of the rows before (their sums were due at each row's end)
    flush_walls<Law, kTally>(walls, dt, st, ws, th, true);
    for (int c = 0; c < batch.n; ++c) {
      // the pair's geometry again (the same arithmetic as the distance test), its velocities, masses, history
      const std::size_t i = batch.i[c];
      const std::uint32_t code = partner[batch.k[c]];
      const std::uint32_t j = code & kIndexMask;
      const Vec3 d = x[i] - x[j] - image_shift[code >> kImageShift];
      batch.j[c] = j;
      batch.dx[c] = d.x, batch.dy[c] = d.y, batch.dz[c] = d.z;
      batch.r2[c] = norm2(d);
      batch.ri[c] = radius[i], batch.rj[c] = radius[j];
      batch.mi[c] = mass[i], batch.mj[c] = mass[j];
      const Vec3 dv = v[i] - v[j], wi = w[i], wj = w[j];
      batch.vx[c] = dv.x, batch.vy[c] = dv.y, batch.vz[c] = dv.z;
      batch.wix[c] = wi.x, batch.wiy[c] = wi.y, batch.wiz[c] = wi.z;
      batch.wjx[c] = wj.x, batch.wjy[c] = wj.y, batch.wjz[c] = wj.z;
      if constexpr (Law::kTangentialHistory) batch.xi[c] = hist_xi[batch.k[c]];
      if constexpr (Law::kRollingHistory)
        for (int q = 0; q < Law::kRollingSlots; ++q) batch.m_roll[Law::kRollingSlots * c + q] = hist_roll[Law::kRollingSlots * batch.k[c] + q];
      if constexpr (Law::kCohesionHistory > 0) batch.coh[c] = hist_coh[batch.k[c]];
      if (!single_material) batch.pc[c] = &model.materials.pair(material[i], material[j]);
    }
    if (single_material) evaluate_pairs<Law, true, kTally>(batch, pc0, dt);
    else evaluate_pairs<Law, false, kTally>(batch, pc0, dt);
    for (int c = 0; c < batch.n; ++c) {
      const std::size_t i = batch.i[c], j = batch.j[c];
      const Vec3 fc{batch.fx[c], batch.fy[c], batch.fz[c]};
      f[i] += fc;
      tq[i] += Vec3{batch.tix[c], batch.tiy[c], batch.tiz[c]};
      const Vec3 tj{batch.tjx[c], batch.tjy[c], batch.tjz[c]};
      if (static_cast<std::int64_t>(j) < b) {
        f[j] -= fc;
        tq[j] += tj;
      } else {
        side_f[j - side_lo] -= fc;
        side_t[j - side_lo] += tj;
      }
      if constexpr (kTally) {
        const Vec3 dn{batch.dnx[c], batch.dny[c], batch.dnz[c]}, dtf{batch.dtx[c], batch.dty[c], batch.dtz[c]};
        TallySums& si = T[i].pair;
        si.n += dn;
        si.t += dtf;
        si.tq += Vec3{batch.dqix[c], batch.dqiy[c], batch.dqiz[c]};
        si.r += Vec3{batch.drix[c], batch.driy[c], batch.driz[c]};
        TallySums& sj = static_cast<std::int64_t>(j) < b ? T[j].pair : th.tally[j - side_lo];
        sj.n -= dn;
        sj.t -= dtf;
        sj.tq += Vec3{batch.dqjx[c], batch.dqjy[c], batch.dqjz[c]};
        sj.r += Vec3{batch.drjx[c], batch.drjy[c], batch.drjz[c]};
      }
      if constexpr (Law::kTangentialHistory) hist_xi[batch.k[c]] = batch.xi[c];
      if constexpr (Law::kRollingHistory)
        for (int q = 0; q < Law::kRollingSlots; ++q) hist_roll[Law::kRollingSlots * batch.k[c] + q] = batch.m_roll[Law::kRollingSlots * c + q];
      if constexpr (Law::kCohesionHistory > 0) hist_coh[batch.k[c]] = batch.coh[c];
      max_overlap_ratio = std::max(max_overlap_ratio, batch.ratio[c]);
    }
    if constexpr (kTally) {
      // the batch's dissipation in four lanes (one vector add per four contacts), lanes then summed in order
      double ln[4] = {}, lt[4] = {}, lr[4] = {};
      int c = 0;
      for (; c + 4 <= batch.n; c += 4)
        for (int l = 0; l < 4; ++l) {
          ln[l] += batch.d_n[c + l];
          lt[l] += batch.d_t[c + l];
          lr[l] += batch.d_r[c + l];
        }
      for (int l = 0; c < batch.n; ++c, ++l) {
        ln[l] += batch.d_n[c];
        lt[l] += batch.d_t[c];
        lr[l] += batch.d_r[c];
      }
      d_n += (ln[0] + ln[1]) + (ln[2] + ln[3]);
      d_t += (lt[0] + lt[1]) + (lt[2] + lt[3]);
      d_r += (lr[0] + lr[1]) + (lr[2] + lr[3]);
    }
    pair_contacts += batch.n;
    batch.n = 0;
  };
  // candidates found apart lose their history
  auto clear_apart = [&] {
    for (int c = 0; c < na; ++c) {
      if constexpr (Law::kTangentialHistory) hist_xi[batch.apart[c]] = {};
      if constexpr (Law::kRollingHistory)
        for (int q = 0; q < Law::kRollingSlots; ++q) hist_roll[Law::kRollingSlots * batch.apart[c] + q] = {};
      if constexpr (Law::kCohesionHistory > 0) hist_coh[batch.apart[c]] = 0;
    }
    na = 0;
  };
  for (std::int64_t i = a; i < b; ++i) {
    const Vec3 xi = x[i];
    const double ri = radius[i];
    const std::int64_t kend = offset[i + 1];
    for (std::int64_t k = offset[i]; k < kend; ++k) {
      const std::uint32_t code = partner[k];
      const std::uint32_t j = code & kIndexMask;
      // d = x_i - x_j (image), n = d / |d| points from j to i
      const Vec3 d = xi - x[j] - image_shift[code >> kImageShift];
      const double rsum = ri + radius[j];
      const double r2 = norm2(d);
      bool apart = r2 >= rsum * rsum;
      if constexpr (Law::kTension) apart = apart && !(hist_coh[k] > 0.0);  // holding in tension (the law breaks it)
      // into both lists (the slot only); one count advances
      batch.i[nb] = static_cast<std::uint32_t>(i);
      batch.k[nb] = k;
      nb += apart ? 0 : 1;
      if constexpr (kHistory) {
        batch.apart[na] = k;
        na += apart ? 1 : 0;
        if (na == PairBatch::kSize) clear_apart();
      }
      if (nb == PairBatch::kSize) {
        batch.n = nb;
        flush();
        nb = 0;
      }
    }
    wall_forces<Law, kTally>(model, st, ws, th, me, walls, static_cast<std::size_t>(i));
  }
  if constexpr (kHistory) clear_apart();
  batch.n = nb;
  flush();
  th.pair_contacts += pair_contacts;
  th.max_overlap_ratio = std::max(th.max_overlap_ratio, max_overlap_ratio);
  if constexpr (kTally) th.dissipated_J[0] = d_n, th.dissipated_J[1] = d_t, th.dissipated_J[2] = d_r;
}

// One chunk after every chunk's contacts: the other chunks' side buffers added
// to its particles, in chunk order; with the tally, the second half of the
// dissipative forces' work; then the closing half kick.
//
// Velocity Verlet does the work of the force F evaluated at a step at the mean
// of the drift velocities before and after it, u and u + du, where du is the
// contact point's velocity change from the net force over the step (the
// closing half kick and the next opening one): dv = dt (F_i/m + g), dw = dt T_i/I.
// The contact laws count their dissipation at u (ContactForce::d_n, d_t); the
// rest is -1/2 dt F_d.du summed over contacts, per particle
// -1/2 dt (F_d,i.dv_i + T_d,i.dw_i) with F_d,i, T_d,i the dissipative forces on i
// and their torque, and -1/2 dt M_d,i.dw_i for the rolling moments
// (Workspace::tally).  Not included: a moving wall's own velocity change at the
// contact point (|w_wall| |v| dt, small against du).
template <bool kTally>
void chunk_finish(const Model& model, State& st, Workspace& ws, int chunk, int /*member*/) {
  Particles& P = st.particles;
  const std::size_t nchunks = ws.chunks.size();
  const std::int64_t a = ws.row_begin[static_cast<std::size_t>(chunk)], b = ws.row_begin[static_cast<std::size_t>(chunk) + 1];
  Vec3* const f = P.f.data();
  Vec3* const tq = P.torque.data();
  if (nchunks > 1) {
    for (std::size_t u = 0; u < nchunks; ++u) {
      const Workspace::Chunk& tu = ws.chunks[u];
      const std::int64_t lo = std::max(a, tu.lo), hi = std::min(b, tu.hi);
      for (std::int64_t i = lo; i < hi; ++i) {
        f[i] += tu.f[static_cast<std::size_t>(i - tu.lo)];
        tq[i] += tu.t[static_cast<std::size_t>(i - tu.lo)];
      }
      if constexpr (kTally) {
        for (std::int64_t i = lo; i < hi; ++i) {
          TallySums& s = ws.tally[static_cast<std::size_t>(i)].pair;
          const TallySums& o = tu.tally[static_cast<std::size_t>(i - tu.lo)];
          s.n += o.n;
          s.t += o.t;
          s.tq += o.tq;
          s.r += o.r;
        }
      }
    }
  }
  if constexpr (kTally) {
    const double dt = model.dt_s;
    const Vec3 g = model.gravity_m_s2;
    double pn = 0, pt = 0, pr = 0, wn = 0, wt = 0, wr = 0;
    for (std::int64_t i = a; i < b; ++i) {
      const Vec3 dv = dt * (P.inv_mass[i] * f[i] + g), dw = (dt * P.inv_inertia[i]) * tq[i];
      const Workspace::ParticleTally& s = ws.tally[static_cast<std::size_t>(i)];
      pn += dot(s.pair.n, dv);
      pt += dot(s.pair.t, dv) + dot(s.pair.tq, dw);
      pr += dot(s.pair.r, dw);
      wn += dot(s.wall.n, dv);
      wt += dot(s.wall.t, dv) + dot(s.wall.tq, dw);
      wr += dot(s.wall.r, dw);
    }
    Workspace::Chunk& th = ws.chunks[static_cast<std::size_t>(chunk)];
    th.dissipated_J[0] -= 0.5 * dt * pn;
    th.dissipated_J[1] -= 0.5 * dt * pt;
    th.dissipated_J[2] -= 0.5 * dt * pr;
    th.dissipated_J[3] -= 0.5 * dt * wn;
    th.dissipated_J[4] -= 0.5 * dt * wt;
    th.dissipated_J[5] -= 0.5 * dt * wr;
  }
  // the closing half kick of the step, fused: v += h (F/m + g), w += h T/I
  if (ws.kick_half_dt > 0) {
    const double hk = ws.kick_half_dt;
    const Vec3 g = model.gravity_m_s2;
    Vec3* const vv = P.v.data();
    Vec3* const ww = P.omega.data();
    const double* const inv_mass = P.inv_mass.data();
    const double* const inv_inertia = P.inv_inertia.data();
    for (std::int64_t i = a; i < b; ++i) {
      vv[i] += hk * (inv_mass[i] * f[i] + g);
      ww[i] += (hk * inv_inertia[i]) * tq[i];
    }
  }
}

// The force evaluation: every chunk's contacts, then the sums and the kick,
// both on instruction-set path P (dem/isa.hpp), run by the team; then the
// totals in chunk order.
template <class Law, isa::Path P, bool kTally>
void compute_forces(const Model& model, State& st, Workspace& ws, StepReport& rep) {
  const int nchunks = static_cast<int>(ws.chunks.size());
  const double dt = model.dt_s;
  prepare_walls(model, st, ws);
  auto job = [&](int phase, int chunk, int member) {
    if (phase == 0) isa::Clones<&chunk_contacts<Law, kTally>>::template run<P>(model, st, ws, chunk, member);
    else isa::Clones<&chunk_finish<kTally>>::template run<P>(model, st, ws, chunk, member);
  };
  ws.team->run(job, {nchunks, nchunks});

  // totals, in chunk order
  rep.pair_contacts = rep.wall_contacts = 0;
  rep.max_overlap_ratio = 0;
  rep.wall_loads.assign(model.walls.size(), WallLoad{});
  EnergyLedger& E = st.energy;
  for (const auto& th : ws.chunks) {
    rep.pair_contacts += th.pair_contacts;
    rep.wall_contacts += th.wall_contacts;
    rep.max_overlap_ratio = std::max(rep.max_overlap_ratio, th.max_overlap_ratio);
    for (std::size_t w = 0; w < model.walls.size(); ++w) {
      rep.wall_loads[w].force_N += th.wall_loads[w].force_N;
      rep.wall_loads[w].torque_Nm += th.wall_loads[w].torque_Nm;
    }
    if constexpr (kTally) {
      E.pair_normal_J += th.dissipated_J[0];
      E.pair_tangential_J += th.dissipated_J[1];
      E.pair_rolling_J += th.dissipated_J[2];
      E.wall_normal_J += th.dissipated_J[3];
      E.wall_tangential_J += th.dissipated_J[4];
      E.wall_rolling_J += th.dissipated_J[5];
    }
  }
  // work of the walls' motion on the particles this step: dt (F.v_wall(M) + T_M.w), F, T_M the particles' load on it
  E.wall_work_J.resize(model.walls.size(), 0.0);
  for (std::size_t w = 0; w < model.walls.size(); ++w) {
    const WallState& s = st.walls[w];
    if (model.walls[w].motion.kind == WallMotion::Kind::fixed) continue;
    const Vec3 v_M = s.velocity_at(s.X_WB.to_world(model.walls[w].moment_point));
    E.wall_work_J[w] -= dt * (dot(rep.wall_loads[w].force_N, v_M) + dot(rep.wall_loads[w].torque_Nm, s.w_WB));
  }
}

// Elastic energy stored in all contacts (J), from the current geometry and history.
template <class Law>
double contact_energy(const Model& model, const State& st, const Workspace& ws) {
  const Particles& P = st.particles;
  const PairList& L = st.pairs;
  double u = 0;
  const std::size_t n = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
      const std::uint32_t code = L.j[k];
      const std::size_t j = code & kIndexMask;
      const Vec3 d = P.x[i] - P.x[j] - ws.image_shift[code >> kImageShift];
      const double rsum = P.radius[i] + P.radius[j];
      const double r = norm(d);
      if (r >= rsum && !(Law::kTension && L.cohesion[k] > 0.0)) continue;
      const PairCoeffs& pc = model.materials.pair(P.material[i], P.material[j]);
      u += Law::energy(pc, P.radius[i] * P.radius[j] / rsum, 1.0 / rsum, rsum - r, L.xi.empty() ? nullptr : &L.xi[k],
                       L.m_roll.empty() ? nullptr : &L.m_roll[Law::kRollingSlots * k]);
    }
    const WallList& W = st.wall_contacts;
    for (std::int64_t k = W.offset[i]; k < W.offset[i + 1]; ++k) {
      if (!W.active[k]) continue;
      const std::uint32_t code = W.wall[k];
      const Wall& w = model.walls[code & kIndexMask];
      const WallState& ws_w = st.walls[code & kIndexMask];
      const Vec3 c = P.x[i] + ws.image_shift[code >> kImageShift];
      double gap, kappa = 0;
      if (w.kind == Wall::Kind::mesh) {
        const int t = W.feature[k];
        const Vec3 c_B = ws_w.X_WB.to_body(c);
        gap = std::sqrt(closest_point_on_triangle(c_B, w.mesh->vertex(t, 0), w.mesh->vertex(t, 1), w.mesh->vertex(t, 2)).dist2);
      } else {
        const WallTouch t = touch_analytic(w, ws_w, c);
        gap = t.gap, kappa = t.curvature_1_m;
      }
      if (gap >= P.radius[i] && !(Law::kTension && W.cohesion[k] > 0.0)) continue;
      const PairCoeffs& pc = model.materials.pair(P.material[i], w.material);
      u += Law::energy(pc, wall_contact_radius(P.radius[i], kappa), 0.0, P.radius[i] - gap, W.xi.empty() ? nullptr : &W.xi[k],
                       W.m_roll.empty() ? nullptr : &W.m_roll[Law::kRollingSlots * k]);
    }
  }
  return u;
}

// How far beyond touching a contact of the law may hold in tension (m), for
// contacts of R* up to r_max: the largest over the pairs of materials.
template <class Law>
double contact_reach(const MaterialTable& t, double r_max) {
  double reach = 0;
  for (int a = 0; a < t.size(); ++a)
    for (int b = 0; b < t.size(); ++b) reach = std::max(reach, Law::Cohesion::reach(t.pair(a, b), r_max));
  return reach;
}

}  // namespace augur::dem::detail
