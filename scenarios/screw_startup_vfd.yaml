# Start-up of a full screw conveyor by a variable-frequency drive (V/f ramp 1 -> 50 Hz in 0.3 s).
# The screw of screw_conveyor.yaml at twice the size (D = 120 mm, shaft 48 mm, pitch 120 mm,
# 0.48 m U-trough with hopper), filled with sand-like 10 mm grains (2500 kg/m^3) to above its
# axis, driven by a small 4-pole three-phase motor (15 W, 230 V, from its nameplate) through
# a 14:1 gearbox: the running load is about a third of the motor's rating, the breakaway of
# the full trough a real fraction of its locked-rotor torque.
# Same conveyor and motor as screw_startup_dol.yaml; compare current peak and time to speed.
# summary.json, machine.transient: breakaway torque, current peak, time to 95 % speed,
# trip (docs/output_schema.md).  About 2 min on one core.
augur: 1
name: screw_startup_vfd
seed: 11
time:
  end_s: 1.0
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 2500}
  - {name: steel, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, rolling_friction: 0.05, restitution: 0.5}
  pairs:
    - {materials: [grains, steel], friction: 0.4}
domain:
  lo_m: [-0.04, -0.12, -0.16]
  hi_m: [0.52, 0.12, 0.32]
walls:
  - name: screw
    type: screw
    material: steel
    params: {outer_diameter_m: 0.12, shaft_diameter_m: 0.048, pitch_m: 0.12, flight_thickness_m: 0.008,
             length_m: 0.468, starts: 1, hand: right, axis_point_m: [0.006, 0, 0], axis: [1, 0, 0], target_edge_m: 0.008}
    motion: {type: external}
  - name: trough
    type: housing
    material: steel
    params: {shape: trough, screw_outer_diameter_m: 0.12, clearance_m: 0.008, length_m: 0.48, wall_thickness_m: 0.008,
             inlet_start_m: 0.02, inlet_length_m: 0.1, hopper_height_m: 0.12,
             axis_point_m: [0, 0, 0], axis: [1, 0, 0], up: [0, 0, 1], target_edge_m: 0.008}
machine:
  shaft:
    wall: screw
    axis_point_m: [0, 0, 0]
    axis: [-1, 0, 0]            # a right-hand screw conveys towards +x turning this way
    inertia_kg_m2: 6.4e-3       # 32 x that of screw_conveyor.yaml (twice the size, same steel)
    bearing: {coulomb_Nm: 0.02, viscous_Nm_s: 1.0e-3}
  gearbox: {ratio: 14, efficiency: 0.94}   # 1350 rpm motor -> 96 rpm screw
  coupling: {stiffness_Nm_rad: 800, damping_Nm_s_rad: 0.4, interval_steps: 2}
  drive:
    type: induction
    start_s: 0.15               # the fill settles first
    nameplate: {power_W: 15, voltage_V: 230, frequency_Hz: 50, poles: 4, rated_speed_rpm: 1350,
                breakdown_torque_ratio: 2.4, locked_rotor_torque_ratio: 2.0, efficiency: 0.55, power_factor: 0.65,
                rotor_inertia_kg_m2: 2.0e-5}
    starter: {type: vfd, start_frequency_Hz: 1, frequency_Hz: 50, ramp_s: 0.3, boost_V: 20}
fill:
  - name: full_trough          # the conveyor full to its axis and above, settling until the drive starts
    region: {cylinder: {base_m: [0.024, 0, 0], axis: [1, 0, 0], radius_m: 0.062, height_m: 0.44}}
    mass_kg: 1.6                # 2.0 before 2026-12-18, of which about 0.39 kg (296 lattice sites) lay inside the
                                #   solid shaft, where a fill now places nothing: the same bed without them
    pattern: lattice
    lattice_jitter_m: 0.0004
    material: grains
    size: {uniform: {min_m: 0.009, max_m: 0.011}}
inlets:
  - name: feed
    region: {box: {lo_m: [0.03, -0.03, 0.10], hi_m: [0.11, 0.03, 0.18]}}
    mass_rate_kg_s: 0.1
    material: grains
    size: {uniform: {min_m: 0.009, max_m: 0.011}}
outlets:
  - name: discharge
    region: {box: {lo_m: [0.28, -0.12, -0.16], hi_m: [0.52, 0.12, -0.09]}}
output:
  snapshot_interval_s: 0.05
  series_interval_s: 0.002
