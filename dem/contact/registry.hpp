// Registration of the contact-law pieces.  Adding a piece touches this file's
// .cpp only: list it in its TypeList and every composition is compiled.
#pragma once

#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/simulation.hpp"

namespace augur::dem {

struct ContactKernels {
  ForceKernel forces = nullptr;
  EnergyKernel elastic_energy = nullptr;
  bool tangential_history = false;
  bool rolling_history = false;
};

// The compiled kernel for a composition; throws std::invalid_argument naming the valid choices.
ContactKernels find_contact_kernels(const ContactModelSpec& spec);

// Names accepted for each piece, in registration order.
std::vector<std::string> normal_law_names();
std::vector<std::string> damping_law_names();
std::vector<std::string> tangential_law_names();
std::vector<std::string> rolling_law_names();

}  // namespace augur::dem
