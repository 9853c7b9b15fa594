# Rotating drum: 2000 spheres tumbling in a horizontal drum driven at 30 rpm
# through a gearbox and a torsionally compliant coupling (a Bullet multibody
# drive train coupled two-way to the DEM).  The default demo: watch the bed in
# ParaView (runs/drum/run.xmf) and the drive torques and speed (runs/drum/plots.png).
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
    motion: {type: external}      # turned by the drive train below
  - {name: front, type: plane, material: steel, point_m: [0, 0, -0.01], normal: [0, 0, 1]}
  - {name: back, type: plane, material: steel, point_m: [0, 0, 0.01], normal: [0, 0, -1]}
machine:
  shaft:
    wall: drum
    axis_point_m: [0, 0, 0]
    axis: [0, 0, 1]
    inertia_kg_m2: 2.0e-3
    bearing: {coulomb_Nm: 0.002, viscous_Nm_s: 1.0e-4}
  gearbox: {ratio: 50, efficiency: 0.94}
  coupling: {stiffness_Nm_rad: 20, damping_Nm_s_rad: 0.1, interval_steps: 10}
  drive: {type: speed, rpm: 30, ramp_s: 0.3, start_s: 0.3, rotor_inertia_kg_m2: 2.0e-6}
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
