# A real third-party auger in its housing (assets/third_party/fish_feeder, MIT,
# (c) 2019 Jason Hitesman), both imported from STL in millimetres, driven by a
# small 12 V DC gear motor.  The housing is a printable part standing on its end
# plate (bore along +z, feed slot facing +x, discharge hole in the opposite side near z = 72 mm);
# the auger file lies along x, so its pose turns it into the bore.  In use the
# feeder lies with the slot up: gravity is -x here.
augur: 1
name: fish_feeder
seed: 5
time:
  end_s: 2.0
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: pellets, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
  - {name: pla, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.35, density_kg_m3: 1250}
interactions:
  default: {friction: 0.3, rolling_friction: 0.02, restitution: 0.3}
domain:
  lo_m: [-0.04, -0.025, -0.005]
  hi_m: [0.04, 0.025, 0.10]
gravity_m_s2: [-9.81, 0, 0]
walls:
  - name: body
    type: mesh
    file: ../assets/third_party/fish_feeder/fish_feeder_body.stl
    unit_scale: 0.001
    material: pla
  - name: auger
    type: mesh
    file: ../assets/third_party/fish_feeder/fish_feeder_auger.stl
    unit_scale: 0.001
    material: pla
    # the file's axis (x, through y = 0, z = 10.73 mm) onto the bore axis (z, through x = -1.15, y = -0.035 mm)
    pose: {rotation: {axis: [0, 1, 0], angle_deg: -90}, translation_m: [0.00958, -0.000035, 0.0452]}
    motion: {type: external}
machine:
  shaft:
    wall: auger
    axis_point_m: [-0.00115, -0.000035, 0]
    axis: [0, 0, 1]
    inertia_kg_m2: 5.0e-7
    bearing: {coulomb_Nm: 1.0e-4, viscous_Nm_s: 1.0e-6}
  gearbox: {ratio: 30, efficiency: 0.8}
  coupling: {stiffness_Nm_rad: 0.5, damping_Nm_s_rad: 5.0e-4, interval_steps: 10}
  drive: {type: dc, voltage_V: 12, resistance_ohm: 2.0, torque_constant_Nm_A: 0.02, motor_inertia_kg_m2: 1.0e-6,
          ramp_s: 0.05, start_s: 0.1}
inlets:
  - name: hopper
    region: {box: {lo_m: [0.016, -0.008, 0.016], hi_m: [0.032, 0.008, 0.034]}}
    mass_rate_kg_s: 0.002
    material: pellets
    # 2.5 mm pellets: the flights clear the bore by only 0.64-0.72 mm (measured on the two STL
    # files at the pose below), and 2 mm pellets are drawn into that nip at t = 0.33 s and
    # squeezed past the overlap limit (health.max_overlap_ratio) with every seed tried and at
    # E = 5, 20 or 50 MPa alike: a geometric pinch, which a real feeder answers by crushing
    # the pellet or stalling.  2.5 mm pellets are pushed out of it (peak overlap 0.04 R)
    size: {diameter_m: 0.0025}
outlets:
  - name: discharge
    region: {box: {lo_m: [-0.04, -0.025, 0.05], hi_m: [-0.016, 0.025, 0.10]}}   # below the hole in the bottom of the bore
output:
  snapshot_interval_s: 0.02
  series_interval_s: 0.002
