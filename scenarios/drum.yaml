# Rotating drum: 2000 spheres tumbling in a horizontal drum turning at 30 rpm.
# The default demo: watch the bed in ParaView (runs/drum/run.xmf) and the drive
# torque the particles put on the drum (runs/drum/plots.png).
augur: 1
name: drum
seed: 7
time:
  end_s: 1.5
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: beads, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
  - {name: steel, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, rolling_friction: 0.05, restitution: 0.5}
  pairs:
    - {materials: [beads, steel], friction: 0.6}
domain:
  lo_m: [-0.06, -0.06, -0.015]
  hi_m: [0.06, 0.06, 0.015]
gravity_m_s2: [0, -9.81, 0]
walls:
  - name: drum
    type: cylinder
    material: steel
    axis_point_m: [0, 0, 0]
    axis: [0, 0, 1]
    radius_m: 0.05
    inside: true
    motion: {type: rotate, axis_point_m: [0, 0, 0], axis: [0, 0, 1], rpm: 30, start_s: 0.3}
  - {name: front, type: plane, material: steel, point_m: [0, 0, -0.01], normal: [0, 0, 1]}
  - {name: back, type: plane, material: steel, point_m: [0, 0, 0.01], normal: [0, 0, -1]}
fill:
  - name: bed
    region: {cylinder: {base_m: [0, 0, -0.01], axis: [0, 0, 1], radius_m: 0.048, height_m: 0.02}}
    count: 2000
    material: beads
    size: {uniform: {min_m: 0.0025, max_m: 0.0035}}
    pattern: random
output:
  snapshot_interval_s: 0.02
  series_interval_s: 0.002
