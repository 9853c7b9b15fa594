// Registration of the contact-law pieces.  Adding a piece touches compose.hpp
// only (its header aside): list it in its TypeList and every composition is compiled, once per
// instruction-set path (dem/isa.hpp).
#pragma once

#include <string>
#include <vector>

#include "dem/isa.hpp"
#include "dem/model.hpp"
#include "dem/simulation.hpp"

namespace augur::dem {

struct ContactKernels {
  ForceKernel forces = nullptr;        // without the dissipation tally
  ForceKernel forces_tally = nullptr;  // with it (Model::energy_tally)
  EnergyKernel elastic_energy = nullptr;
  // how far beyond touching a contact may hold in tension, for particles up to r_max (m)
  double (*contact_reach)(const MaterialTable&, double r_max) = nullptr;
  bool tangential_history = false;
  int rolling_history = 0;  // moments per contact (Rolling::kHistorySlots)
  int cohesion_history = 0;  // doubles per contact
};

// The compiled kernel for a composition on an instruction-set path; throws
// std::invalid_argument naming the valid choices.
ContactKernels find_contact_kernels(const ContactModelSpec& spec, isa::Path path = isa::active());

// Why the pieces of `spec` do not compose (a cohesion piece with a normal law
// it does not take), or empty if they do; the names are not checked.
std::string composition_problem(const ContactModelSpec& spec);

// The composition and its run-time choices, for logs and summaries:
// "hertz / restitution / mindlin / none / none, coulomb_limit elastic"
std::string describe(const ContactModelSpec& spec);

// Names accepted for each piece, in registration order.
std::vector<std::string> normal_law_names();
std::vector<std::string> damping_law_names();
std::vector<std::string> tangential_law_names();
std::vector<std::string> rolling_law_names();
std::vector<std::string> cohesion_law_names();

}  // namespace augur::dem
