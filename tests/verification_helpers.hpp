// Shared helpers of the verification tests (test_chung_ooi, test_rolling,
// test_mesh_contact, test_conservation, test_packing): reference-data CSV
// reading, single-impact drivers and particle look-up by id.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/simulation.hpp"

namespace augur::dem::testing {

// ---------------------------------------------------------------- CSV ----
// A small RFC-4180 reader (quoted fields, commas inside quotes).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    throw std::runtime_error("csv: no column '" + name + "'");
  }
  double num(std::size_t row, const std::string& col) const { return std::stod(rows[row][static_cast<std::size_t>(column(col))]); }
  const std::string& str(std::size_t row, const std::string& col) const {
    return rows[row][static_cast<std::size_t>(column(col))];
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted) {
      if (ch == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cur += '"';
        ++k;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

inline Csv read_reference_csv(const std::string& file) {
  const std::string path = std::string(AUGUR_REFERENCE_DIR) + "/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference file " + path);
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = split_csv_line(line);
  while (std::getline(in, line))
    if (!line.empty() && line != "\r") csv.rows.push_back(split_csv_line(line));
  return csv;
}

// ------------------------------------------------------------ particles --
// Lists reorder particles, so tests find them by id (ids are 0, 1, ... in add order).
inline std::size_t index_of(const Simulation& s, std::int64_t id) {
  const auto& ids = s.state().particles.id;
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (ids[k] == id) return k;
  throw std::runtime_error("particle id not found");
}

inline double sphere_mass(double density, double r) { return density * (4.0 / 3.0) * std::numbers::pi * r * r * r; }

// A wall material stiff enough to count as rigid: its compliance (1-v^2)/E is
// 1e-19 of any real material's, so E* and G* are the particle's alone (to ~1e-19).
inline Material rigid_material() { return Material{"rigid", 1e30, 0.3, 7800}; }

// Hertz theory of a normal elastic impact (Chung & Ooi 2011, tests 1-2).
struct HertzImpact {
  double delta_max, f_max, t_c;
};
inline HertzImpact hertz_impact(double E_star, double R_star, double m_star, double v) {
  HertzImpact h;
  h.delta_max = std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  h.f_max = 4.0 / 3.0 * E_star * std::sqrt(R_star) * std::pow(h.delta_max, 1.5);
  h.t_c = 2.9432 * h.delta_max / v;
  return h;
}

// ------------------------------------------------------------- impacts --
struct ImpactResult {
  Vec3 v, w;              // after the contact (first particle)
  Vec3 v2, w2;            // second particle (pair impacts)
  double f_max = 0;       // largest normal force during the contact (N)
  double delta_max = 0;   // largest overlap (m)
  double t_c = 0;         // contact duration (s)
  bool separated = false;
};

struct ImpactSetup {
  Material sphere;
  double radius = 0.01;
  Interaction interaction;
  ContactModelSpec contact;
  bool rigid_wall = true;      // sphere-plane: the plane is rigid (else of the sphere's material)
  double steps_per_contact = 2000;  // dt = t_c(Hertz) / steps_per_contact
};

// Sphere hitting the plane z = 0 (normal +z) with velocity v0 (v0.z < 0) and spin w0; gravity off.
inline ImpactResult sphere_plane_impact(const ImpactSetup& s, const Vec3& v0, const Vec3& w0 = {}) {
  Model m;
  m.materials.add(s.sphere, s.interaction);
  const int wall_mat = s.rigid_wall ? m.materials.add(rigid_material(), s.interaction) : 0;
  m.materials.set_all_interactions(s.interaction);
  m.contact = s.contact;
  const double R = s.radius;
  const PairCoeffs& pc = m.materials.pair(0, wall_mat);
  const double vn = -v0.z;
  const HertzImpact h = hertz_impact(pc.E_star, R, sphere_mass(s.sphere.density_kg_m3, R), vn);
  m.dt_s = h.t_c / s.steps_per_contact;
  m.gravity_m_s2 = {0, 0, 0};
  m.max_radius_m = R;
  const double far = 1e3 * R + 10.0 * norm(v0) * h.t_c;
  m.domain.lo = {-far, -far, -far};
  m.domain.hi = {far, far, far};
  m.walls.push_back(Wall::plane("plane", {0, 0, 0}, {0, 0, 1}, wall_mat));
  Simulation sim(m, 1);
  // start a few steps before touching
  sim.add_particle(0, R, {0, 0, R + 3.0 * vn * m.dt_s}, v0, w0);
  ImpactResult r;
  bool touched = false;
  std::int64_t in_contact = 0;
  const std::int64_t max_steps = static_cast<std::int64_t>(20 * s.steps_per_contact) + 100;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    sim.step();
    const auto& rep = sim.report();
    if (rep.wall_contacts > 0) {
      touched = true;
      ++in_contact;
      r.f_max = std::max(r.f_max, std::fabs(rep.wall_loads[0].force_N.z));
      r.delta_max = std::max(r.delta_max, rep.max_overlap_ratio * R);
    } else if (touched) {
      r.separated = true;
      break;
    }
  }
  const auto& P = sim.state().particles;
  r.v = P.v[0];
  r.w = P.omega[0];
  r.t_c = static_cast<double>(in_contact) * m.dt_s;
  return r;
}

// Two spheres: sphere 1 (material a, radius r1) at the origin side, sphere 2 along +x.
// Velocities and spins given; gravity off.  Force peak is the normal force on sphere 1.
struct PairSetup {
  Material a, b;
  double r1 = 0.01, r2 = 0.01;
  Interaction interaction;
  ContactModelSpec contact;
  double steps_per_contact = 2000;
};

inline ImpactResult sphere_sphere_impact(const PairSetup& s, const Vec3& v1, const Vec3& w1, const Vec3& v2,
                                         const Vec3& w2) {
  Model m;
  m.materials.add(s.a, s.interaction);
  m.materials.add(s.b, s.interaction);
  m.materials.set_all_interactions(s.interaction);
  m.contact = s.contact;
  const PairCoeffs& pc = m.materials.pair(0, 1);
  const double m1 = sphere_mass(s.a.density_kg_m3, s.r1), m2 = sphere_mass(s.b.density_kg_m3, s.r2);
  const double vn = v1.x - v2.x;  // approach speed along x
  const HertzImpact h = hertz_impact(pc.E_star, s.r1 * s.r2 / (s.r1 + s.r2), m1 * m2 / (m1 + m2), vn);
  m.dt_s = h.t_c / s.steps_per_contact;
  m.gravity_m_s2 = {0, 0, 0};
  m.max_radius_m = std::max(s.r1, s.r2);
  const double far = 1e3 * m.max_radius_m + 10.0 * (norm(v1) + norm(v2)) * h.t_c;
  m.domain.lo = {-far, -far, -far};
  m.domain.hi = {far, far, far};
  Simulation sim(m, 1);
  const double gap = 3.0 * vn * m.dt_s;
  sim.add_particle(0, s.r1, {-s.r1 - 0.5 * gap, 0, 0}, v1, w1);
  sim.add_particle(1, s.r2, {s.r2 + 0.5 * gap, 0, 0}, v2, w2);
  ImpactResult r;
  bool touched = false;
  std::int64_t in_contact = 0;
  const std::int64_t max_steps = static_cast<std::int64_t>(20 * s.steps_per_contact) + 100;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    sim.step();
    const auto& rep = sim.report();
    if (rep.pair_contacts > 0) {
      touched = true;
      ++in_contact;
      const std::size_t i = index_of(sim, 0);
      r.f_max = std::max(r.f_max, std::fabs(sim.state().particles.f[i].x));
      r.delta_max = std::max(r.delta_max, rep.max_overlap_ratio * std::min(s.r1, s.r2));
    } else if (touched) {
      r.separated = true;
      break;
    }
  }
  const auto& P = sim.state().particles;
  const std::size_t i = index_of(sim, 0), j = index_of(sim, 1);
  r.v = P.v[i];
  r.w = P.omega[i];
  r.v2 = P.v[j];
  r.w2 = P.omega[j];
  r.t_c = static_cast<double>(in_contact) * m.dt_s;
  return r;
}

}  // namespace augur::dem::testing
