# The perlite paper's lab targets (Table 1), fitted by
#   augur calibrate scenarios/lab/perlite_targets.yaml
# bulk density 100 kg/m3 (+-2 %), angle of repose 35.5 deg (+-1 deg), steel-perlite outer friction
# 0.54 (+-0.02), with EDEM's standard rolling friction at the paper's mu_r = 0.3 held fixed (one
# repose angle does not pin both frictions down: docs/validation/lab.md).  The targets are fitted in
# this order: the friction sets the angle and moves the other two, the particle density sets the
# bulk density alone, the particle-wall friction the outer friction alone.
augur_calibrate: 1
name: perlite
seeds: 1
max_runs: 15
set: [interactions.default.rolling_friction=0.3]
targets:
  - test: repose
    scenario: repose_perlite.yaml
    value: 35.5
    tolerance: 1.0
    adjust: {key: interactions.default.friction, min: 0.05, max: 0.9}
  - test: bulk_density
    scenario: bulk_density.yaml
    value: 100
    adjust: {key: "materials[perlite].density_kg_m3", min: 120, max: 400}
  - test: shear
    scenario: shear_box.yaml
    value: 0.54
    tolerance: 0.02
    reading: peak
    adjust: {key: "interactions.pairs[perlite,steel].friction", min: 0.1, max: 1.2}
