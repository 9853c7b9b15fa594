#include "machine/nameplate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "machine/common.hpp"

namespace augur::machine {

namespace {

constexpr const char* kPart = "induction motor nameplate";

enum class Figure { rated_torque, breakdown_torque, locked_rotor_torque, rated_current, efficiency,
                    power_factor, locked_rotor_current };

const char* figure_name(Figure f) {
  switch (f) {
    case Figure::rated_torque: return "rated torque T_N [N m]";
    case Figure::breakdown_torque: return "breakdown torque T_b [N m]";
    case Figure::locked_rotor_torque: return "locked-rotor torque T_LR [N m]";
    case Figure::rated_current: return "rated current I_N [A]";
    case Figure::efficiency: return "rated efficiency";
    case Figure::power_factor: return "rated power factor";
    case Figure::locked_rotor_current: return "locked-rotor current I_LR [A]";
  }
  return "";
}

struct Problem {
  InductionNameplate np;
  double s_N = 0, T_N = 0, w_e = 0;
  std::vector<Figure> figures;
  std::vector<double> targets;
  bool fit_core = false;  // R_fe is an unknown (else infinite)
  bool deep_bar = false;  // α is an unknown (else 0)
  bool deep_bar_x = false;  // β is an unknown (else 0)
  bool tie_rs = false;    // Rs = Rr (too few figures to fit both with α)
  // full parameter vector: ln Rs, ln Rr, ln X_l, ln X_m, ln R_fe, ln α, ln β; the solver moves `free`
  std::vector<double> full = std::vector<double>(7, 0.0);
  std::vector<std::size_t> free;
  std::vector<double> expand(const std::vector<double>& x) const {
    std::vector<double> f = full;
    for (std::size_t i = 0; i < free.size(); ++i) f[free[i]] = x[i];
    return f;
  }
  std::vector<double> free_part() const {
    std::vector<double> x;
    for (std::size_t i : free) x.push_back(full[i]);
    return x;
  }
};

InductionMotorCircuit circuit_of(const Problem& p, const std::vector<double>& xfree) {
  const std::vector<double> x = p.expand(xfree);
  InductionMotorCircuit m;
  m.poles = p.np.poles;
  m.f_rated_Hz = p.np.f_Hz;
  m.V_line_rated_V = p.np.V_line_V;
  m.P_rated_W = p.np.P_rated_W;
  m.J_rotor_kg_m2 = p.np.J_rotor_kg_m2;
  m.Rs_ohm = std::exp(p.tie_rs ? x[1] : x[0]);
  m.Rr_ohm = std::exp(x[1]);
  const double xl = std::exp(x[2]);
  m.Lls_H = p.np.leakage_split * xl / p.w_e;
  m.Llr_H = (1 - p.np.leakage_split) * xl / p.w_e;
  m.Lm_H = std::exp(x[3]) / p.w_e;
  if (p.fit_core) m.R_fe_ohm = std::exp(x[4]);
  if (p.deep_bar) m.deep_bar_factor = std::exp(x[5]);
  if (p.deep_bar_x) m.deep_bar_reactance_factor = std::exp(x[6]);
  return m;
}

std::vector<double> model_figures(const Problem& p, const std::vector<double>& x) {
  const InductionMotorCircuit m = circuit_of(p, x);
  const Supply sup = rated_supply(m);
  const InductionOperatingPoint rated = induction_at_slip(m, sup, p.s_N);
  const InductionOperatingPoint locked = induction_at_slip(m, sup, 1.0);
  std::vector<double> out;
  for (Figure f : p.figures) {
    switch (f) {
      case Figure::rated_torque: out.push_back(rated.torque_Nm); break;
      case Figure::breakdown_torque: out.push_back(induction_breakdown(m, sup).torque_Nm); break;
      case Figure::locked_rotor_torque: out.push_back(locked.torque_Nm); break;
      case Figure::rated_current: out.push_back(rated.current_A); break;
      case Figure::efficiency: out.push_back(rated.efficiency); break;
      case Figure::power_factor: out.push_back(rated.power_factor); break;
      case Figure::locked_rotor_current: out.push_back(locked.current_A); break;
    }
  }
  return out;
}

std::vector<double> residuals(const Problem& p, const std::vector<double>& x) {
  std::vector<double> r = model_figures(p, x);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = r[i] / p.targets[i] - 1;
  return r;
}

double sumsq(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

// Solves A y = b (n x n, row-major) by Gaussian elimination with partial pivoting.
bool solve_dense(std::vector<double> A, std::vector<double> b, std::vector<double>& y) {
  const std::size_t n = b.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(A[r * n + c]) > std::abs(A[piv * n + c])) piv = r;
    if (!(std::abs(A[piv * n + c]) > 1e-300)) return false;
    if (piv != c) {
      for (std::size_t k = 0; k < n; ++k) std::swap(A[c * n + k], A[piv * n + k]);
      std::swap(b[c], b[piv]);
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = A[r * n + c] / A[c * n + c];
      for (std::size_t k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }
  }
  y.assign(n, 0);
  for (std::size_t c = n; c-- > 0;) {
    double s = b[c];
    for (std::size_t k = c + 1; k < n; ++k) s -= A[c * n + k] * y[k];
    y[c] = s / A[c * n + c];
  }
  return true;
}

// Levenberg–Marquardt on the relative residuals; returns the iterations used.
int levenberg_marquardt(const Problem& p, std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> r = residuals(p, x);
  double f = sumsq(r);
  double lambda = 1e-3;
  int it = 0;
  for (; it < 500 && f > 1e-26; ++it) {
    const std::size_t m = r.size();
    std::vector<double> J(m * n);
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<double> xh = x;
      const double h = 1e-7;
      xh[j] += h;
      const std::vector<double> rh = residuals(p, xh);
      for (std::size_t i = 0; i < m; ++i) J[i * n + j] = (rh[i] - r[i]) / h;
    }
    std::vector<double> JtJ(n * n, 0), Jtr(n, 0);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t a = 0; a < n; ++a) {
        Jtr[a] -= J[i * n + a] * r[i];
        for (std::size_t b = 0; b < n; ++b) JtJ[a * n + b] += J[i * n + a] * J[i * n + b];
      }
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      std::vector<double> A = JtJ, dx;
      for (std::size_t a = 0; a < n; ++a) A[a * n + a] += lambda * (JtJ[a * n + a] + 1e-12);
      if (!solve_dense(A, Jtr, dx)) {
        lambda *= 10;
        continue;
      }
      std::vector<double> xn = x;
      for (std::size_t a = 0; a < n; ++a) xn[a] += std::clamp(dx[a], -2.0, 2.0);
      const std::vector<double> rn = residuals(p, xn);
      const double fn = sumsq(rn);
      if (std::isfinite(fn) && fn < f) {
        x = xn;
        r = rn;
        const double gain = f - fn;
        f = fn;
        lambda = std::max(lambda / 10, 1e-12);
        improved = true;
        if (gain < 1e-30) return it + 1;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return it;
}

}  // namespace

void validate(const InductionNameplate& np) {
  require_positive(kPart, "P_rated_W", np.P_rated_W);
  require_positive(kPart, "V_line_V", np.V_line_V);
  require_positive(kPart, "f_Hz", np.f_Hz);
  if (np.poles <= 0 || np.poles % 2 != 0) bad_drive_data(kPart, "poles", np.poles, "expected an even number >= 2");
  require_positive(kPart, "n_rated_rpm", np.n_rated_rpm);
  const double n_sync = 120 * np.f_Hz / np.poles;
  if (np.n_rated_rpm >= n_sync) {
    std::ostringstream os;
    os << "expected below the synchronous speed " << n_sync << " rpm (" << np.poles << " poles, " << np.f_Hz
       << " Hz): an induction motor runs below synchronous speed at rated load";
    bad_drive_data(kPart, "n_rated_rpm", np.n_rated_rpm, os.str());
  }
  require_positive(kPart, "breakdown_torque_ratio", np.breakdown_torque_ratio);
  if (np.breakdown_torque_ratio <= 1)
    bad_drive_data(kPart, "breakdown_torque_ratio", np.breakdown_torque_ratio,
                   "breakdown torque below rated torque: expected T_b/T_N > 1 (typically 2-3.5)");
  require_positive(kPart, "locked_rotor_torque_ratio", np.locked_rotor_torque_ratio);
  if (np.locked_rotor_torque_ratio >= np.breakdown_torque_ratio) {
    std::ostringstream os;
    os << "expected below the breakdown torque ratio " << np.breakdown_torque_ratio
       << ": a single-cage circuit has its largest torque at breakdown (deep-bar / double-cage rotors are not modelled)";
    bad_drive_data(kPart, "locked_rotor_torque_ratio", np.locked_rotor_torque_ratio, os.str());
  }
  require_positive(kPart, "I_rated_A", np.I_rated_A, true);
  require_positive(kPart, "efficiency", np.efficiency, true);
  require_positive(kPart, "power_factor", np.power_factor, true);
  require_positive(kPart, "locked_rotor_current_ratio", np.locked_rotor_current_ratio, true);
  require_positive(kPart, "J_rotor_kg_m2", np.J_rotor_kg_m2, true);
  const double s_N = 1 - np.n_rated_rpm / n_sync;
  if (np.efficiency >= 1 - s_N) {
    std::ostringstream os;
    os << "expected below 1 - s_N = " << 1 - s_N << ": the rotor copper loss alone is s_N/(1 - s_N) of the shaft power";
    bad_drive_data(kPart, "efficiency", np.efficiency, os.str());
  }
  if (np.power_factor > 1) bad_drive_data(kPart, "power_factor", np.power_factor, "expected a value in (0, 1]");
  const double I_min = np.P_rated_W / (kSqrt3 * np.V_line_V);
  if (np.I_rated_A > 0 && np.I_rated_A <= I_min) {
    std::ostringstream os;
    os << "expected above P/(sqrt3 V) = " << I_min << " A: efficiency x power factor would exceed 1";
    bad_drive_data(kPart, "I_rated_A", np.I_rated_A, os.str());
  }
  // efficiency x power factor, given or implied by the current: below 0.1 no motor runs (the smallest
  // fractional-horsepower induction motors reach about 0.15); such a nameplate has a unit or a figure wrong
  constexpr double kLeastEtaCosPhi = 0.1;
  if (np.I_rated_A > 0 && np.P_rated_W / (kSqrt3 * np.V_line_V * np.I_rated_A) < kLeastEtaCosPhi) {
    std::ostringstream os;
    os << "implies efficiency x power factor = P/(sqrt3 V I) = " << np.P_rated_W / (kSqrt3 * np.V_line_V * np.I_rated_A)
       << ", below " << kLeastEtaCosPhi << " (the smallest motors reach about 0.15): expected a rated current below "
       << np.P_rated_W / (kSqrt3 * np.V_line_V * kLeastEtaCosPhi) << " A (check the units and that V is the line voltage)";
    bad_drive_data(kPart, "I_rated_A", np.I_rated_A, os.str());
  }
  if (np.efficiency > 0 && np.power_factor > 0 && np.efficiency * np.power_factor < kLeastEtaCosPhi) {
    std::ostringstream os;
    os << "efficiency x power factor = " << np.efficiency * np.power_factor << ", below " << kLeastEtaCosPhi
       << " (the smallest motors reach about 0.15): expected the rated efficiency as a fraction (0.55, not 0.0055)";
    bad_drive_data(kPart, "efficiency", np.efficiency, os.str());
  }
  if (np.I_rated_A > 0 && np.efficiency > 0 && np.power_factor > 0) {
    const double I = np.P_rated_W / (kSqrt3 * np.V_line_V * np.efficiency * np.power_factor);
    if (std::abs(I / np.I_rated_A - 1) > 0.02) {
      std::ostringstream os;
      os << "inconsistent with P/(sqrt3 V eta cos phi) = " << I << " A (more than 2 % apart): give two of rated current, efficiency, power factor";
      bad_drive_data(kPart, "I_rated_A", np.I_rated_A, os.str());
    }
  }
  if (np.I_rated_A <= 0 && np.power_factor <= 0)
    bad_drive_data(kPart, "I_rated_A", np.I_rated_A,
                   "missing: give the rated current or the power factor (they fix the magnetising reactance)");
  if (np.locked_rotor_current_ratio > 0 && np.locked_rotor_current_ratio <= 1)
    bad_drive_data(kPart, "locked_rotor_current_ratio", np.locked_rotor_current_ratio, "expected I_LR/I_N > 1 (typically 5-8)");
  if (!(np.leakage_split > 0 && np.leakage_split < 1))
    bad_drive_data(kPart, "leakage_split", np.leakage_split, "expected Xls/(Xls + Xlr) in (0, 1)");
  require_positive(kPart, "tolerance", np.tolerance);
}

NameplateFit fit_induction_nameplate(const InductionNameplate& np) {
  validate(np);
  Problem p;
  p.np = np;
  const double n_sync = 120 * np.f_Hz / np.poles;
  p.s_N = 1 - np.n_rated_rpm / n_sync;
  p.w_e = 2 * kPi * np.f_Hz;
  const double w_s = p.w_e / (np.poles / 2.0);
  p.T_N = np.P_rated_W / rpm_to_rad_s(np.n_rated_rpm);
  // the electrical figures given: two of (I_N, eta, cos phi) fix the input power and need R_fe
  const bool hasI = np.I_rated_A > 0, hasE = np.efficiency > 0, hasP = np.power_factor > 0;
  double I_N = np.I_rated_A;
  if (!hasI && hasE && hasP) I_N = np.P_rated_W / (kSqrt3 * np.V_line_V * np.efficiency * np.power_factor);
  auto add = [&p](Figure f, double v) {
    p.figures.push_back(f);
    p.targets.push_back(v);
  };
  add(Figure::rated_torque, p.T_N);
  add(Figure::breakdown_torque, np.breakdown_torque_ratio * p.T_N);
  add(Figure::locked_rotor_torque, np.locked_rotor_torque_ratio * p.T_N);
  if (I_N > 0) add(Figure::rated_current, I_N);
  if (hasE) add(Figure::efficiency, np.efficiency);
  else if (hasP) add(Figure::power_factor, np.power_factor);
  if (np.locked_rotor_current_ratio > 0 && I_N > 0) add(Figure::locked_rotor_current, np.locked_rotor_current_ratio * I_N);
  p.fit_core = (int(hasI) + int(hasE) + int(hasP)) >= 2;

  // start: Rs = 0 Kloss / Thevenin estimates
  const double U = np.V_line_V / kSqrt3;
  const double k = np.breakdown_torque_ratio;
  const double xl = 3 * U * U / (2 * w_s * k * p.T_N);
  const double s_b = std::min(0.9, p.s_N * (k + std::sqrt(k * k - 1)));
  const double rr = s_b * xl;
  const double Ir = std::sqrt(p.T_N * w_s * p.s_N / (3 * rr));
  double Im = 0;
  if (I_N > 0) Im = std::sqrt(std::max(I_N * I_N - Ir * Ir, 0.09 * I_N * I_N));
  else Im = Ir * std::tan(std::acos(np.power_factor));
  const double xm = U / std::max(Im, 1e-6 * Ir);
  p.full = {std::log(0.5 * rr), std::log(rr), std::log(xl), std::log(xm), std::log(30 * xm), 0.0, 0.0};
  p.free = {0, 1, 2, 3};
  if (p.fit_core) p.free.push_back(4);

  NameplateFit fit;
  auto solve = [&]() {
    std::vector<double> x = p.free_part();
    fit.iterations += levenberg_marquardt(p, x);
    fit.circuit = circuit_of(p, x);
    const std::vector<double> got = model_figures(p, x);
    fit.residuals.clear();
    fit.max_relative_residual = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      fit.residuals.push_back({figure_name(p.figures[i]), p.targets[i], got[i]});
      fit.max_relative_residual = std::max(fit.max_relative_residual, std::abs(got[i] / p.targets[i] - 1));
    }
  };
  solve();
  if (!(fit.max_relative_residual <= np.tolerance) && np.allow_deep_bar) {
    // single cage cannot: let the rotor resistance rise with rotor frequency (deep bar)
    NameplateFit single = fit;
    const std::size_t m = p.targets.size();
    p.deep_bar = true;
    p.free = {1, 2, 3, 5};
    const bool has_ILR = std::find(p.figures.begin(), p.figures.end(), Figure::locked_rotor_current) != p.figures.end();
    if (has_ILR && m > p.free.size()) {
      p.deep_bar_x = true;
      p.free.push_back(6);
    }
    p.tie_rs = m <= p.free.size();
    if (!p.tie_rs) p.free.push_back(0);
    if (p.fit_core && m > p.free.size()) p.free.push_back(4);
    else p.fit_core = false;
    const std::vector<double> start = p.full;
    NameplateFit best = single;
    const std::vector<double> b_starts = p.deep_bar_x ? std::vector<double>{0.5, 2.0, 8.0} : std::vector<double>{1.0};
    for (double a0 : {0.5, 2.0, 8.0})
      for (double b0 : b_starts)
      for (double r0 : {1.0, 0.5, 0.2}) {  // a few starts: the deep-bar problem has local minima
        if (best.max_relative_residual <= 1e-9) break;
        p.full = start;
        p.full[5] = std::log(a0);
        p.full[6] = std::log(b0);
        p.full[1] = std::log(r0 * rr);
        p.full[0] = std::log(r0 * rr);
        fit.iterations = 0;
        solve();
        fit.deep_bar = true;
        if (fit.max_relative_residual < best.max_relative_residual) best = fit;
      }
    fit = best;  // the better of single cage and deep bar
  }
  const Breakdown b = induction_breakdown(fit.circuit, rated_supply(fit.circuit));
  const bool stable = b.slip > p.s_N;
  if (!(fit.max_relative_residual <= np.tolerance) || !stable) {
    std::ostringstream os;
    os << kPart << ": no " << (np.allow_deep_bar ? "single-cage or deep-bar " : "single-cage ")
       << "equivalent circuit reproduces these figures (largest relative residual "
       << fit.max_relative_residual << ", tolerance " << np.tolerance << (stable ? "" : ", rated point beyond breakdown")
       << "):";
    for (const auto& r : fit.residuals) os << "\n  " << r.figure << ": nameplate " << r.target << ", circuit " << r.fitted;
    os << "\n  check the ratios (T_b/T_N, T_LR/T_N, I_LR/I_N) and the rated speed";
    throw DriveError(os.str());
  }
  return fit;
}

}  // namespace augur::machine
