# Outer friction by direct shear (the perlite paper's section 2.4: the AB-2A apparatus,
# a 60 x 60 mm box at a normal stress of 500 kPa, the sample sheared over a steel plate;
# issue 12), run by `augur lab shear`:
#   augur lab shear scenarios/lab/shear_box.yaml
# The box: a fixed frame of four steel planes 60 x 60 mm standing on a steel plate; the
# sample, spheres of r = 2 mm (the paper's smallest) at 200 kg/m3, starts on a jittered
# lattice; a steel servo lid (motion: load, no mass: it moves at up to 2 m/s as the force is
# off) presses it with 1800 N = 500 kPa x 3600 mm2, the load rising over 0.02 s; from 0.05 s
# the plate moves at 0.1 m/s under the sample (inertial number about 2e-4: quasi-static) for 11 mm.  phi_z = F_S / F_N is read from the
# plate's own forces (the frame carries part of the lid's load by wall friction, the plate
# what reaches it), at the curve's peak and at 6 mm (10 % of the box).
# The stiffness: at 500 kPa a contact carries about sigma (2R)^2 = 8 N; with the lab's
# E = 5 MPa that would be a Hertz overlap near the radius itself.  The shear box has a
# stiffness of its own, E = 0.5 GPa (largest overlap under the load 5.8 % of R);
# docs/validation/lab.md shows the result against E = 5 GPa.
augur: 1
name: shear_box
seed: 21
time:
  end_s: 0.16
  rayleigh_fraction: 0.05  # edem_standard rolling at 500 kPa is unstable at 0.2 (docs/validation/lab.md)
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: edem_standard}
materials:
  - {name: perlite, youngs_modulus_Pa: 5.0e8, poisson_ratio: 0.25, density_kg_m3: 200}
  - {name: steel, youngs_modulus_Pa: 2.0e11, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
  pairs:
    - {materials: [perlite, steel], friction: 0.5, rolling_friction: 0.3, restitution: 0.5}
domain:
  lo_m: [-0.031, -0.031, -0.001]
  hi_m: [0.031, 0.031, 0.045]
gravity_m_s2: [0, 0, -9.81]
walls:
  - {name: plate, type: plane, material: steel, point_m: [0, 0, 0], normal: [0, 0, 1],
     motion: {type: translate, velocity_m_s: [0.1, 0, 0], start_s: 0.05}}
  - {name: frame_x0, type: plane, material: steel, point_m: [-0.03, 0, 0], normal: [1, 0, 0]}
  - {name: frame_x1, type: plane, material: steel, point_m: [0.03, 0, 0], normal: [-1, 0, 0]}
  - {name: frame_y0, type: plane, material: steel, point_m: [0, -0.03, 0], normal: [0, 1, 0]}
  - {name: frame_y1, type: plane, material: steel, point_m: [0, 0.03, 0], normal: [0, -1, 0]}
  - {name: lid, type: plane, material: steel, point_m: [0, 0, 0.0365], normal: [0, 0, -1],
     motion: {type: load, axis: [0, 0, -1], force_N: 1800, max_speed_m_s: 2.0, ramp_s: 0.02}}
fill:
  - name: sample
    region: {box: {lo_m: [-0.03, -0.03, 0], hi_m: [0.03, 0.03, 0.036]}}
    count: 1150
    material: perlite
    size: {diameter_m: 0.004}
    pattern: lattice
    lattice_jitter_m: 0.0002
lab:
  shear:
    plate: plate
    lid: lid
    area_m2: 0.0036
    at_displacement_m: 0.006
output:
  snapshot_interval_s: 0.01
  series_interval_s: 0.0002
