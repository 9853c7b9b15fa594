// Every composition of the registered contact-law pieces, compiled into one
// force kernel each for instruction-set path P (dem/isa.hpp), with and without
// the dissipation tally (kTally).  Included only by the kernels_<path>[_tally].cpp
// files, one per path and tally, which compile in parallel.
// Adding a piece: list it in its TypeList here.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include "dem/contact/registry.hpp"
#include "dem/forces.hpp"

namespace augur::dem::detail {

template <class... T>
struct TypeList {};

// the registered pieces
using Normals = TypeList<HertzNormal, HookeNormal>;
using Dampings = TypeList<RestitutionDamping, NoDamping>;
using Tangentials = TypeList<MindlinTangential, NoTangential>;
using Rollings = TypeList<NoRolling, CdtRolling, EpsdRolling, EdemStandardRolling, EdemRvdRolling>;
using Cohesions = TypeList<NoCohesion, SjkrCohesion, JkrCohesion>;

template <class... T>
std::vector<std::string> names(TypeList<T...>) {
  return {T::kName...};
}

// (a cohesion piece that does not compose with the normal law is not compiled with it, nor
// rolling resistance without friction)
template <isa::Path P, bool kTally, class N, class D, class T, class R, class C>
bool match(const ContactModelSpec& s, ContactKernels& out) {
  if constexpr (!C::template kComposesWith<N> || (!T::kHasHistory && !std::is_same_v<R, NoRolling>)) {
    (void)s, (void)out;
    return false;
  } else {
    if (s.normal != N::kName || s.damping != D::kName || s.tangential != T::kName || s.rolling != R::kName ||
        s.cohesion != C::kName)
      return false;
    using Law = ContactLaw<N, D, T, R, C>;
    (kTally ? out.forces_tally : out.forces) = &compute_forces<Law, P, kTally>;
    out.elastic_energy = &contact_energy<Law>;
    out.contact_reach = &detail::contact_reach<Law>;
    out.tangential_history = Law::kTangentialHistory;
    out.rolling_history = Law::kRollingSlots;
    out.cohesion_history = Law::kCohesionHistory;
    return true;
  }
}

template <isa::Path P, bool kTally, class N, class D, class T, class R, class... C>
bool over_cohesion(const ContactModelSpec& s, ContactKernels& out, TypeList<C...>) {
  return (match<P, kTally, N, D, T, R, C>(s, out) || ...);
}
template <isa::Path P, bool kTally, class N, class D, class T, class... R>
bool over_rolling(const ContactModelSpec& s, ContactKernels& out, TypeList<R...>) {
  return (over_cohesion<P, kTally, N, D, T, R>(s, out, Cohesions{}) || ...);
}
template <isa::Path P, bool kTally, class N, class D, class... T>
bool over_tangential(const ContactModelSpec& s, ContactKernels& out, TypeList<T...>) {
  return (over_rolling<P, kTally, N, D, T>(s, out, Rollings{}) || ...);
}
template <isa::Path P, bool kTally, class N, class... D>
bool over_damping(const ContactModelSpec& s, ContactKernels& out, TypeList<D...>) {
  return (over_tangential<P, kTally, N, D>(s, out, Tangentials{}) || ...);
}
template <isa::Path P, bool kTally, class... N>
bool over_normal(const ContactModelSpec& s, ContactKernels& out, TypeList<N...>) {
  return (over_damping<P, kTally, N>(s, out, Dampings{}) || ...);
}

// the kernels of composition `s` on path P, with or without the tally; false if no piece matches
// (or the cohesion piece does not compose with the normal law)
template <isa::Path P, bool kTally>
bool compose(const ContactModelSpec& s, ContactKernels& out) {
  return over_normal<P, kTally>(s, out, Normals{});
}

}  // namespace augur::dem::detail
