// Particle sources and sinks: region fills, continuous inlets, outlets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/region.hpp"
#include "dem/rng.hpp"

namespace augur::dem {

// Particle diameter distribution.
struct SizeDistribution {
  enum class Kind { fixed, uniform, normal, list };
  Kind kind = Kind::fixed;
  double diameter_m = 0;                 // fixed
  double min_m = 0, max_m = 0;           // uniform; truncation bounds of normal
  double mean_m = 0, std_m = 0;          // normal (truncated to [min_m, max_m])
  std::vector<double> values_m;          // list: diameters
  std::vector<double> fractions;         // list: probability of each diameter, by number (sums to 1)

  double max_diameter() const;
  double min_diameter() const;
  double mean_volume() const;            // expected particle volume (m^3), for mass targets
  double sample_diameter(Rng& rng) const;
  // a list given by mass fractions, converted to number fractions
  static std::vector<double> mass_to_number_fractions(const std::vector<double>& d, const std::vector<double>& mass);
};

// Fill a region once, at the start of the run.
struct Fill {
  std::string name;
  Region region;
  std::int64_t count = 0;      // number of particles, or
  double mass_kg = 0;          // total mass (used when count == 0)
  int material = 0;
  SizeDistribution size;
  enum class Pattern { random, lattice };
  Pattern pattern = Pattern::random;
  double lattice_jitter_m = 0;   // lattice: uniform random offset in [-j, j] per axis
  Vec3 velocity_m_s;             // initial velocity
  double velocity_jitter_m_s = 0;  // plus a uniform random component in [-j, j] per axis
};

// Continuous insertion at a mass rate from an inlet region.
struct Inlet {
  std::string name;
  Region region;
  double mass_rate_kg_s = 0;
  double start_s = 0, stop_s = 1e300;
  double total_mass_kg = 1e300;   // stop after this much has been inserted
  double interval_s = 0;          // insert in batches this far apart (0: automatic)
  int material = 0;
  SizeDistribution size;
  Vec3 velocity_m_s;
  double velocity_jitter_m_s = 0;
  // each particle's velocity along gravity raised to what it would have reached falling
  // from the region's top: v_g' = sqrt(v_g^2 + 2 |g| h), h its depth below the top (the
  // region's bounding box), as LAMMPS's fix pour inserts; off, every particle starts at
  // velocity_m_s wherever in the region it appears
  bool fall_from_top = false;
};

// Particles whose centre enters the region are removed and counted as discharged.
struct Outlet {
  std::string name;
  Region region;
};

}  // namespace augur::dem
