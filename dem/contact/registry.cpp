#include "dem/contact/registry.hpp"

#include <stdexcept>
#include <string_view>

#include "dem/forces.hpp"

namespace augur::dem {

namespace {

template <class... T>
struct TypeList {};

// the registered pieces
using Normals = TypeList<HertzNormal, HookeNormal>;
using Dampings = TypeList<RestitutionDamping, NoDamping>;
using Tangentials = TypeList<MindlinTangential, NoTangential>;
using Rollings = TypeList<NoRolling, CdtRolling, EpsdRolling>;

template <class... T>
std::vector<std::string> names(TypeList<T...>) {
  return {T::kName...};
}

template <class N, class D, class T, class R>
bool match(const ContactModelSpec& s, ContactKernels& out) {
  if (s.normal != N::kName || s.damping != D::kName || s.tangential != T::kName || s.rolling != R::kName) return false;
  using Law = ContactLaw<N, D, T, R>;
  out.forces = &detail::compute_forces<Law>;
  out.elastic_energy = &detail::contact_energy<Law>;
  out.tangential_history = Law::kTangentialHistory;
  out.rolling_history = Law::kRollingHistory;
  return true;
}

template <class N, class D, class T, class... R>
bool over_rolling(const ContactModelSpec& s, ContactKernels& out, TypeList<R...>) {
  return (match<N, D, T, R>(s, out) || ...);
}
template <class N, class D, class... T>
bool over_tangential(const ContactModelSpec& s, ContactKernels& out, TypeList<T...>) {
  return (over_rolling<N, D, T>(s, out, Rollings{}) || ...);
}
template <class N, class... D>
bool over_damping(const ContactModelSpec& s, ContactKernels& out, TypeList<D...>) {
  return (over_tangential<N, D>(s, out, Tangentials{}) || ...);
}
template <class... N>
bool over_normal(const ContactModelSpec& s, ContactKernels& out, TypeList<N...>) {
  return (over_damping<N>(s, out, Dampings{}) || ...);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void check(std::string_view piece, const std::string& value, const std::vector<std::string>& valid) {
  for (const auto& v : valid)
    if (v == value) return;
  throw std::invalid_argument(std::string(piece) + " law '" + value + "' is not known; choose one of: " + join(valid));
}

}  // namespace

std::vector<std::string> normal_law_names() { return names(Normals{}); }
std::vector<std::string> damping_law_names() { return names(Dampings{}); }
std::vector<std::string> tangential_law_names() { return names(Tangentials{}); }
std::vector<std::string> rolling_law_names() { return names(Rollings{}); }

ContactKernels find_contact_kernels(const ContactModelSpec& spec) {
  check("normal", spec.normal, normal_law_names());
  check("damping", spec.damping, damping_law_names());
  check("tangential", spec.tangential, tangential_law_names());
  check("rolling", spec.rolling, rolling_law_names());
  ContactKernels k;
  over_normal(spec, k, Normals{});
  return k;
}

}  // namespace augur::dem
