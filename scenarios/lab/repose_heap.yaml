# Angle of repose by free pouring (issue 10 item 1's protocol; docs/validation/rolling_friction.md):
# spheres d = 3.6-4.4 mm poured from a fixed funnel region 70-90 mm above a
# flat disc of radius 60 mm (15 diameters); what spills over the rim falls into
# an outlet below.  The heap's surface is fitted all around by
# docs/validation/repose_heap.py, which runs this case over the friction, the
# rolling friction and the rolling law and plots the angle against mu;
#   augur lab repose scenarios/lab/repose_heap.yaml
# fits it in C++ (lab/measure.hpp, the same fit) over three seeds.
augur: 1
name: repose_heap
seed: 20261218
time:
  end_s: 3.5          # 2.5 s pouring, then 1.0 s to come to rest
  step_s: 2.0e-5      # Rayleigh fraction about 0.08
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.25, density_kg_m3: 2500}
interactions:
  default: {friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
domain:
  lo_m: [-0.12, -0.12, -0.04]
  hi_m: [0.12, 0.12, 0.13]
walls:
  - {name: base, type: mesh, material: grains, file: ../../assets/lab/heap_base_disc_r60mm.stl, unit_scale: 1.0}
inlets:
  - name: funnel
    region: {cylinder: {base_m: [0, 0, 0.07], axis: [0, 0, 1], radius_m: 0.012, height_m: 0.02}}
    mass_rate_kg_s: 0.12
    stop_s: 2.5
    material: grains
    size: {uniform: {min_m: 0.0036, max_m: 0.0044}}
    velocity_m_s: [0, 0, -0.2]
outlets:
  - name: spill
    region: {box: {lo_m: [-0.12, -0.12, -0.04], hi_m: [0.12, 0.12, -0.02]}}
lab:
  repose:
    base: {centre_m: [0, 0, 0], radius_m: 0.060}
    sectors: 16
    fit_from: 0.25      # the fitted band of the slope, fractions of the base radius
    fit_to: 0.85
output:
  snapshot_interval_s: 0.2
  series_interval_s: 0.01
