#include "dem/trimesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace augur::dem {

TriMesh::TriMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)), tris_(std::move(triangles)) {
  build();
}

void TriMesh::scale(double s) {
  for (auto& v : vertices_) v *= s;
  build();
}

void TriMesh::build() {
  issues_.clear();
  const int nv = static_cast<int>(vertices_.size());
  const int nt = static_cast<int>(tris_.size());
  if (nt == 0) issues_.push_back({"mesh has no triangles", -1});
  for (const auto& p : vertices_)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      issues_.push_back({"non-finite vertex coordinate", -1});
      break;
    }
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (tris_[t][k] < 0 || tris_[t][k] >= nv) {
        issues_.push_back({"vertex index out of range", t});
        tris_[t] = {0, 0, 0};
      }
  if (nv == 0 || !issues_.empty()) return;

  // bounds and edge lengths
  lo_ = hi_ = vertices_[0];
  for (const auto& p : vertices_) { lo_ = cwise_min(lo_, p); hi_ = cwise_max(hi_, p); }
  const double diag = norm(hi_ - lo_);
  if (!std::isfinite(diag)) {  // e.g. +-1e300: the grid below would cast inf to int (found by fuzz_ply)
    issues_.push_back({"coordinates so large that the mesh's extent overflows", -1});
    return;
  }

  // edges: sort the (min, max) vertex pairs of every triangle side
  struct Side { int a, b, tri, k; };
  std::vector<Side> sides;
  sides.reserve(static_cast<size_t>(3 * nt));
  double sum_len = 0;
  max_edge_ = 0;
  min_edge_ = INFINITY;
  for (int t = 0; t < nt; ++t) {
    const auto& tr = tris_[t];
    const double area2 = norm(cross(vertices_[tr[1]] - vertices_[tr[0]], vertices_[tr[2]] - vertices_[tr[0]]));
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2] || area2 <= 1e-12 * diag * diag)
      issues_.push_back({"degenerate triangle (zero area or repeated vertex)", t});
    for (int k = 0; k < 3; ++k) {
      const int a = tr[k], b = tr[(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), t, k});
      const double len = norm(vertices_[a] - vertices_[b]);
      sum_len += len;
      max_edge_ = std::max(max_edge_, len);
      min_edge_ = std::min(min_edge_, len);
    }
  }
  mean_edge_ = sum_len / (3.0 * nt);
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.tri < y.tri);
  });
  tri_edges_.assign(static_cast<size_t>(nt), {-1, -1, -1});
  edge_off_.assign(1, 0);
  edge_tris_.clear();
  open_edges_ = 0;
  int shared_by_more = 0;
  for (size_t s = 0; s < sides.size();) {
    size_t e = s;
    while (e < sides.size() && sides[e].a == sides[s].a && sides[e].b == sides[s].b) ++e;
    const int id = static_cast<int>(edge_off_.size()) - 1;
    for (size_t q = s; q < e; ++q) {
      tri_edges_[sides[q].tri][sides[q].k] = id;
      edge_tris_.push_back(sides[q].tri);
    }
    if (e - s == 1) ++open_edges_;
    if (e - s > 2) ++shared_by_more;
    if (e - s == 2) {
      // consistent winding: the two triangles traverse the shared edge in opposite directions
      const auto& t0 = tris_[sides[s].tri];
      const auto& t1 = tris_[sides[s + 1].tri];
      const bool fwd0 = t0[sides[s].k] == sides[s].a;
      const bool fwd1 = t1[sides[s + 1].k] == sides[s + 1].a;
      if (fwd0 == fwd1 && sides[s].tri != sides[s + 1].tri)
        issues_.push_back({"inconsistent winding with neighbouring triangle " + std::to_string(sides[s].tri),
                           sides[s + 1].tri});
    }
    edge_off_.push_back(static_cast<int>(edge_tris_.size()));
    s = e;
  }

  // vertex -> triangles
  vert_off_.assign(static_cast<size_t>(nv + 1), 0);
  for (const auto& tr : tris_)
    for (int k = 0; k < 3; ++k) ++vert_off_[static_cast<size_t>(tr[k] + 1)];
  for (int v = 0; v < nv; ++v) vert_off_[v + 1] += vert_off_[v];
  vert_tris_.assign(static_cast<size_t>(vert_off_[nv]), 0);
  {
    std::vector<int> fill(vert_off_.begin(), vert_off_.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) vert_tris_[static_cast<size_t>(fill[tris_[t][k]]++)] = t;
  }

  // planes: unit normal and offset per triangle (zero for a degenerate one)
  planes_.resize(static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    const Vec3 a = vertex(t, 0), nn = cross(vertex(t, 1) - a, vertex(t, 2) - a);
    const double l = norm(nn);
    const Vec3 u = l > 0 ? (1 / l) * nn : Vec3{};
    planes_[static_cast<size_t>(t)] = {u.x, u.y, u.z, dot(u, a)};
  }

  // a closed mesh's side: enclosed volume and pseudo-normals
  closed_ = issues_.empty() && open_edges_ == 0 && shared_by_more == 0;
  volume_ = 0;
  edge_normal_.clear();
  vertex_normal_.clear();
  if (closed_) {
    edge_normal_.assign(static_cast<size_t>(num_edges()), Vec3{});
    vertex_normal_.assign(static_cast<size_t>(nv), Vec3{});
    for (int t = 0; t < nt; ++t) {
      const auto& q = planes_[static_cast<size_t>(t)];
      const Vec3 n{q[0], q[1], q[2]};
      volume_ += dot(vertex(t, 0), cross(vertex(t, 1), vertex(t, 2))) / 6.0;
      for (int k = 0; k < 3; ++k) {
        edge_normal_[static_cast<size_t>(tri_edges_[t][k])] += n;
        // the angle of the triangle at vertex k weights its normal there
        const Vec3 a = vertex(t, k), e1 = vertex(t, (k + 1) % 3) - a, e2 = vertex(t, (k + 2) % 3) - a;
        vertex_normal_[static_cast<size_t>(tris_[t][k])] += std::atan2(norm(cross(e1, e2)), dot(e1, e2)) * n;
      }
    }
  }

  // query grid: cells about one mean edge long, at most ~4M cells
  cell_ = std::max(mean_edge_, diag / 160.0);
  if (!(cell_ > 0)) cell_ = 1;
  const double pad = 1e-9 * (diag > 0 ? diag : 1);
  grid_lo_ = lo_ - Vec3{pad, pad, pad};
  for (int d = 0; d < 3; ++d) gn_[d] = std::max(1, static_cast<int>(std::ceil((hi_[d] - lo_[d] + 2 * pad) / cell_)));
  const size_t ncell = static_cast<size_t>(gn_[0]) * gn_[1] * gn_[2];
  auto cell_range = [&](const Vec3& lo, const Vec3& hi, int i0[3], int i1[3]) {
    for (int d = 0; d < 3; ++d) {
      i0[d] = std::clamp(static_cast<int>(std::floor((lo[d] - grid_lo_[d]) / cell_)), 0, gn_[d] - 1);
      i1[d] = std::clamp(static_cast<int>(std::floor((hi[d] - grid_lo_[d]) / cell_)), 0, gn_[d] - 1);
    }
  };
  cell_off_.assign(ncell + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (size_t c = 0; c < ncell; ++c) cell_off_[c + 1] += cell_off_[c];
      cell_tris_.assign(static_cast<size_t>(cell_off_[ncell]), 0);
      fill.assign(cell_off_.begin(), cell_off_.end() - 1);
    }
    for (int t = 0; t < nt; ++t) {
      const Vec3 a = vertex(t, 0), b = vertex(t, 1), c = vertex(t, 2);
      int i0[3], i1[3];
      cell_range(cwise_min(a, cwise_min(b, c)), cwise_max(a, cwise_max(b, c)), i0, i1);
      for (int z = i0[2]; z <= i1[2]; ++z)
        for (int y = i0[1]; y <= i1[1]; ++y)
          for (int x = i0[0]; x <= i1[0]; ++x) {
            const size_t cid = static_cast<size_t>(x) + gn_[0] * (static_cast<size_t>(y) + gn_[1] * static_cast<size_t>(z));
            if (pass == 0) ++cell_off_[cid + 1];
            else cell_tris_[static_cast<size_t>(fill[cid]++)] = t;
          }
    }
  }
}

void TriMesh::triangles_near(const Vec3& p, double r, std::vector<int>& out) const {
  if (cell_off_.empty()) return;
  int i0[3], i1[3];
  for (int d = 0; d < 3; ++d) {
    const double lo = (p[d] - r - grid_lo_[d]) / cell_, hi = (p[d] + r - grid_lo_[d]) / cell_;
    if (hi < 0 || lo >= gn_[d]) return;  // sphere box misses the mesh box
    i0[d] = std::max(0, static_cast<int>(std::floor(lo)));
    i1[d] = std::min(gn_[d] - 1, static_cast<int>(std::floor(hi)));
  }
  const size_t first = out.size();
  for (int z = i0[2]; z <= i1[2]; ++z)
    for (int y = i0[1]; y <= i1[1]; ++y)
      for (int x = i0[0]; x <= i1[0]; ++x) {
        const size_t cid = static_cast<size_t>(x) + gn_[0] * (static_cast<size_t>(y) + gn_[1] * static_cast<size_t>(z));
        for (int k = cell_off_[cid]; k < cell_off_[cid + 1]; ++k) out.push_back(cell_tris_[static_cast<size_t>(k)]);
      }
  std::sort(out.begin() + static_cast<long>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<long>(first), out.end()), out.end());
  // exact distance filter
  size_t w = first;
  for (size_t k = first; k < out.size(); ++k) {
    const int t = out[k];
    if (closest_point_on_triangle(p, vertex(t, 0), vertex(t, 1), vertex(t, 2)).dist2 < r * r) out[w++] = t;
  }
  out.resize(w);
}

double TriMesh::side(int t, const ClosestPoint& cp, const Vec3& p) const {
  if (!closed_) return 0;
  Vec3 n;
  switch (cp.feature) {
    case Feature::face: return plane_distance(t, p);
    case Feature::edge: n = edge_normal_[static_cast<size_t>(edge_id(t, cp.local))]; break;
    case Feature::vertex: n = vertex_normal_[static_cast<size_t>(vertex_id(t, cp.local))]; break;
  }
  return dot(p - cp.point, n);
}

bool TriMesh::in_solid(const Vec3& p) const {
  if (!closed_ || cell_off_.empty()) return false;
  for (int d = 0; d < 3; ++d)
    if (p[d] < lo_[d] || p[d] > hi_[d]) return volume_ < 0;  // beyond the bounds: in the solid of inward normals only
  std::vector<int> near;
  const double span = norm(hi_ - lo_);
  for (double r = std::max(cell_, 1e-9 * span); near.empty(); r *= 2) {
    triangles_near(p, r, near);
    if (r > 2 * span) return volume_ < 0;
  }
  int best = -1;
  ClosestPoint cp;
  for (const int t : near) {
    const ClosestPoint c = closest_point_on_triangle(p, vertex(t, 0), vertex(t, 1), vertex(t, 2));
    if (best < 0 || c.dist2 < cp.dist2) best = t, cp = c;
  }
  return side(best, cp, p) < 0;
}

TriMesh load_mesh(const std::string& path, double unit_scale) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("mesh file '" + path + "' does not exist");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))  // assimp would block on a FIFO
    throw std::runtime_error("'" + path + "' is not a regular file (a folder, FIFO or device)");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_DropNormals);  // STL normals would keep vertices apart
  if (!scene || !scene->mRootNode || scene->mNumMeshes == 0)
    throw std::runtime_error("cannot read mesh file '" + path + "': " + importer.GetErrorString());
  std::vector<Vec3> verts;
  std::vector<std::array<int, 3>> tris;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(verts.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      verts.push_back(unit_scale * Vec3{mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z});
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      tris.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                      base + static_cast<int>(face.mIndices[2])});
    }
  }
  if (tris.empty()) throw std::runtime_error("mesh file '" + path + "' contains no triangles");
  return TriMesh(std::move(verts), std::move(tris));
}

}  // namespace augur::dem
