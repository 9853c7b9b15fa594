# A small screw conveyor: a parametric screw (D = 60 mm, shaft 24 mm, pitch 60 mm)
# in a U-trough with a hopper, fed at 20 g/s, driven at 60 rpm through a gearbox
# and a compliant coupling by the Bullet drive train.  Geometry is built at load
# time from the parameters (no mesh files); `augur mesh screw|housing` writes the same.
augur: 1
name: screw_conveyor
seed: 11
time:
  end_s: 3.0
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
  - {name: steel, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, rolling_friction: 0.05, restitution: 0.5}
  pairs:
    - {materials: [grains, steel], friction: 0.4}
domain:
  lo_m: [-0.02, -0.06, -0.08]
  hi_m: [0.26, 0.06, 0.16]
walls:
  - name: screw
    type: screw
    material: steel
    params: {outer_diameter_m: 0.06, shaft_diameter_m: 0.024, pitch_m: 0.06, flight_thickness_m: 0.004,
             length_m: 0.234, starts: 1, hand: right, axis_point_m: [0.003, 0, 0], axis: [1, 0, 0], target_edge_m: 0.004}
    motion: {type: external}
  - name: trough
    type: housing
    material: steel
    params: {shape: trough, screw_outer_diameter_m: 0.06, clearance_m: 0.004, length_m: 0.24, wall_thickness_m: 0.004,
             inlet_start_m: 0.01, inlet_length_m: 0.05, hopper_height_m: 0.06,
             axis_point_m: [0, 0, 0], axis: [1, 0, 0], up: [0, 0, 1], target_edge_m: 0.004}
machine:
  shaft:
    wall: screw
    axis_point_m: [0, 0, 0]
    axis: [-1, 0, 0]            # a right-hand screw conveys towards +x turning this way
    inertia_kg_m2: 2.0e-4
    bearing: {coulomb_Nm: 0.005, viscous_Nm_s: 1.0e-4}
  gearbox: {ratio: 25, efficiency: 0.94}
  coupling: {stiffness_Nm_rad: 50, damping_Nm_s_rad: 0.05, interval_steps: 10}
  drive: {type: speed, rpm: 60, ramp_s: 0.2, start_s: 0.3, rotor_inertia_kg_m2: 5.0e-6}
inlets:
  - name: feed
    region: {box: {lo_m: [0.015, -0.015, 0.05], hi_m: [0.055, 0.015, 0.09]}}
    mass_rate_kg_s: 0.02
    material: grains
    size: {uniform: {min_m: 0.0045, max_m: 0.0055}}
outlets:
  - name: discharge
    region: {box: {lo_m: [0.14, -0.06, -0.08], hi_m: [0.26, 0.06, -0.045]}}
output:
  snapshot_interval_s: 0.05
  series_interval_s: 0.005
