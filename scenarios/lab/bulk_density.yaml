# Bulk density by free filling of a 1 dm3 measuring cylinder (the perlite paper's
# section 2.2 and Fig. 6; issue 12), run by `augur lab bulk-density`:
#   augur lab bulk-density scenarios/lab/bulk_density.yaml
# The vessel: D = H = 108.4 mm (V = 1.000 dm3), its wall continued above the rim so
# that the overfill stands in it.  The pour: spheres of r = 5 mm (the paper's middle
# size) at the paper's particle density 200 kg/m3 (Table 2), poured at 0.1 kg/s from
# a coaxial region of radius 35 mm 142-192 mm above the rim, each falling at the speed
# it would have from the region's top (fall_from_top, as LAMMPS's fix pour), 0.147 kg
# in all (1.3 times what the vessel holds).  The settle criterion: the run ends once
# the rms particle speed has stayed below 5 mm/s for 0.05 s after the pour.  The
# measurement (lab/measure.hpp): the particles whose centres are below the rim are
# weighed (a straight-edge strike-off), rho_b = m / V.  Hertz-Mindlin with EDEM's
# standard rolling friction (each particle's own angular velocity, arm R_i), as in
# the paper's EDEM.  `augur bench pour` is the same vessel and pour against LAMMPS.
augur: 1
name: bulk_density
seed: 11
time:
  end_s: 4.0                 # at most: 1.47 s pouring, then the bed comes to rest
  step_s: 2.5e-5             # 0.15 of the Rayleigh time
  stop_at_rest: {rms_speed_m_s: 0.005, hold_s: 0.05, after_s: 1.6}
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: edem_standard}
materials:
  - {name: perlite, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.25, density_kg_m3: 200}
interactions:
  default: {friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
domain:
  lo_m: [-0.0552, -0.0552, -0.01]
  hi_m: [0.0552, 0.0552, 0.31]
walls:
  - {name: floor, type: plane, material: perlite, point_m: [0, 0, 0], normal: [0, 0, 1]}
  - {name: vessel, type: cylinder, material: perlite, axis_point_m: [0, 0, 0], axis: [0, 0, 1], radius_m: 0.0542}
inlets:
  - name: pour
    region: {cylinder: {base_m: [0, 0, 0.25], axis: [0, 0, 1], radius_m: 0.035, height_m: 0.05}}
    mass_rate_kg_s: 0.1
    total_mass_kg: 0.1466
    material: perlite
    size: {diameter_m: 0.01}
    velocity_m_s: [0, 0, 0]
    fall_from_top: true
lab:
  bulk_density:
    vessel: {base_m: [0, 0, 0], axis: [0, 0, 1], radius_m: 0.0542, height_m: 0.1084}
output:
  snapshot_interval_s: 0.1
  series_interval_s: 0.005
