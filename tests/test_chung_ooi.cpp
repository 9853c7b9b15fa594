// Chung & Ooi (2011), "Benchmark tests for verifying discrete element modelling
// codes at particle impact level", Granular Matter 13:643-656: all eight tests.
//
// Parameters come from chung_ooi_2011_test_definitions.csv; expected values
// from the computed (Hertz, rigid-body gross sliding) and digitised tables in
// AUGUR_REFERENCE_DIR.  Gravity is off in every impact.  The time step is
// t_c(Hertz) / 2000 (t_c/1000 or finer makes the Verlet integration error of
// peak force, overlap, duration and restitution < 0.1 %, well inside 1 %).
//
// Rigid plane (tests 2-6): the wall gets a material with E = 1e30 Pa, so
// E* = E/(1-v^2) and G* = G/(2-v) of the sphere alone (relative error 1e-19),
// which is what the Hertz summary table assumes for test 2.
//
// The Coulomb limit (dem/contact/tangential.hpp): the rigid-body and digitised
// references of tests 2-6 and 8 assume a sliding contact transmits mu times the
// normal impulse, which the elastic limit does exactly; those impacts run with
// coulomb_limit: elastic, the default, stated (setup_of, test 8).  The other choice, total
// (mu |F_n|, the peer codes'), is checked on its own result in
// Test6_TotalCoulombLimitInGrossSliding: its friction impulse is mu times the
// integral of |F_n|, which with a dashpot exceeds mu m (1 + e) v_n.
//
// Also: contact history (tangential springs, sphere-sphere and sphere-wall)
// is invariant under list rebuilds, particle insertions and reordering.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kPi = std::numbers::pi;

// Material and interaction of one row of the test-definition table.
struct Definition {
  Material mat;
  double radius = 0, mu = 0, e = 1;
};

Definition definition(int test, const std::string& material) {
  const Csv csv = read_reference_csv("chung_ooi_2011_test_definitions.csv");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (std::stoi(csv.str(r, "test")) != test || csv.str(r, "material") != material) continue;
    Definition d;
    d.mat = Material{material, csv.num(r, "E_Pa"), csv.num(r, "poisson"), csv.num(r, "density_kg_m3")};
    d.radius = csv.num(r, "radius_m");
    d.mu = csv.num(r, "friction_mu");
    const std::string e = csv.str(r, "restitution_en");
    d.e = e.find("..") == std::string::npos ? std::stod(e) : 1.0;
    return d;
  }
  throw std::runtime_error("no definition for test " + std::to_string(test) + " " + material);
}

ImpactSetup setup_of(const Definition& d) {
  ImpactSetup s;
  s.contact.coulomb_limit = CoulombLimit::elastic;  // the references' rigid-body friction (above)
  s.sphere = d.mat;
  s.radius = d.radius;
  s.interaction.friction = d.mu;
  s.interaction.restitution = d.e;
  return s;
}

// Row of the Hertz summary table.
struct HertzRow {
  double f_max, delta_max, t_c, v;
};
HertzRow hertz_row(const std::string& test, const std::string& material) {
  const Csv csv = read_reference_csv("chung_ooi_test1_test2_hertz_analytical_summary.csv");
  for (std::size_t r = 0; r < csv.rows.size(); ++r)
    if (csv.str(r, "test") == test && csv.str(r, "material") == material)
      return {csv.num(r, "F_max_N"), csv.num(r, "delta_max_m"), csv.num(r, "contact_duration_s"),
              csv.num(r, "approach_velocity_m_s")};
  throw std::runtime_error("no Hertz row " + test + " " + material);
}

// Peak force, peak overlap, contact duration: within 1 % of Hertz (the brief's
// tolerance; the table is given to 5 significant digits, the integration error
// at t_c/2000 is < 0.1 %, the duration is counted in steps of t_c/2000).
void expect_hertz(const ImpactResult& r, const HertzRow& h, const std::string& what) {
  ASSERT_TRUE(r.separated) << what;
  std::printf("%s: F_max err %+.4f %%, delta_max err %+.4f %%, t_c err %+.4f %%\n", what.c_str(),
              100 * (r.f_max / h.f_max - 1), 100 * (r.delta_max / h.delta_max - 1), 100 * (r.t_c / h.t_c - 1));
  EXPECT_NEAR(r.f_max / h.f_max, 1.0, 0.01) << what << ": F_max " << r.f_max << " vs " << h.f_max;
  EXPECT_NEAR(r.delta_max / h.delta_max, 1.0, 0.01) << what << ": delta_max " << r.delta_max << " vs " << h.delta_max;
  EXPECT_NEAR(r.t_c / h.t_c, 1.0, 0.01) << what << ": t_c " << r.t_c << " vs " << h.t_c;
}

}  // namespace

// Test 1: two identical spheres, head-on, +/-10 m/s, elastic.
TEST(ChungOoi, Test1_TwoSpheresElasticNormalImpact) {
  for (const std::string material : {"glass", "limestone"}) {
    const Definition d = definition(1, material);
    const HertzRow h = hertz_row("test1", material);
    // the table's closed form, recomputed: guards the helper against a wrong E*, R*, m*
    const double E_star = d.mat.youngs_modulus_Pa / (2 * (1 - d.mat.poisson_ratio * d.mat.poisson_ratio));
    const double m = sphere_mass(d.mat.density_kg_m3, d.radius);
    const HertzImpact theory = hertz_impact(E_star, d.radius / 2, m / 2, h.v);
    EXPECT_NEAR(theory.f_max / h.f_max, 1.0, 1e-3) << material;
    PairSetup s;
    s.a = s.b = d.mat;
    s.r1 = s.r2 = d.radius;
    s.interaction.friction = d.mu;
    s.interaction.restitution = d.e;
    const ImpactResult r = sphere_sphere_impact(s, {0.5 * h.v, 0, 0}, {}, {-0.5 * h.v, 0, 0}, {});
    expect_hertz(r, h, "test 1 " + material);
    // elastic: each sphere rebounds at 10 m/s (energy conserved to the integration error)
    EXPECT_NEAR(r.v.x / (-0.5 * h.v), 1.0, 1e-3) << material;
    EXPECT_NEAR(r.v2.x / (0.5 * h.v), 1.0, 1e-3) << material;
  }
}

// Test 2: sphere on a rigid plane, 0.2 m/s, elastic.
TEST(ChungOoi, Test2_SphereRigidPlaneElasticNormalImpact) {
  struct Case {
    std::string material, table_row;
    double poisson;  // the table has the Al alloy for nu = 0.30 (the definitions row)
  };
  for (const Case& c : {Case{"aluminium alloy", "aluminium_alloy_nu0.30", 0.3}, Case{"magnesium alloy", "magnesium_alloy", 0.35}}) {
    const Definition d = definition(2, c.material);
    ASSERT_DOUBLE_EQ(d.mat.poisson_ratio, c.poisson);
    const HertzRow h = hertz_row("test2", c.table_row);
    const ImpactResult r = sphere_plane_impact(setup_of(d), {0, 0, -h.v});
    expect_hertz(r, h, "test 2 " + c.material);
    EXPECT_NEAR(r.v.z / h.v, 1.0, 1e-3) << c.material;
  }
}

// Test 3: normal impact on a plane, restitution e = 0.1 ... 1.0: the rebound /
// incident speed ratio equals the input e within 1 % (the brief's tolerance;
// restitution of the Hertz dashpot is velocity independent, so this is a
// check of the damping calibration, not of a fitted value).
TEST(ChungOoi, Test3_RestitutionEqualsInput) {
  for (const std::string material : {"aluminium oxide", "cast iron"}) {
    Definition d = definition(3, material);
    for (int k = 1; k <= 10; ++k) {
      d.e = 0.1 * k;
      const ImpactResult r = sphere_plane_impact(setup_of(d), {0, 0, -3.9});
      ASSERT_TRUE(r.separated);
      const double e_out = r.v.z / 3.9;
      std::printf("test 3 %s e_in %.1f e_out %.5f err %+.3f %%\n", material.c_str(), d.e, e_out, 100 * (e_out / d.e - 1));
      EXPECT_NEAR(e_out / d.e, 1.0, 0.01) << material << " e_in=" << d.e << " e_out=" << e_out;
    }
  }
}

namespace {

// Contact-patch (surface point) tangential velocity along +x of a sphere of
// radius R on a plane z = 0 with spin about y: v_x - R w_y.
double patch_vx(const ImpactResult& r, double R) { return r.v.x - R * r.w.y; }

}  // namespace

// Test 4: oblique impact, |v| = 3.9 m/s at 5..85 deg from the normal, no spin,
// Al oxide, mu = 0.092, e = 0.98.  Sign convention of the tables: spin is
// negative for a sphere moving along +x, i.e. the tables' omega is -w_y here.
TEST(ChungOoi, Test4_ObliqueImpactVaryingAngle) {
  const Definition d = definition(4, "aluminium oxide");
  ASSERT_DOUBLE_EQ(d.mu, 0.092);
  ASSERT_DOUBLE_EQ(d.e, 0.98);
  const double R = d.radius, V = 3.9;
  const Csv rigid = read_reference_csv("chung_ooi_test4_rigid_body_analytical.csv");
  const Csv dig_et = read_reference_csv("chung_ooi_test4_tangential_COR_vs_angle_digitized_kratos.csv");
  const Csv dig_w = read_reference_csv("chung_ooi_test4_final_spin_vs_angle_digitized_kratos.csv");
  for (std::size_t row = 0; row < rigid.rows.size(); ++row) {
    const double deg = rigid.num(row, "incident_angle_deg");
    const double th = deg * kPi / 180;
    const Vec3 v0{V * std::sin(th), 0, -V * std::cos(th)};
    const ImpactResult r = sphere_plane_impact(setup_of(d), v0);
    ASSERT_TRUE(r.separated);
    const double et = r.v.x / v0.x;
    const double w = -r.w.y;
    const double rebound = std::atan(patch_vx(r, R) / r.v.z) * 180 / kPi;
    std::printf("test 4 %4.0f deg: e_t %.4f (rigid %.4f)  w %8.2f (rigid %8.2f)  rebound %7.3f deg (rigid %.3f)\n", deg, et,
                rigid.num(row, "tangential_COR_et"), w, rigid.num(row, "final_angular_velocity_rad_s"), rebound,
                rigid.num(row, "contact_patch_rebound_angle_deg"));
    if (deg >= 35) {
      // gross sliding throughout the contact: the rigid-body impulse solution
      // holds exactly for Coulomb friction, 1 % (the brief's tolerance)
      EXPECT_NEAR(et / rigid.num(row, "tangential_COR_et"), 1.0, 0.01) << deg;
      EXPECT_NEAR(w / rigid.num(row, "final_angular_velocity_rad_s"), 1.0, 0.01) << deg;
      // the rebound angle is a small difference at 35 deg (3.7 deg): checked on
      // its tangent against the incident tangent, 1 % of tan(theta_in)
      const double tr = std::tan(rigid.num(row, "contact_patch_rebound_angle_deg") * kPi / 180);
      EXPECT_NEAR(patch_vx(r, R) / r.v.z, tr, 0.01 * std::tan(th)) << deg;
    }
  }
  // below 35 deg (stick / micro-slip) against the digitised DEM curves of the
  // paper: +/-3 % of full scale (e_t: full scale 1; spin: 620 rad/s), the
  // accuracy the README states for digitised curves.
  for (std::size_t row = 0; row < dig_et.rows.size(); ++row) {
    const double deg = dig_et.num(row, "incident_angle_deg");
    const double th = deg * kPi / 180;
    const Vec3 v0{V * std::sin(th), 0, -V * std::cos(th)};
    const ImpactResult r = sphere_plane_impact(setup_of(d), v0);
    const double et = r.v.x / v0.x;
    std::printf("test 4 digitised %5.2f deg: e_t %.4f vs %.4f\n", deg, et, dig_et.num(row, "tangential_COR_et"));
    EXPECT_NEAR(et, dig_et.num(row, "tangential_COR_et"), 0.03) << deg;
  }
  // contact-patch rebound angle: +/-3 % of its 90 deg full scale (2.7 deg)
  const Csv dig_rb = read_reference_csv("chung_ooi_test4_rebound_angle_vs_angle_digitized_kratos.csv");
  for (std::size_t row = 0; row < dig_rb.rows.size(); ++row) {
    if (dig_rb.str(row, "series").find("DEM") == std::string::npos) continue;
    const double deg = dig_rb.num(row, "incident_angle_deg");
    const double th = deg * kPi / 180;
    const Vec3 v0{V * std::sin(th), 0, -V * std::cos(th)};
    const ImpactResult r = sphere_plane_impact(setup_of(d), v0);
    const double rebound = std::atan(patch_vx(r, R) / r.v.z) * 180 / kPi;
    std::printf("test 4 digitised %5.2f deg: rebound %.3f vs %.3f deg\n", deg, rebound,
                dig_rb.num(row, "contact_patch_rebound_angle_deg"));
    EXPECT_NEAR(rebound, dig_rb.num(row, "contact_patch_rebound_angle_deg"), 2.7) << deg;
  }
  for (std::size_t row = 0; row < dig_w.rows.size(); ++row) {
    const double deg = dig_w.num(row, "incident_angle_deg");
    const double th = deg * kPi / 180;
    const Vec3 v0{V * std::sin(th), 0, -V * std::cos(th)};
    const ImpactResult r = sphere_plane_impact(setup_of(d), v0);
    std::printf("test 4 digitised %5.2f deg: w %.2f vs %.2f\n", deg, -r.w.y, dig_w.num(row, "final_angular_velocity_rad_s"));
    EXPECT_NEAR(-r.w.y, dig_w.num(row, "final_angular_velocity_rad_s"), 0.03 * 620) << deg;
  }
}

// Test 5: constant normal velocity 5 m/s, tangential 0.1..70 m/s, e = 1, mu = 0.3.
// Normalised: Psi1 = Vst/(mu Vcn), Psi2 = V'st/(mu V'cn) (contact patch), spin r w'/(mu Vcn).
TEST(ChungOoi, Test5_ObliqueImpactVaryingTangentialVelocity) {
  const Csv gross = read_reference_csv("chung_ooi_test5_gross_sliding_analytical.csv");
  const Csv dig = read_reference_csv("chung_ooi_test5_normalised_spin_digitized_kratos.csv");
  for (const std::string material : {"steel", "polyethylene"}) {
    const Definition d = definition(5, material);
    const double R = d.radius, vn = 5.0, mu = d.mu;
    struct Out {
      double psi2, spin, impulse, delta_ratio;
    };
    auto run = [&](double psi1) {
      const ImpactResult r = sphere_plane_impact(setup_of(d), {psi1 * mu * vn, 0, -vn});
      EXPECT_TRUE(r.separated);
      // impulse: tangential centre-velocity change over mu (1 + e) Vcn (1 in gross sliding)
      return Out{patch_vx(r, R) / (mu * r.v.z), -R * r.w.y / (mu * vn), (psi1 * mu * vn - r.v.x) / (mu * 2 * vn),
                 r.delta_max / R};
    };
    for (std::size_t row = 0; row < gross.rows.size(); ++row) {
      const double psi1 = gross.num(row, "Vst_over_mu_Vcn");
      // gross sliding throughout needs Psi1 >= 3.5 (1 + e) = 7
      if (psi1 < 8) continue;
      const Out o = run(psi1);
      std::printf("test 5 %s Psi1 %5.1f: impulse %.5f (1), Psi2 %.4f (rigid %.1f), spin %.4f (rigid -5), delta_max/R %.4f\n",
                  material.c_str(), psi1, o.impulse, o.psi2, gross.num(row, "Vprime_st_over_mu_Vprime_cn"), o.spin,
                  o.delta_ratio);
      // the tangential impulse is the rigid-body mu (1 + e) m Vcn: 1 %
      EXPECT_NEAR(o.impulse, 1.0, 0.01) << material << " " << psi1;
      // the spin: 1 % plus the lever arm.  The friction acts at the contact
      // surface, R - delta from the centre, while the rigid-body solution has
      // R; for polyethylene at 5 m/s delta_max/R = 2.7 % (steel 0.65 %), a
      // physical finite-deformation effect of that size (the digitised DEM
      // curve of the paper is 0.8-1.2 % below -5 for polyethylene too).
      const double arm_tol = 0.01 + o.delta_ratio;
      EXPECT_NEAR(o.spin / gross.num(row, "r_wprime_over_mu_Vcn"), 1.0, arm_tol) << material << " " << psi1;
      // Psi2 = Psi1 - 2 impulse - 5 impulse (arm/R): 1 % of 7 plus 5 delta_max/R
      EXPECT_NEAR(o.psi2, gross.num(row, "Vprime_st_over_mu_Vprime_cn"), 0.07 + 5 * o.delta_ratio) << material << " " << psi1;
    }
    // The digitised DEM spin curve.  For Psi1 >= 6 (sliding for most of the
    // contact, spin near -5): +/-3 % of full scale (0.15).  Below, known failure,
    // recorded (docs/validation/contact_models.md, "Chung & Ooi test 5 below Psi1 = 6"):
    // the paper's curve rises as ~1.25 Psi1 (Kratos's digitisation; PySPH's of the
    // recoil angle Psi2 agrees with it through Psi2 = Psi1 - 1.4 spin: -3.90 and -3.895
    // at Psi1 = 3), Augur's as ~0.96 Psi1 at Psi1 = 3 (-2.87).  A one-sphere model
    // outside Augur (docs/validation/chung_ooi_test5_model.py) gives Augur's figures to
    // 3 digits with the Hertz-Mindlin total spring, about the same with an incremental
    // one, and the paper's (1.23, 2.62, 3.77 at Psi1 = 1, 2, 3) with the tangential
    // stiffness halved: the reference's codes have a tangential-to-normal stiffness
    // ratio about half of Mindlin's 2 (1 - nu) / (2 - nu).  So below Psi1 = 6 only the
    // trend is checked: |spin| grows monotonically with Psi1 and never exceeds the
    // gross-sliding value 5.
    const std::string series = material == "steel" ? "Steel" : "Polyethylene";
    double last = 0;
    for (std::size_t row = 0; row < dig.rows.size(); ++row) {
      if (dig.str(row, "series") != series) continue;
      const double psi1 = dig.num(row, "Vst_over_mu_Vcn");
      const Out o = run(psi1);
      std::printf("test 5 %s digitised Psi1 %6.3f: spin %.4f vs %.4f\n", material.c_str(), psi1, o.spin,
                  dig.num(row, "r_w_prime_over_mu_Vcn"));
      if (psi1 >= 6) {
        EXPECT_NEAR(o.spin, dig.num(row, "r_w_prime_over_mu_Vcn"), 0.15) << material << " " << psi1;
      }
      EXPECT_LE(o.spin, last + 1e-3) << material << " " << psi1 << ": |spin| must grow with Psi1";
      EXPECT_GE(o.spin, -5.0 * 1.01) << material << " " << psi1;
      EXPECT_LT(o.spin, 0.0) << material << " " << psi1;
      last = o.spin;
    }
  }
}

namespace {

// beta = -V'st/Vst for a sphere with no centre tangential velocity and a spin
// giving the contact point tangential velocity Vst = Vcn / (chi / 2.1) (test 6),
// with chi = 3.5 mu (1 + e) Vcn / Vst.
double test6_beta(const ImpactSetup& s, double chi, double vn) {
  const double k = 3.5 * s.interaction.friction * (1 + s.interaction.restitution);
  const double vst = k * vn / chi;
  const double R = s.radius;
  // patch velocity v_x - R w_y = vst  ->  w_y = -vst / R
  const ImpactResult r = sphere_plane_impact(s, {0, 0, -vn}, {0, -vst / R, 0});
  EXPECT_TRUE(r.separated);
  return -patch_vx(r, R) / vst;
}

// The same with two spheres (test 8): small sphere 1 (radius r1) spinning
// about y, hitting sphere 2 (r2, density rho2) at rest; the line of centres is x
// and the relative patch velocity is along z.
double test8_beta(const PairSetup& s, double chi, double vn) {
  const double k = 3.5 * s.interaction.friction * (1 + s.interaction.restitution);
  const double vst = k * vn / chi;
  const ImpactResult r = sphere_sphere_impact(s, {vn, 0, 0}, {0, vst / s.r1, 0}, {}, {});
  EXPECT_TRUE(r.separated);
  const double a1 = s.r1, a2 = s.r2;
  // omega x r with r = a1 x-hat: (0, w_y, 0) x (a1, 0, 0) = (0, 0, -w_y a1)
  const double p1 = r.v.z - r.w.y * a1;
  // sphere 2, r = -a2 x-hat: (0, w_y, 0) x (-a2, 0, 0) = (0, 0, +w_y a2)
  const double p2 = r.v2.z + r.w2.y * a2;
  return -(p1 - p2) / (-vst);
}

// test 6's aluminium alloy sphere as sphere 1, and sphere 2 of the same material
// with radius r2_over_r1 R1 and density_ratio times the density (coulomb_limit
// elastic: the rigid-body reference, the gross-sliding file's header)
PairSetup test8_setup(const Definition& d, double r2_over_r1, double density_ratio) {
  PairSetup s;
  s.a = d.mat;
  s.b = d.mat;
  s.b.density_kg_m3 = density_ratio * d.mat.density_kg_m3;
  s.r1 = d.radius;
  s.r2 = r2_over_r1 * d.radius;
  s.interaction.friction = d.mu;
  s.interaction.restitution = d.e;
  s.contact.coulomb_limit = CoulombLimit::elastic;
  return s;
}

// beta(chi) of a test 8 setup against chi - 1 in gross sliding, within 0.01
void expect_gross_sliding(const PairSetup& s, double vn) {
  const Csv gross = read_reference_csv("chung_ooi_test6_test8_gross_sliding_analytical.csv");
  for (std::size_t row = 0; row < gross.rows.size(); ++row) {
    if (gross.str(row, "case").find("tan(recoil)") != std::string::npos) continue;
    const double chi = gross.num(row, "x (chi, or tan incident)");
    const double beta = test8_beta(s, chi, vn);
    std::printf("test 8, R2/R1 %.0f, chi %.2f: beta %.4f (gross sliding %.2f)\n", s.r2 / s.r1, chi, beta,
                gross.num(row, "y (beta, or tan recoil)"));
    EXPECT_NEAR(beta, gross.num(row, "y (beta, or tan recoil)"), 0.01) << chi;
  }
}

// An independent integration of the contact model test 6 assumes, written from its
// equations and not from dem/contact (a sphere of mass m, radius R on a rigid plane):
//   Hertz   F_n = 4/3 E* sqrt(R) delta^{3/2} + c_n v_n,   S_n = 2 E* a,  a = sqrt(R delta)
//   Mindlin F_t = -S_t xi - c_t u,  S_t = ratio_t S_n  (ratio_t = 4 G*/E* = 2(1-nu)/(2-nu), Mindlin's)
//           xi' = u while it sticks; at |F_t| > mu F_el, F_t = mu F_el and xi = -F_t/S_t
//   dashpots c = -2 sqrt(5/6) beta sqrt(S m), beta = ln e / sqrt(ln^2 e + pi^2)
//   u' = F_t (1/m + R^2/I) = 3.5 F_t / m (u: the contact point's tangential speed)
// by symplectic Euler at t_c/20000, ten times finer than Augur's step (t_c/200000
// changes beta by < 2e-4).  Returns beta = -u'/Vst.
double test6_reference_beta(const Definition& d, double ratio_t, double chi, double vn) {
  const double nu = d.mat.poisson_ratio, E_star = d.mat.youngs_modulus_Pa / (1 - nu * nu), R = d.radius;
  const double m = sphere_mass(d.mat.density_kg_m3, R);
  const double beta = std::log(d.e) / std::sqrt(std::log(d.e) * std::log(d.e) + kPi * kPi), kd = 2 * std::sqrt(5.0 / 6);
  const double dt = hertz_impact(E_star, R, m, vn).t_c / 20000;
  const double vst = 3.5 * d.mu * (1 + d.e) * vn / chi;
  double delta = 0, v = vn, xi = 0, u = vst;
  while (true) {
    delta += v * dt;
    if (delta <= 0) break;
    const double a = std::sqrt(R * delta), s_n = 2 * E_star * a, s_t = ratio_t * s_n;
    const double f_el = 4.0 / 3.0 * E_star * a * delta;
    const double f_n = f_el - kd * beta * std::sqrt(s_n * m) * v;
    xi += u * dt;
    double f_t = -s_t * xi + kd * beta * std::sqrt(s_t * m) * u;
    if (std::fabs(f_t) > d.mu * f_el) f_t = std::copysign(d.mu * f_el, f_t), xi = -f_t / s_t;
    v -= f_n / m * dt;
    u += 3.5 * f_t / m * dt;
  }
  return -u / vst;
}

// Mindlin's ratio of tangential to normal stiffness on a rigid plane, 4 G*/E* = 2(1 - nu)/(2 - nu)
double mindlin_ratio(double nu) { return 2 * (1 - nu) / (2 - nu); }

}  // namespace

// Test 6: constant normal velocity 0.2 m/s, varying spin, mu = 0.4, e = 0.5.
TEST(ChungOoi, Test6_ImpactVaryingSpin) {
  const Csv gross = read_reference_csv("chung_ooi_test6_test8_gross_sliding_analytical.csv");
  const Csv dig = read_reference_csv("chung_ooi_test8_beta_vs_chi_digitized_kratos.csv");
  for (const std::string material : {"aluminium alloy", "nylon"}) {
    const Definition d = definition(6, material);
    ASSERT_DOUBLE_EQ(d.mu, 0.4);
    ASSERT_DOUBLE_EQ(d.e, 0.5);
    const ImpactSetup s = setup_of(d);
    const double vn = 0.2;
    for (std::size_t row = 0; row < gross.rows.size(); ++row) {
      const double x = gross.num(row, "x (chi, or tan incident)"), y = gross.num(row, "y (beta, or tan recoil)");
      const bool is_tan = gross.str(row, "case").find("tan(recoil)") != std::string::npos;
      if (!is_tan) {
        const double beta = test6_beta(s, x, vn);
        std::printf("test 6 %s chi %.2f: beta %.4f (gross sliding %.2f)\n", material.c_str(), x, beta, y);
        // beta = chi - 1: 1 % of the impulse ratio (|beta| + chi = 1), i.e. +/-0.01
        EXPECT_NEAR(beta, y, 0.01) << material << " chi " << x;
      } else {
        // tan(incident) = Vst / Vcn; tan(recoil) = V'st / V'cn: 1 % of tan(incident)
        const double chi = 3.5 * d.mu * (1 + d.e) / x;
        const double beta = test6_beta(s, chi, vn);
        const double tan_recoil = -beta * x / d.e;
        std::printf("test 6 %s tan_in %.2f: tan_recoil %.4f (gross sliding %.2f)\n", material.c_str(), x, tan_recoil, y);
        EXPECT_NEAR(tan_recoil, y, 0.01 * x) << material << " tan " << x;
      }
    }
    // The digitised curve (Test 6), and the model itself.
    // - Augur against the independent integration of its own model (above) at every
    //   digitised chi, gross sliding and micro-slip: within 0.005 (1/2 % of the impulse
    //   ratio; measured up to 2.1e-3, at chi = 24, from the step t_c/2000).  A tangential stiffness
    //   5 % off moves beta by up to 0.03 in micro-slip.
    // - Gross sliding (chi <= 1) against the digitised curve: +/-3 % of full scale
    //   (beta spans -0.9..0.1, so 0.03; its digitisation scatter is 0.016 about beta = chi - 1).
    // - Micro-slip (chi > 1) against the digitised curve: a known difference of the
    //   figure's model, not of the integration.  With Mindlin's S_t/S_n = 2(1-nu)/(2-nu)
    //   = 0.80 at the table's nu = 0.33 Augur is off by up to 0.071 (chi = 24); the
    //   same integration with S_t/S_n = 0.90 follows the whole digitised curve to 0.012,
    //   its digitisation scatter (a scan in steps of 0.01: best at 0.90-0.91, 0.029 at
    //   0.86 and 0.93).  So the figure's code had a stiffer tangential spring: Mindlin's
    //   ratio at nu = 0.18, or another material than the table's (whose values the
    //   definitions file marks unverified against the paper).  Checked for the Al alloy;
    //   the nylon row (nu = 0.4) is not the figure's material and follows the trend only.
    // - The trend: a positive maximum 0.05..0.2 for 1.2 <= chi <= 2.1, a sign change
    //   between chi = 2.3 and 3.7, then beta decreasing and negative.
    const double ratio = mindlin_ratio(d.mat.poisson_ratio);
    double beta_max = -1, last = 1, chi_zero = -1, off_mindlin = 0, off_stiffer = 0, off_augur = 0;
    for (std::size_t row = 0; row < dig.rows.size(); ++row) {
      if (dig.str(row, "series") != "Sphere vs rigid surface (Test 6)") continue;
      const double chi = dig.num(row, "chi=3.5*mu*(1+e)*Vcn/Vst"), y = dig.num(row, "beta=-V'st/Vst");
      const double beta = test6_beta(s, chi, vn), ref = test6_reference_beta(d, ratio, chi, vn);
      std::printf("test 6 %s digitised chi %.3f: beta %.4f, the model integrated %.4f (%+.1e), digitised %.4f\n",
                  material.c_str(), chi, beta, ref, beta - ref, y);
      EXPECT_NEAR(beta, ref, 0.005) << material << " chi " << chi;
      off_augur = std::max(off_augur, std::fabs(beta - ref));
      if (chi <= 1) {
        EXPECT_NEAR(beta, y, 0.03) << material << " chi " << chi;
      } else if (material == "aluminium alloy") {
        off_mindlin = std::max(off_mindlin, std::fabs(beta - y));
        off_stiffer = std::max(off_stiffer, std::fabs(test6_reference_beta(d, 0.90, chi, vn) - y));
      }
      if (chi >= 1.2 && chi <= 2.1) beta_max = std::max(beta_max, beta);
      if (chi > 2.1) {
        EXPECT_LT(beta, last) << material << " chi " << chi << ": beta must decrease past its maximum";
      }
      if (chi_zero < 0 && chi > 1.2 && beta < 0) chi_zero = chi;
      last = beta;
    }
    std::printf("test 6 %s: Augur within %.1e of its model integrated", material.c_str(), off_augur);
    if (material == "aluminium alloy") {
      std::printf("; micro-slip off the digitised curve by up to %.4f (S_t/S_n %.3f, Mindlin's), %.4f with S_t/S_n 0.90",
                  off_mindlin, ratio, off_stiffer);
      EXPECT_LT(off_stiffer, 0.02) << "the figure's stiffer tangential spring explains the micro-slip difference";
    }
    std::printf("\n");
    EXPECT_GT(beta_max, 0.05) << material;
    EXPECT_LT(beta_max, 0.2) << material;
    EXPECT_GT(chi_zero, 2.3) << material;
    EXPECT_LT(chi_zero, 3.7) << material;
  }
}

// The Coulomb limit in gross sliding, on test 6's definition (aluminium alloy,
// mu = 0.4, e = 0.5, v_n = 0.2 m/s on the rigid plane), the spin large enough
// that the contact slides throughout (chi = 0.3, 0.6): the friction impulse
// m |v_x| after the contact is mu times the integral of the limit's normal force,
//   total    mu int |F_n| dt  (F_n = F_el - c_n v_n: LIGGGHTS, LAMMPS)
//   elastic  mu int F_el dt = mu m (1 + e) v_n  (the dashpot's impulse is zero: the rigid-body result; the default)
// to 1e-3 (the integrals summed over the steps, as velocity Verlet applies the forces).
// With the dashpot the total's integral exceeds the normal impulse (the force
// is negative before separation): the printed ratio to the rigid-body result.
TEST(ChungOoi, Test6_TotalCoulombLimitInGrossSliding) {
  const Definition d = definition(6, "aluminium alloy");
  for (const CoulombLimit limit : {CoulombLimit::total, CoulombLimit::elastic})
    for (const double chi : {0.3, 0.6}) {
      Model m;
      Interaction in;
      in.friction = d.mu;
      in.restitution = d.e;
      m.materials.add(d.mat, in);
      m.materials.add(rigid_material(), in);
      m.materials.set_all_interactions(in);
      if (limit == CoulombLimit::elastic) {
        EXPECT_EQ(m.contact.coulomb_limit, CoulombLimit::elastic) << "the default";
      }
      m.contact.coulomb_limit = limit;
      const double R = d.radius, vn = 0.2, mass = sphere_mass(d.mat.density_kg_m3, R);
      const HertzImpact h = hertz_impact(m.materials.pair(0, 1).E_star, R, mass, vn);
      m.dt_s = h.t_c / 2000;
      m.gravity_m_s2 = {0, 0, 0};
      m.max_radius_m = R;
      m.domain.lo = {-10, -10, -10};
      m.domain.hi = {10, 10, 10};
      m.walls.push_back(Wall::plane("plane", {0, 0, 0}, {0, 0, 1}, 1));
      Simulation sim(m, 1);
      const double vst = 3.5 * d.mu * (1 + d.e) * vn / chi;  // the contact point's sliding speed
      sim.add_particle(0, R, {0, 0, R + 3 * vn * m.dt_s}, {0, 0, -vn}, {0, -vst / R, 0});
      double fn_abs = 0, fn = 0;
      bool touched = false;
      for (int k = 0; k < 40000; ++k) {
        sim.step();
        const double fz = -sim.report().wall_loads[0].force_N.z;  // the normal force on the sphere
        if (sim.report().wall_contacts > 0) touched = true;
        else if (touched) break;
        fn_abs += std::fabs(fz) * m.dt_s;
        fn += fz * m.dt_s;
      }
      ASSERT_TRUE(touched);
      const double jt = mass * std::fabs(sim.state().particles.v[0].x);
      const double rigid = d.mu * mass * (1 + d.e) * vn;
      std::printf("coulomb_limit %s, chi %.1f: friction impulse %.6e, mu int|F_n| %.6e, rigid body mu m (1+e) v_n %.6e "
                  "(%+.2f %%), normal impulse / m (1+e) v_n %.6f\n",
                  coulomb_limit_name(limit), chi, jt, d.mu * fn_abs, rigid, 100 * (jt / rigid - 1), fn / (rigid / d.mu));
      if (limit == CoulombLimit::total) {
        EXPECT_NEAR(jt / (d.mu * fn_abs), 1.0, 1e-3) << chi;
        EXPECT_GT(jt / rigid, 1.005) << chi << ": the dashpot's tension adds to int |F_n|";
      } else {
        EXPECT_NEAR(jt / rigid, 1.0, 1e-3) << chi;
      }
    }
}

// Test 7: two identical spheres, +/-0.2 m/s, opposite spins +w / -w about one
// axis: the contact points move together, so no friction acts and the spins
// and (zero) tangential velocities are unchanged.  1 % on the spin; the
// tangential centre velocity below 1e-6 of R w (round-off).
TEST(ChungOoi, Test7_OppositeSpinsUnchanged) {
  const Csv csv = read_reference_csv("chung_ooi_test7_final_vs_initial_spin_kratos.csv");
  for (const std::string material : {"aluminium alloy", "copper"}) {
    const Definition d = definition(7, material);
    PairSetup s;
    s.a = s.b = d.mat;
    s.r1 = s.r2 = d.radius;
    s.interaction.friction = d.mu;
    s.interaction.restitution = d.e;
    for (std::size_t row = 0; row < csv.rows.size(); ++row) {
      const double w0 = csv.num(row, "initial_angular_velocity_rad_s");
      const double w_expected = csv.num(row, "final_angular_velocity_rad_s");
      const ImpactResult r = sphere_sphere_impact(s, {0.2, 0, 0}, {0, 0, w0}, {-0.2, 0, 0}, {0, 0, -w0});
      ASSERT_TRUE(r.separated);
      EXPECT_NEAR(r.w.z / w_expected, 1.0, 0.01) << material << " w0 " << w0;
      EXPECT_NEAR(r.w2.z / -w_expected, 1.0, 0.01) << material << " w0 " << w0;
      EXPECT_LT(std::hypot(r.v.y, r.v.z), 1e-6 * d.radius * w0) << material;
      EXPECT_LT(std::hypot(r.v2.y, r.v2.z), 1e-6 * d.radius * w0) << material;
      // the normal restitution holds in the pair contact too
      EXPECT_NEAR(-r.v.x / 0.2, d.e, 0.01 * d.e) << material;
    }
  }
}

// Test 8: a small sphere (Al alloy, R1 = 0.1 m) spinning hits a big one at rest
// (R2 = 5 R1, density 1000x: PySPH's case A geometry, m2 = 1.25e5 m1), normal
// 0.2 m/s, mu = 0.4, e = 0.5.  The big sphere is effectively a rigid plane
// (mass and inertia ratios 1e-5), and with the same material the ratio of
// tangential to normal stiffness equals test 6's, so beta(chi) must follow the
// test 6 result: 1 % (+/-0.01 on beta) against our own test 6 over the whole
// curve, 1 % against beta = chi - 1 in gross sliding; against the paper's
// digitised case A +/-3 % full scale for chi <= 1 and, as in test 6, +/-0.08
// for 1 < chi <= 8 (beyond, case A and B of the figure differ from each other
// and from test 6: geometry not verified).
TEST(ChungOoi, Test8_TwoDifferentSpheresVaryingSpin) {
  const Definition d = definition(6, "aluminium alloy");
  const PairSetup s = test8_setup(d, 5, 1000);
  const ImpactSetup s6 = setup_of(d);
  const double vn = 0.2;
  expect_gross_sliding(s, vn);
  const Csv dig = read_reference_csv("chung_ooi_test8_beta_vs_chi_digitized_kratos.csv");
  for (std::size_t row = 0; row < dig.rows.size(); ++row) {
    if (dig.str(row, "series") != "Two spheres impact (case A)") continue;
    const double chi = dig.num(row, "chi=3.5*mu*(1+e)*Vcn/Vst"), y = dig.num(row, "beta=-V'st/Vst");
    const double beta = test8_beta(s, chi, vn);
    const double beta6 = test6_beta(s6, chi, vn);
    std::printf("test 8 digitised chi %.3f: beta %.4f, test 6 %.4f, case A %.4f\n", chi, beta, beta6, y);
    EXPECT_NEAR(beta, beta6, 0.01) << chi;
    if (chi <= 1) {
      EXPECT_NEAR(beta, y, 0.03) << chi;
    } else if (chi <= 8) {
      EXPECT_NEAR(beta, y, 0.08) << chi;
    }
  }
}

// Test 8 with finite R* and m* (issue 10 item 6): the same material, R2 = 2 R1
// (m2 = 8 m1, R* = 2/3 R1, m* = 8/9 m1).  For two solid spheres the tangential
// effective mass, 1 / (1/m1 + 1/m2 + R1^2/I1 + R2^2/I2) = m* / 3.5, has the same
// ratio to the normal one as a sphere on a plane (m / 3.5 against m), and the
// stiffness ratio k_t / k_n depends on the material only, so beta(chi) is the
// test 6 curve: within 0.01 of our own test 6 over the whole curve and within
// 0.01 of chi - 1 in gross sliding.  A wrong m*, R* or lever arm (each sphere's
// own radius to the contact point), or sphere 2's spin left out, moves beta by
// more than the tolerance: with sphere 2's rotational inertia left out the 3.5
// becomes 3.22, and beta in gross sliding 0.92 chi - 1 instead of chi - 1 (0.04 off at chi = 0.5).
TEST(ChungOoi, Test8_FiniteMassAndRadiusFollowTest6) {
  const Definition d = definition(6, "aluminium alloy");
  const PairSetup s = test8_setup(d, 2, 1);
  const ImpactSetup s6 = setup_of(d);
  const double vn = 0.2;
  expect_gross_sliding(s, vn);
  for (const double chi : {0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0}) {
    const double beta = test8_beta(s, chi, vn), beta6 = test6_beta(s6, chi, vn);
    std::printf("test 8, R2 = 2 R1, chi %.2f: beta %.4f, test 6 %.4f\n", chi, beta, beta6);
    EXPECT_NEAR(beta, beta6, 0.01) << chi;
  }
}

// Contact history must not depend on list bookkeeping.  The stick-regime
// oblique impact of two spheres (chi ~ 3, e = 1: the result depends on the
// whole tangential spring history, and without a dashpot a refresh at the
// same positions must reproduce the forces exactly) is repeated
//   (a) with a far-away particle added every 7 steps (a list rebuild and a
//       force refresh between steps each time; this caught refresh_forces()
//       advancing the springs a second time: spins off by 3 %): 1e-12;
//   (b) with both spheres moving at 830 m/s (Galilean invariance): natural
//       rebuilds while the pair crosses grid cells, which reorders the pair
//       (the stored spring changes sign with the row owner); round-off of
//       the large coordinates remains: 1e-9.
// And the sphere-plane version of (a), for wall-contact history: 1e-12.
TEST(ChungOoi, ContactHistorySurvivesListRebuilds) {
  const Definition d = definition(6, "aluminium alloy");
  const double R = d.radius, vn = 0.2;
  auto pair_run = [&](double e, bool insert, const Vec3& W, int& order_flips) {
    Model m;
    Interaction in;
    in.friction = d.mu;
    in.restitution = e;
    m.materials.add(d.mat, in);
    m.materials.set_all_interactions(in);
    m.gravity_m_s2 = {0, 0, 0};
    m.max_radius_m = R;
    m.domain.lo = {-10, -10, -10};
    m.domain.hi = {10, 10, 10};
    const double mass = sphere_mass(d.mat.density_kg_m3, R);
    m.dt_s = hertz_impact(m.materials.pair(0, 0).E_star, R / 2, mass / 2, vn).t_c / 1000;
    Simulation s(m, 1);
    const Vec3 n{std::sqrt(0.5), -std::sqrt(0.5), 0};
    const double gap = 3 * vn * m.dt_s;
    s.add_particle(0, R, -(R + gap / 2) * n, 0.5 * vn * n + W, {0, 0, 3.0});
    s.add_particle(0, R, (R + gap / 2) * n, -0.5 * vn * n + W, {0, 0, -1.0});
    // far, fixed particles spread the cell grid so the pair can land in different cells
    for (int k = 0; k < 200; ++k) s.add_particle(0, 0.01, {-3.0 + 0.03 * k, -3.0, -2.0});
    s.add_particle(0, 0.01, {3, 3, 2});
    bool touched = false, last = true;
    order_flips = 0;
    int added = 0;
    for (int k = 0; k < 100000; ++k) {
      if (insert && k % 7 == 0) {
        s.add_particle(0, 0.01, {0.3 * (added % 2 ? 1 : -1), -0.5 - 0.0137 * added, 0.2});
        ++added;
      }
      s.step();
      const bool order = index_of(s, 0) < index_of(s, 1);
      if (order != last) ++order_flips;
      last = order;
      if (s.report().pair_contacts > 0) {
        touched = true;
      } else if (touched) {
        break;
      }
    }
    const auto& P = s.state().particles;
    const std::size_t a = index_of(s, 0);
    return std::array<double, 4>{P.v[a].x - W.x, P.v[a].y - W.y, P.v[a].z - W.z, P.omega[a].z};
  };
  auto rel = [](const std::array<double, 4>& x, const std::array<double, 4>& y) {
    // velocities scaled by vn, spin by vn / R
    double worst = 0;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(x[k] - y[k]) / 0.2);
    return std::max(worst, std::fabs(x[3] - y[3]) / (0.2 / 0.1));
  };
  int flips = 0;
  const auto ref1 = pair_run(1.0, false, {}, flips);
  const auto ins = pair_run(1.0, true, {}, flips);
  std::printf("history (a) pair, insertions: max rel diff %.2e\n", rel(ref1, ins));
  EXPECT_LT(rel(ref1, ins), 1e-12);
  const auto mov = pair_run(1.0, false, {700, 450, 0}, flips);
  std::printf("history (b) pair, moving frame: max rel diff %.2e, row-owner flips %d\n", rel(ref1, mov), flips);
  EXPECT_LT(rel(ref1, mov), 1e-9);
  EXPECT_GE(flips, 2);  // the pair really was reordered during the contact
  // sphere-plane (test 6 geometry, chi = 3) with insertions
  auto wall_run = [&](bool insert) {
    Model m;
    Interaction in;
    in.friction = d.mu;
    in.restitution = 1.0;
    m.materials.add(d.mat, in);
    m.materials.add(rigid_material(), in);
    m.materials.set_all_interactions(in);
    m.gravity_m_s2 = {0, 0, 0};
    m.max_radius_m = R;
    m.domain.lo = {-10, -10, -10};
    m.domain.hi = {10, 10, 10};
    const double mass = sphere_mass(d.mat.density_kg_m3, R);
    m.dt_s = hertz_impact(m.materials.pair(0, 1).E_star, R, mass, vn).t_c / 1000;
    m.walls.push_back(Wall::plane("plane", {0, 0, 0}, {0, 0, 1}, 1));
    Simulation s(m, 1);
    const double vst = 3.5 * d.mu * 2.0 * vn / 3.0;
    s.add_particle(0, R, {0, 0, R + 3 * vn * m.dt_s}, {0, 0, -vn}, {0, -vst / R, 0});
    bool touched = false;
    int added = 0;
    for (int k = 0; k < 100000; ++k) {
      if (insert && k % 7 == 0) {
        s.add_particle(0, 0.01, {0.5 + 0.03 * (added % 50), 0.5 + 0.03 * (added / 50), 1.0});
        ++added;
      }
      s.step();
      if (s.report().wall_contacts > 0) {
        touched = true;
      } else if (touched) {
        break;
      }
    }
    const std::size_t a = index_of(s, 0);
    return std::array<double, 4>{s.state().particles.v[a].x, 0, s.state().particles.v[a].z, s.state().particles.omega[a].y};
  };
  const auto w0 = wall_run(false), w1 = wall_run(true);
  std::printf("history (a) wall, insertions: max rel diff %.2e\n", rel(w0, w1));
  EXPECT_LT(rel(w0, w1), 1e-12);
}
