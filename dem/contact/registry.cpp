#include "dem/contact/registry.hpp"

#include <stdexcept>
#include <string_view>

#include "dem/contact/compose.hpp"

namespace augur::dem {

namespace detail {
// compiled in kernels_<path>.cpp and kernels_<path>_tally.cpp
extern template bool compose<isa::Path::avx512, false>(const ContactModelSpec&, ContactKernels&);
extern template bool compose<isa::Path::avx2, false>(const ContactModelSpec&, ContactKernels&);
extern template bool compose<isa::Path::baseline, false>(const ContactModelSpec&, ContactKernels&);
extern template bool compose<isa::Path::avx512, true>(const ContactModelSpec&, ContactKernels&);
extern template bool compose<isa::Path::avx2, true>(const ContactModelSpec&, ContactKernels&);
extern template bool compose<isa::Path::baseline, true>(const ContactModelSpec&, ContactKernels&);
}  // namespace detail

namespace {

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

std::vector<std::string> normal_law_names() { return detail::names(detail::Normals{}); }
std::vector<std::string> damping_law_names() { return detail::names(detail::Dampings{}); }
std::vector<std::string> tangential_law_names() { return detail::names(detail::Tangentials{}); }
std::vector<std::string> rolling_law_names() { return detail::names(detail::Rollings{}); }
std::vector<std::string> cohesion_law_names() { return detail::names(detail::Cohesions{}); }

namespace detail {
// the normal laws cohesion piece C composes with
template <class C, class... N>
std::vector<std::string> normals_for(TypeList<N...>) {
  std::vector<std::string> v;
  ((C::template kComposesWith<N> ? v.push_back(N::kName) : void()), ...);
  return v;
}
template <class... C>
std::string problem(const ContactModelSpec& s, TypeList<C...>) {
  std::string why;
  auto one = [&](const char* name, const std::vector<std::string>& normals) {
    if (s.cohesion != name) return;
    for (const auto& n : normals)
      if (n == s.normal) return;
    why = "the cohesion law '" + s.cohesion + "' does not compose with the normal law '" + s.normal +
          "'; it takes normal: " + join(normals);
  };
  (one(C::kName, normals_for<C>(Normals{})), ...);
  return why;
}
}  // namespace detail

std::string describe(const ContactModelSpec& s) {
  std::string d = s.normal;
  for (const std::string* piece : {&s.damping, &s.tangential, &s.rolling, &s.cohesion}) d.append(" / ").append(*piece);
  d.append(", coulomb_limit ").append(coulomb_limit_name(s.coulomb_limit));
  return d;
}

std::string composition_problem(const ContactModelSpec& spec) {
  if (spec.rolling != NoRolling::kName && spec.tangential == NoTangential::kName)
    return "the rolling law '" + spec.rolling + "' needs tangential friction; it takes tangential: " +
           MindlinTangential::kName;
  return detail::problem(spec, detail::Cohesions{});
}

ContactKernels find_contact_kernels(const ContactModelSpec& spec, isa::Path path) {
  check("normal", spec.normal, normal_law_names());
  check("damping", spec.damping, damping_law_names());
  check("tangential", spec.tangential, tangential_law_names());
  check("rolling", spec.rolling, rolling_law_names());
  check("cohesion", spec.cohesion, cohesion_law_names());
  if (const std::string why = composition_problem(spec); !why.empty()) throw std::invalid_argument(why);
  ContactKernels k;
  switch (path) {
    case isa::Path::avx512: detail::compose<isa::Path::avx512, false>(spec, k), detail::compose<isa::Path::avx512, true>(spec, k); break;
    case isa::Path::avx2: detail::compose<isa::Path::avx2, false>(spec, k), detail::compose<isa::Path::avx2, true>(spec, k); break;
    case isa::Path::baseline: detail::compose<isa::Path::baseline, false>(spec, k), detail::compose<isa::Path::baseline, true>(spec, k); break;
  }
  return k;
}

}  // namespace augur::dem
