// Neighbour and wall-candidate lists (Verlet lists on a cell grid).
//
//   1. periodic coordinates are wrapped into the box
//   2. particles are binned into cells at least 2 R_max + skin wide and
//      reordered by cell, so neighbours sit close in memory
//   3. row i lists every j > i closer than R_i + R_j + skin + reach (27-cell
//      stencil, periodic images by shift code), and every wall triangle or
//      analytic wall closer than R_i + skin + reach; reach is how far beyond
//      touching a contact of the law may hold in tension (0 for most laws;
//      JKR's break distance), so that a contact held at a negative overlap is
//      always a candidate, and one found beyond R + reach cannot be held
//   4. contact history moves from the old lists to the new by each particle's
//      slot at the previous build (pair orientation flips flip the sign)
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem/simulation.hpp"

namespace augur::dem {

namespace {

struct Grid {
  Vec3 lo;
  Vec3 cell;       // cell size per axis
  int n[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};
  // axes from the fastest-varying to the slowest in the cell index: fewest
  // cells first, so that in a flat bed the neighbours across its wide extent
  // sit n_small x n_mid cells apart in memory, not n_x x n_y (caches at large N)
  int ax[3] = {0, 1, 2};
  int key(const int c[3]) const { return c[ax[0]] + n[ax[0]] * (c[ax[1]] + n[ax[1]] * c[ax[2]]); }
  void coords(int k, int c[3]) const {
    c[ax[0]] = k % n[ax[0]];
    c[ax[1]] = k / n[ax[0]] % n[ax[1]];
    c[ax[2]] = k / (n[ax[0]] * n[ax[1]]);
  }
  int index(const Vec3& x) const {
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lo[d]) / cell[d])), 0, n[d] - 1);
    return key(c);
  }
};

// position in row `row` of the old list whose partner is `partner`, or -1
std::int64_t find_in_row(const PairList& L, std::int32_t row, std::int32_t partner) {
  for (std::int64_t k = L.offset[row]; k < L.offset[row + 1]; ++k)
    if (static_cast<std::int32_t>(L.j[k] & kIndexMask) == partner) return k;
  return -1;
}

}  // namespace

void Simulation::rebuild_lists() {
  Particles& P = state_.particles;
  const Domain& D = model_.domain;
  const std::size_t n = P.size();
  const Vec3 L = D.length();

  // 1. wrap periodic coordinates
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      if (!D.periodic[d]) continue;
      double& c = P.x[i][d];
      while (c >= D.hi[d]) c -= L[d];
      while (c < D.lo[d]) c += L[d];
    }

  // 2. grid over the particles' extent (whole length along periodic axes)
  double rmax = model_.max_radius_m;
  Vec3 plo = D.lo, phi = D.hi;
  if (n > 0) {
    plo = phi = P.x[0];
    for (std::size_t i = 0; i < n; ++i) {
      rmax = std::max(rmax, P.radius[i]);
      plo = cwise_min(plo, P.x[i]);
      phi = cwise_max(phi, P.x[i]);
    }
  }
  // the candidates' margin beyond touching: the skin, plus the law's reach in tension
  ws_.contact_reach_m = contact_reach_(model_.materials, largest_contact_radius(model_.walls, rmax));
  const double skin = model_.skin_m + ws_.contact_reach_m;
  Grid g;
  double h = 2 * rmax + skin;
  for (;;) {
    std::size_t cells = 1;
    for (int d = 0; d < 3; ++d) {
      g.periodic[d] = D.periodic[d];
      const double lo = D.periodic[d] ? D.lo[d] : plo[d];
      const double len = D.periodic[d] ? L[d] : phi[d] - plo[d];
      g.lo[d] = lo;
      g.n[d] = std::max(1, static_cast<int>(std::floor(len / h)));
      if (D.periodic[d] && g.n[d] < 3) {
        if (len < 3 * (2 * rmax + skin))
          throw std::invalid_argument("periodic length along axis " + std::to_string(d) + " (" + std::to_string(len) +
                                      " m) is shorter than 3 x (largest diameter + skin); enlarge the domain");
        g.n[d] = 3;
      }
      g.cell[d] = len > 0 ? len / g.n[d] : h;
      cells *= static_cast<std::size_t>(g.n[d]);
    }
    if (cells <= std::max<std::size_t>(64, 4 * n)) break;
    h *= 1.25;  // sparse system: fewer, larger cells
  }
  std::stable_sort(g.ax, g.ax + 3, [&](int p, int q) { return g.n[p] < g.n[q]; });
  const int ncell = g.n[0] * g.n[1] * g.n[2];

  // bin and reorder by cell (counting sort, stable)
  std::vector<std::int32_t> cell_of(n);
  ws_.cell_start.assign(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = g.index(P.x[i]);
    ++ws_.cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (int c = 0; c < ncell; ++c) ws_.cell_start[c + 1] += ws_.cell_start[c];
  ws_.order.resize(n);
  {
    std::vector<std::int32_t> fill(ws_.cell_start.begin(), ws_.cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) ws_.order[static_cast<std::size_t>(fill[cell_of[i]]++)] = static_cast<std::int32_t>(i);
  }
  P.permute(ws_.order);
  for (std::size_t k = 0; k < n; ++k) cell_of[k] = g.index(P.x[k]);

  // image shifts
  for (std::uint32_t code = 0; code < 27; ++code)
    ws_.image_shift[code] = {(static_cast<int>(code % 3) - 1) * L.x, (static_cast<int>(code / 3 % 3) - 1) * L.y,
                             (static_cast<int>(code / 9) - 1) * L.z};

  // 3. rows, built by the team over contiguous particle ranges (the rows do not depend on the split)
  std::swap(ws_.old_pairs, state_.pairs);
  std::swap(ws_.old_walls, state_.wall_contacts);
  PairList& NL = state_.pairs;
  WallList& WL = state_.wall_contacts;
  NL.offset.assign(n + 1, 0);
  WL.offset.assign(n + 1, 0);
  const int nt = chunk_count();
  std::vector<std::vector<std::uint32_t>> tj(static_cast<std::size_t>(nt)), tw(static_cast<std::size_t>(nt));
  std::vector<std::vector<std::int32_t>> tf(static_cast<std::size_t>(nt));
  const std::size_t nwalls = model_.walls.size();

  auto rows = [&](int, int t, int member) {
    const std::size_t a = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const std::size_t b = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
    auto& my_j = tj[static_cast<std::size_t>(t)];
    auto& my_w = tw[static_cast<std::size_t>(t)];
    auto& my_f = tf[static_cast<std::size_t>(t)];
    std::vector<int>& tris = ws_.members[static_cast<std::size_t>(member)].tris;
    for (std::size_t i = a; i < b; ++i) {
      const int c = cell_of[i];
      int ci[3];
      g.coords(c, ci);
      const double ri = P.radius[i];
      const std::size_t row_start = my_j.size();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int dd[3] = {dx, dy, dz};
            int cc[3], img[3];
            bool skip = false;
            for (int d = 0; d < 3; ++d) {
              cc[d] = ci[d] + dd[d];
              img[d] = 0;
              if (cc[d] < 0 || cc[d] >= g.n[d]) {
                if (!g.periodic[d]) { skip = true; break; }
                img[d] = cc[d] < 0 ? -1 : 1;  // neighbour cell is the wrapped image
                cc[d] -= img[d] * g.n[d];
              }
            }
            if (skip) continue;
            const int nc = g.key(cc);
            const std::uint32_t code = static_cast<std::uint32_t>((img[0] + 1) + 3 * (img[1] + 1) + 9 * (img[2] + 1));
            const Vec3 shift = ws_.image_shift[code];
            for (std::int32_t j = ws_.cell_start[nc]; j < ws_.cell_start[nc + 1]; ++j) {
              if (static_cast<std::size_t>(j) <= i) continue;
              const double cut = ri + P.radius[j] + skin;
              if (norm2(P.x[i] - P.x[j] - shift) < cut * cut) my_j.push_back(pack(static_cast<std::uint32_t>(j), code));
            }
          }
      // deterministic row order: by partner index, then image
      std::sort(my_j.begin() + static_cast<long>(row_start), my_j.end(),
                [](std::uint32_t x, std::uint32_t y) { return (x & kIndexMask) != (y & kIndexMask) ? (x & kIndexMask) < (y & kIndexMask) : x < y; });
      NL.offset[i + 1] = static_cast<std::int64_t>(my_j.size() - row_start);

      // wall candidates: the particle and its periodic images near the box faces
      const std::size_t wrow_start = my_w.size();
      const double wcut = ri + skin;
      std::uint32_t images[8];
      int nimg = 0;
      {
        int opts[3][2], nopt[3];
        for (int d = 0; d < 3; ++d) {
          nopt[d] = 1;
          opts[d][0] = 0;
          if (!g.periodic[d]) continue;
          const double reach = 2 * rmax + skin;
          if (P.x[i][d] - D.lo[d] < reach) opts[d][nopt[d]++] = 1;
          else if (D.hi[d] - P.x[i][d] < reach) opts[d][nopt[d]++] = -1;
        }
        for (int x0 = 0; x0 < nopt[0]; ++x0)
          for (int y0 = 0; y0 < nopt[1]; ++y0)
            for (int z0 = 0; z0 < nopt[2]; ++z0)
              images[nimg++] = static_cast<std::uint32_t>((opts[0][x0] + 1) + 3 * (opts[1][y0] + 1) + 9 * (opts[2][z0] + 1));
        for (int p = 1; p < nimg; ++p)  // insertion sort: at most 8 codes
          for (int q = p; q > 0 && images[q - 1] > images[q]; --q) std::swap(images[q - 1], images[q]);
      }
      // rows ordered by (image, wall, triangle): the numeric order of the packed codes
      for (int q = 0; q < nimg; ++q) {
        const Vec3 ximg = P.x[i] + ws_.image_shift[images[q]];
        for (std::size_t w = 0; w < nwalls; ++w) {
          const Wall& wall = model_.walls[w];
          const WallState& wst = state_.walls[w];
          const std::uint32_t code = pack(static_cast<std::uint32_t>(w), images[q]);
          if (wall.kind != Wall::Kind::mesh) {
            // An analytic wall is one unbounded surface, not a periodic array:
            // along a periodic axis it is either invariant (a floor under a
            // periodic box: every image sees the same contact, which would be
            // counted once per image, doubling the force near the box faces)
            // or not periodic at all.  Only the particle itself touches it.
            if (images[q] != kNoImage) continue;
            const double gap = touch_analytic(wall, wst, ximg).gap;
            if (gap < wcut && gap > -wcut) {
              my_w.push_back(code);
              my_f.push_back(-1);
            }
            continue;
          }
          tris.clear();
          wall.mesh->triangles_near(wst.X_WB.to_body(ximg), wcut, tris);
          for (int tri : tris) {
            my_w.push_back(code);
            my_f.push_back(tri);
          }
        }
      }
      WL.offset[i + 1] = static_cast<std::int64_t>(my_w.size() - wrow_start);
    }
  };
  team_->run(rows, {nt});
  for (std::size_t i = 0; i < n; ++i) {
    NL.offset[i + 1] += NL.offset[i];
    WL.offset[i + 1] += WL.offset[i];
  }
  NL.j.clear();
  WL.wall.clear();
  WL.feature.clear();
  for (int t = 0; t < nt; ++t) {
    NL.j.insert(NL.j.end(), tj[t].begin(), tj[t].end());
    WL.wall.insert(WL.wall.end(), tw[t].begin(), tw[t].end());
    WL.feature.insert(WL.feature.end(), tf[t].begin(), tf[t].end());
  }
  const std::size_t npairs = NL.j.size(), nwe = WL.wall.size();
  NL.xi.assign(tangential_history_ ? npairs : 0, Vec3{});
  const std::size_t nr = static_cast<std::size_t>(rolling_history_);  // moments per contact
  NL.m_roll.assign(nr * npairs, Vec3{});
  const std::size_t nc = static_cast<std::size_t>(cohesion_history_);
  NL.cohesion.assign(nc * npairs, 0.0);
  WL.active.assign(nwe, 0);
  WL.xi.assign(tangential_history_ ? nwe : 0, Vec3{});
  WL.m_roll.assign(nr * nwe, Vec3{});
  WL.cohesion.assign(nc * nwe, 0.0);

  // 4. carry history over by the slots of the previous build
  const PairList& OL = ws_.old_pairs;
  const WallList& OW = ws_.old_walls;
  const bool have_old = !OL.offset.empty();
  // a history the old lists lack (a state saved under another contact law) starts at zero
  const bool old_xi = OL.xi.size() == OL.j.size(), old_roll = OL.m_roll.size() == nr * OL.j.size();
  const bool old_coh = OL.cohesion.size() == nc * OL.j.size();
  const bool old_wxi = OW.xi.size() == OW.wall.size(), old_wroll = OW.m_roll.size() == nr * OW.wall.size();
  const bool old_wcoh = OW.cohesion.size() == nc * OW.wall.size();
  auto carry = [&](int, int t, int) {
    const std::size_t a = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const std::size_t b = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
    for (std::size_t i = a; i < b; ++i) {
      const std::int32_t oi = P.build_slot[i];
      if (!have_old || oi < 0) continue;
      if (tangential_history_ || rolling_history_ || nc > 0) {
        for (std::int64_t k = NL.offset[i]; k < NL.offset[i + 1]; ++k) {
          const std::int32_t oj = P.build_slot[NL.j[k] & kIndexMask];
          if (oj < 0) continue;
          double sign = 1;
          std::int64_t ok = find_in_row(OL, oi, oj);
          if (ok < 0) {
            ok = find_in_row(OL, oj, oi);
            sign = -1;
          }
          if (ok < 0) continue;
          if (tangential_history_ && old_xi) NL.xi[k] = sign * OL.xi[ok];
          // one moment is i's on the pair (the other body's is its negative): it changes sign with
          // the pair's order; two are i's and j's: they trade places
          if (nr == 1 && old_roll) NL.m_roll[k] = sign * OL.m_roll[ok];
          if (nr == 2 && old_roll) {
            const std::size_t a0 = sign > 0 ? 0 : 1;
            NL.m_roll[2 * k] = OL.m_roll[2 * ok + a0];
            NL.m_roll[2 * k + 1] = OL.m_roll[2 * ok + 1 - a0];
          }
          if (old_coh)
            for (std::size_t q = 0; q < nc; ++q) NL.cohesion[nc * static_cast<std::size_t>(k) + q] = OL.cohesion[nc * static_cast<std::size_t>(ok) + q];
        }
      }
      // wall entries: same wall, image and triangle
      std::int64_t q = OW.offset[oi];
      for (std::int64_t k = WL.offset[i]; k < WL.offset[i + 1]; ++k) {
        while (q < OW.offset[oi + 1] && (OW.wall[q] < WL.wall[k] || (OW.wall[q] == WL.wall[k] && OW.feature[q] < WL.feature[k]))) ++q;
        if (q < OW.offset[oi + 1] && OW.wall[q] == WL.wall[k] && OW.feature[q] == WL.feature[k]) {
          WL.active[k] = OW.active[q];
          if (tangential_history_ && old_wxi) WL.xi[k] = OW.xi[q];
          if (old_wroll)
            for (std::size_t c = 0; c < nr; ++c) WL.m_roll[nr * static_cast<std::size_t>(k) + c] = OW.m_roll[nr * static_cast<std::size_t>(q) + c];
          if (old_wcoh)
            for (std::size_t c = 0; c < nc; ++c) WL.cohesion[nc * static_cast<std::size_t>(k) + c] = OW.cohesion[nc * static_cast<std::size_t>(q) + c];
        }
      }
    }
  };
  team_->run(carry, {nt});

  // the new reference configuration
  for (std::size_t i = 0; i < n; ++i) {
    P.build_slot[i] = static_cast<std::int32_t>(i);
    P.x_build[i] = P.x[i];
  }
  for (auto& w : state_.walls) w.X_WB_build = w.X_WB;
  ++state_.list_builds;
  state_.lists_valid = true;
  partition_threads();
}

}  // namespace augur::dem
