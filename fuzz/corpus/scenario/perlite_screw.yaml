# The perlite paper's screw conveyor (Karwat et al., "Calibration of bulk material model in
# DEM on example of perlite D18-DN", Eksploatacja i Niezawodnosc; Table 3): variant I, outer
# diameter 250 mm, shaft 139 mm, pitch 250 mm (variant II: --set walls[0].params.pitch_m=0.15,
# or `augur sweep ... --vary screw.pitch_m=0.15,0.25`), in a U-trough, choke-fed from a hopper,
# discharging through the bottom opening at the far end.  A 0.5 m section (2 pitches of
# variant I, 3.3 of variant II) and 1.5 s keep one case near two minutes of one core.
#
# Material (the paper's section 5 and Tables 1-2, docs/perlite_sweep.md):
#  - spheres of radius 5 mm (the paper's "5 mm particles": its Table 2 radii are 2/5/8 mm),
#    particle density 200 kg/m^3 (Table 2; bulk density 120 kg/m^3);
#  - Hertz-Mindlin with constant-torque (CDT) rolling resistance;
#  - perlite-perlite friction 0.5 and rolling resistance 0.3 (the middle of the paper's
#    calibration levels, where the angle of repose hardly depends on the rolling coefficient;
#    its Fig. 7 values are not in the text), perlite-steel friction 0.5 (Table 1 gives the
#    bulk outer friction 0.54; Fig. 10 maps particle friction to it, values not in the text);
#  - Young's modulus reduced to 1 MPa (real perlite grains: GPa) for a 1e-4 s step;
#    overlaps stay below 1 % of the radius under this shallow, light bed.
# Drive: a 0.12 kW 4-pole IEC 63 motor (400 V, 50 Hz, 1350 rpm; the section needs ~10-30 W)
# fed by a VFD whose frequency follows the target screw speed (starter.shaft_rpm), through a
# 20:1 two-stage helical gearbox (67 rpm at 50 Hz; CEMA efficiency 0.94) and a flexible coupling.
augur: 1
name: perlite_screw
seed: 7
time:
  end_s: 1.5
  step_s: 1.0e-4
  impact_speed_m_s: 1.2       # flight tip at 70 rpm 0.92 m/s; the short drop from the inlet
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: perlite, youngs_modulus_Pa: 1.0e6, poisson_ratio: 0.3, density_kg_m3: 200}
  - {name: steel, youngs_modulus_Pa: 1.0e6, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
  pairs:
    - {materials: [perlite, steel], friction: 0.5, rolling_friction: 0.1}
domain:
  lo_m: [-0.02, -0.16, -0.30]
  hi_m: [0.52, 0.16, 0.32]
walls:
  - name: screw
    type: screw
    material: steel
    params: {outer_diameter_m: 0.25, shaft_diameter_m: 0.139, pitch_m: 0.25, flight_thickness_m: 0.005,
             length_m: 0.49, starts: 1, hand: right, axis_point_m: [0.005, 0, 0], axis: [1, 0, 0], target_edge_m: 0.02}
    motion: {type: external}
  - name: trough
    type: housing
    material: steel
    params: {shape: trough, screw_outer_diameter_m: 0.25, clearance_m: 0.006, length_m: 0.5, wall_thickness_m: 0.005,
             inlet_start_m: 0.02, inlet_length_m: 0.18, outlet_length_m: 0.12, hopper_height_m: 0.07,
             axis_point_m: [0, 0, 0], axis: [1, 0, 0], up: [0, 0, 1], target_edge_m: 0.02}
machine:
  shaft:
    wall: screw
    axis_point_m: [0, 0, 0]
    axis: [-1, 0, 0]            # a right-hand screw conveys towards +x turning this way
    inertia_kg_m2: 0.075        # steel tube 139 x 6 mm and 5 mm flights over 0.49 m
    bearing: {coulomb_Nm: 0.5, viscous_Nm_s: 0.01}
  gearbox: {ratio: 20, efficiency: 0.94, rated_output_torque_Nm: 16}
  coupling: {stiffness_Nm_rad: 2000, damping_Nm_s_rad: 2, interval_steps: 8}   # omega_c K dt = 0.17 (bound 0.2)
  drive:
    type: induction
    start_s: 0.1
    nameplate: {power_W: 120, voltage_V: 400, frequency_Hz: 50, poles: 4, rated_speed_rpm: 1350,
                breakdown_torque_ratio: 2.2, locked_rotor_torque_ratio: 2.0, efficiency: 0.59, power_factor: 0.66,
                rotor_inertia_kg_m2: 0.00025}
    starter: {type: vfd, shaft_rpm: 70, ramp_s: 0.3, boost_V: 30}
    protection: {thermal: {rated_current_A: 0.45, class_s: 10}}
fill:
  - name: bed                   # the trough pre-filled (settles to ~1/3): steady state sooner
    region: {cylinder: {base_m: [0.01, 0, 0], axis: [1, 0, 0], radius_m: 0.124, height_m: 0.48}}
    count: 4000
    material: perlite
    size: {diameter_m: 0.010}
    pattern: random
inlets:
  - name: hopper                # choke feed: more than the screw takes at 70 rpm (1.2 kg/s)
    region: {box: {lo_m: [0.035, -0.08, 0.15], hi_m: [0.185, 0.08, 0.195]}}
    mass_rate_kg_s: 1.5
    material: perlite
    size: {diameter_m: 0.010}
outlets:
  - name: discharge
    region: {box: {lo_m: [0.30, -0.16, -0.30], hi_m: [0.52, 0.16, -0.15]}}
estimates:                      # CEMA 350 material table: expanded perlite 10C36, loading 30B, F_m 0.6
  loading_class: 30B
  material_factor: 0.6
  bulk_density_kg_m3: 120       # the paper's Table 2 (calibrated bulk density)
output:
  snapshot_interval_s: 0.2
  series_interval_s: 0.01
