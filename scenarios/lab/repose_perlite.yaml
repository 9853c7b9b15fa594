# Angle of repose of the perlite material (issue 12): the stand of repose_heap.yaml scaled to the
# perlite spheres, r = 5 mm (the paper's middle size) at 200 kg/m3.  The heap is poured onto a disc
# of radius 150 mm (15 diameters) from a fixed funnel region 175-225 mm above it (radius 45 mm) at
# 0.1 kg/s for 2.5 s, then comes to rest (time.stop_at_rest); its surface is fitted all around by
#   augur lab repose scenarios/lab/repose_perlite.yaml
# Hertz-Mindlin with EDEM's standard rolling friction (the paper's EDEM).  The disc is the
# 60 mm one of assets/lab scaled by 2.5 (STL carries no unit: unit_scale).  What spills over
# the rim falls into an outlet below.  augur calibrate fits the friction to the paper's 35.5 deg
# (docs/validation/lab.md).
augur: 1
name: repose_perlite
seed: 31
time:
  end_s: 4.0
  step_s: 2.5e-5
  stop_at_rest: {rms_speed_m_s: 0.005, hold_s: 0.05, after_s: 2.6}
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: edem_standard}
materials:
  - {name: perlite, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.25, density_kg_m3: 200}
interactions:
  default: {friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
domain:
  lo_m: [-0.3, -0.3, -0.1]
  hi_m: [0.3, 0.3, 0.33]
walls:
  - {name: base, type: mesh, material: perlite, file: ../../assets/lab/heap_base_disc_r60mm.stl, unit_scale: 2.5}
inlets:
  - name: funnel
    region: {cylinder: {base_m: [0, 0, 0.175], axis: [0, 0, 1], radius_m: 0.045, height_m: 0.05}}
    mass_rate_kg_s: 0.1
    stop_s: 2.5
    material: perlite
    size: {uniform: {min_m: 0.009, max_m: 0.011}}
    velocity_m_s: [0, 0, -0.3]
outlets:
  - name: spill
    region: {box: {lo_m: [-0.3, -0.3, -0.1], hi_m: [0.3, 0.3, -0.05]}}
lab:
  repose:
    base: {centre_m: [0, 0, 0], radius_m: 0.150}
output:
  snapshot_interval_s: 0.2
  series_interval_s: 0.01
