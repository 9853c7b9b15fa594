// Materials (per-material table) and interactions (per-pair table).
//
// Parameters only: nothing here changes during a run.  Material ids index
// `materials`; `pair(a, b)` returns the coefficients the contact laws read,
// with the effective moduli already combined (computed once, never per
// contact).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace augur::dem {

struct Material {
  std::string name;
  double youngs_modulus_Pa = 0;
  double poisson_ratio = 0;
  double density_kg_m3 = 0;

  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

// What the user gives for a pair of materials.
struct Interaction {
  double friction = 0.5;            // Coulomb sliding friction mu (-)
  double rolling_friction = 0.0;    // rolling friction mu_r (-), torque mu_r R* F_n
  double rolling_damping = 0.3;     // EPSD rolling dashpot ratio eta_r (-), Ai et al. 2011
  double restitution = 0.5;         // normal coefficient of restitution e in (0, 1]
  double normal_stiffness_N_m = 0;  // Hooke normal law only: k_n
  double tangential_stiffness_N_m = 0;  // Hooke normal law only: k_t (0: 2/7 k_n)
  double surface_energy_J_m2 = 0;           // cohesion jkr only: work of adhesion gamma (J/m^2)
  double cohesion_energy_density_J_m3 = 0;  // cohesion sjkr only: k_c (J/m^3)
};

// Which normal force caps the sliding friction, |F_t| <= mu F (ContactModelSpec::coulomb_limit,
// dem/contact/tangential.hpp):
//   total    F = |F_n|, the whole normal force, elastic + dashpot: LIGGGHTS (xmu fabs(Fn)),
//            LAMMPS (fabs(Fntot)) and, as far as its documentation says, EDEM
//   elastic  F = max(F_el, 0), the elastic force only (YADE's Mindlin law): a sliding contact
//            then transmits mu times the normal impulse, the rigid-body result; the default
//            (total's energy tally is not exact: dem/contact/tangential.hpp)
enum class CoulombLimit : unsigned char { total, elastic };
inline constexpr const char* kCoulombLimitNames[] = {"total", "elastic"};
inline const char* coulomb_limit_name(CoulombLimit l) { return kCoulombLimitNames[static_cast<int>(l)]; }

// What the contact laws read for a pair: derived once from Material and Interaction.
struct PairCoeffs {
  double E_star = 0;    // effective Young's modulus [(1-v1^2)/E1 + (1-v2^2)/E2]^-1 (Pa)
  double G_star = 0;    // effective shear modulus [2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2]^-1 (Pa)
  double mu = 0;        // sliding friction
  double mu_roll = 0;   // rolling friction
  double rolling_damping = 0;  // EPSD dashpot ratio eta_r
  double beta = 0;      // ln e / sqrt(ln^2 e + pi^2), <= 0 (0 for e = 1)
  double restitution = 1;
  double kn = 0, kt = 0;  // Hooke stiffnesses (N/m)
  // sqrt(S_t / S_n) of each normal law, the tangential/normal dashpot ratio of
  // restitution damping (c ~ sqrt(S m*)): Hertz sqrt(4 G*/E*), Hooke sqrt(k_t/k_n)
  double damping_ratio_t_hertz = 0, damping_ratio_t_hooke = 0;
  // cohesion (dem/contact/cohesion.hpp): sjkr pi k_c (Pa); jkr pi gamma (J/m^2), 2 pi gamma / E* = a0^3 / R*^2 (m),
  // sqrt(8 pi gamma E*) (N/m^1.5), the pull-off force over R*, 3/2 pi gamma (N/m)
  double cohesion_pi = 0;
  double pi_gamma = 0, jkr_a0_cube_per_r2 = 0, jkr_adhesion = 0, jkr_pull_off_per_r = 0;
  // the Coulomb limit (CoulombLimit): 1 on the total normal force, 0 on the elastic; a run-time
  // coefficient (a double, gathered like the others), not a compiled piece of the law
  double coulomb_total = 0;
};

inline double damping_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

inline PairCoeffs combine(const Material& a, const Material& b, const Interaction& in,
                          CoulombLimit limit = CoulombLimit::elastic) {
  PairCoeffs c;
  c.coulomb_total = limit == CoulombLimit::total ? 1.0 : 0.0;
  c.E_star = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                    (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
  c.G_star = 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_Pa +
                    2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus_Pa);
  c.mu = in.friction;
  c.mu_roll = in.rolling_friction;
  c.rolling_damping = in.rolling_damping;
  c.restitution = in.restitution;
  c.beta = damping_beta(in.restitution);
  c.kn = in.normal_stiffness_N_m;
  c.kt = in.tangential_stiffness_N_m > 0 ? in.tangential_stiffness_N_m : 2.0 / 7.0 * in.normal_stiffness_N_m;
  c.damping_ratio_t_hertz = c.E_star > 0 ? std::sqrt(4.0 * c.G_star / c.E_star) : 0.0;
  c.damping_ratio_t_hooke = c.kn > 0 ? std::sqrt(c.kt / c.kn) : 0.0;
  const double pi = std::numbers::pi, gamma = in.surface_energy_J_m2;
  c.cohesion_pi = pi * in.cohesion_energy_density_J_m3;
  c.pi_gamma = pi * gamma;
  c.jkr_a0_cube_per_r2 = c.E_star > 0 ? 2 * pi * gamma / c.E_star : 0.0;
  c.jkr_adhesion = std::sqrt(8 * pi * gamma * c.E_star);
  c.jkr_pull_off_per_r = 1.5 * pi * gamma;
  return c;
}

class MaterialTable {
 public:
  // Adds a material; interactions with every existing material start from `defaults`.
  int add(const Material& m, const Interaction& defaults = {}) {
    const int n = static_cast<int>(materials_.size());
    materials_.push_back(m);
    std::vector<Interaction> grown(static_cast<size_t>((n + 1) * (n + 1)), defaults);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) grown[static_cast<size_t>(i * (n + 1) + j)] = interactions_[static_cast<size_t>(i * n + j)];
    interactions_ = std::move(grown);
    rebuild();
    return n;
  }
  void set_interaction(int a, int b, const Interaction& in) {
    interactions_[index(a, b)] = in;
    interactions_[index(b, a)] = in;
    rebuild();
  }
  // Applies to every pair.
  void set_all_interactions(const Interaction& in) {
    for (auto& x : interactions_) x = in;
    rebuild();
  }

  // The Coulomb limit of every pair (the run's ContactModelSpec::coulomb_limit: Simulation sets it).
  void set_coulomb_limit(CoulombLimit l) {
    coulomb_limit_ = l;
    rebuild();
  }
  CoulombLimit coulomb_limit() const { return coulomb_limit_; }

  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int a) const { return materials_[static_cast<size_t>(a)]; }
  const Interaction& interaction(int a, int b) const { return interactions_[index(a, b)]; }
  const PairCoeffs& pair(int a, int b) const { return pairs_[index(a, b)]; }
  int find(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
      if (materials_[static_cast<size_t>(i)].name == name) return i;
    return -1;
  }

 private:
  size_t index(int a, int b) const { return static_cast<size_t>(a * size() + b); }
  void rebuild() {
    pairs_.resize(interactions_.size());
    for (int a = 0; a < size(); ++a)
      for (int b = 0; b < size(); ++b) pairs_[index(a, b)] = combine(material(a), material(b), interaction(a, b), coulomb_limit_);
  }
  std::vector<Material> materials_;
  std::vector<Interaction> interactions_;  // size() x size()
  std::vector<PairCoeffs> pairs_;          // size() x size()
  CoulombLimit coulomb_limit_ = CoulombLimit::elastic;
};

}  // namespace augur::dem
