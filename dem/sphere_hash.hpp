#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::dem {

// A hash grid of spheres for overlap tests: insertion's free places, a bed's
// solid points (a point is a sphere of radius 0).  The cell must be at least
// the largest r + r_stored asked for.
class SphereHash {
 public:
  explicit SphereHash(double cell) : cell_(cell) {}
  void add(const Vec3& c, double r) {
    const auto i = static_cast<std::int32_t>(centres_.size());
    centres_.push_back(c);
    radii_.push_back(r);
    cells_[key(c)].push_back(i);
  }
  // true if a sphere (c, r) overlaps a stored sphere (r + its radius no larger than the cell)
  bool overlaps(const Vec3& c, double r) const {
    const long ix = coord(c.x), iy = coord(c.y), iz = coord(c.z);
    for (long z = iz - 1; z <= iz + 1; ++z)
      for (long y = iy - 1; y <= iy + 1; ++y)
        for (long x = ix - 1; x <= ix + 1; ++x) {
          const auto it = cells_.find(pack(x, y, z));
          if (it == cells_.end()) continue;
          for (const std::int32_t k : it->second) {
            const double s = r + radii_[static_cast<std::size_t>(k)];
            if (norm2(c - centres_[static_cast<std::size_t>(k)]) < s * s) return true;
          }
        }
    return false;
  }

 private:
  long coord(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static std::int64_t pack(long x, long y, long z) {
    return ((static_cast<std::int64_t>(x) & 0x1FFFFF) << 42) | ((static_cast<std::int64_t>(y) & 0x1FFFFF) << 21) |
           (static_cast<std::int64_t>(z) & 0x1FFFFF);
  }
  std::int64_t key(const Vec3& c) const { return pack(coord(c.x), coord(c.y), coord(c.z)); }
  double cell_;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells_;
};

}  // namespace augur::dem
