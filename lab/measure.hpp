// The virtual lab's measurements: what the perlite paper's lab tests weigh and
// photograph, taken from a bed's particles (centres, radii, masses).
//
//   bulk density     a measuring vessel filled by pouring and struck off level
//                    with its rim, then weighed: rho_b = m / V
//   angle of repose  the slope of a poured heap's surface, fitted in every
//                    azimuth sector, not read at one point
//   outer friction   a sample sheared over a plate under a normal load: F_S / F_N
//                    from the plate's forces, at the curve's peak and at a displacement
//
// Both are pure functions of the particles, tested against beds whose answer is
// known (tests/test_lab.cpp); `augur lab` (app/lab.cpp) runs the scenarios.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::lab {

// The bulk-density test's measuring vessel: an upright cylinder, open at its rim.
struct Vessel {
  Vec3 base_centre_m;
  Vec3 axis{0, 0, 1};   // unit, base -> rim (against gravity)
  double radius_m = 0;  // inner radius
  double height_m = 0;  // the rim above the base
  double volume_m3() const;
};

struct VesselFill {
  // the strike-off: the particles whose centres are inside the vessel and below the rim
  // (a straight edge drawn over the rim sweeps a centre above it off), over the volume
  double bulk_density_kg_m3 = 0;
  // each sphere's part below the rim (its cap), at its own density: no sphere counts whole or
  // not at all; the two figures bracket the strike-off's ambiguity of one layer
  double bulk_density_by_volume_kg_m3 = 0;
  double solid_fraction = 0;           // bulk_density / the particles' density (mass-weighted)
  // away from the walls and the top: of a grid of points (a tenth of the mean diameter d apart)
  // within r < R - 2d and 2d < height < H - 2d, the share inside a sphere
  double interior_solid_fraction = 0;
  double mass_kg = 0;                  // struck off: what the balance weighs
  double particle_density_kg_m3 = 0;   // of the struck-off particles, mass-weighted
  double mean_diameter_m = 0;          // of the struck-off particles
  std::int64_t below_rim = 0;          // particles struck off
  std::int64_t in_vessel = 0;          // centres inside the wall and above the base, any height
};
VesselFill measure_vessel(const Vessel& v, std::span<const Vec3> x, std::span<const double> radius_m,
                          std::span<const double> mass_kg);

// The angle-of-repose test's base: a disc on which the heap is poured.
struct HeapBase {
  Vec3 centre_m;
  Vec3 up{0, 0, 1};           // unit, against gravity
  double radius_m = 0;
  int sectors = 16;           // azimuth sectors, each fitted on its own
  double fit_from = 0.25;     // the fitted band of the slope, as fractions of the base radius:
  double fit_to = 0.85;       // clear of the heap's rounded top and its foot at the rim
};

struct HeapSector {
  double azimuth_from_rad = 0, azimuth_to_rad = 0;
  std::vector<double> r_m, top_m;  // the surface: per radial bin (one mean diameter wide), the highest sphere top
  bool fitted = false;             // at least 4 bins with a sphere
  double angle_deg = 0;            // atan of minus the least-squares slope of top_m on r_m
  double slope = 0, intercept_m = 0;
};

struct HeapFit {
  double angle_deg = 0;    // the mean over the fitted sectors (NaN when none is)
  double spread_deg = 0;   // their sample standard deviation
  int sectors_fitted = 0;
  std::int64_t on_base = 0;       // spheres above the base and within its radius plus the largest diameter
  double top_m = 0;               // the highest sphere top above the base
  double mean_diameter_m = 0;     // of the spheres on the base: the radial bin width
  std::vector<HeapSector> sectors;
};
HeapFit fit_heap(const HeapBase& b, std::span<const Vec3> x, std::span<const double> radius_m);

// The outer-friction test's direct shear box: the sample, held by a fixed frame and pressed
// by a lid under a normal load, is sheared over a plate moving in its own plane.
struct ShearBox {
  Vec3 normal{0, 0, 1};      // the plate's unit normal, towards the sample
  Vec3 direction{1, 0, 0};   // the plate's unit direction of travel (in its plane)
  double speed_m_s = 0;      // the plate's speed
  double start_s = 0;        // the plate starts moving (the sample is consolidated before)
  double area_m2 = 0;        // the box's cross-section: the normal stress F_N / A
  double at_m = 0.006;       // the displacement of the second reading (the paper: 10 % of the 60 mm box)
  double smooth_m = 0.0005;  // the curve is a moving mean over this much displacement
};

struct ShearCurve {
  // per series row after the start: the plate's displacement, the force the sample exerts
  // against its travel (F_S) and into it (F_N), and their moving-mean ratio phi = F_S / F_N
  std::vector<double> displacement_m, shear_force_N, normal_force_N, phi;
  double peak_phi = 0, peak_at_m = 0;  // the curve's largest phi and where
  double phi_at = 0;                   // phi at at_m (interpolated); NaN if the run ends before
  double normal_stress_Pa = 0;         // mean F_N / A over the shear
};
// `t_s` and `plate_force_N` (the particles' force on the plate, world frame) per series row.
ShearCurve measure_shear(const ShearBox& b, std::span<const double> t_s, std::span<const Vec3> plate_force_N);

// Unit vectors e1, e2 with (e1, e2, axis) right-handed; for axis z they are x and y.
void frame_about(const Vec3& axis, Vec3& e1, Vec3& e2);

}  // namespace augur::lab
