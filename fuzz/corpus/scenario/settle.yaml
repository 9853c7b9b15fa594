# The settle benchmark case as a scenario (bench/settle_case.hpp builds the
# same case in code for `augur bench settle`): 4096 spheres, d = 2 mm, released
# from a jittered lattice with small random velocities into a closed 40 x 40 mm box.
augur: 1
name: settle
seed: 20261213
time:
  end_s: 0.250005     # 33 334 steps of 7.5 us
  step_s: 7.5e-6
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: none}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 250}
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain:
  lo_m: [0, 0, 0]
  hi_m: [0.04, 0.04, 0.04]
neighbour: {skin_m: 0.0004}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.04, 0.04, 0.04]}
fill:
  - name: lattice
    region: {box: {lo_m: [0, 0, 0], hi_m: [0.04, 0.04, 0.04]}}
    count: 4096
    material: grains
    size: {diameter_m: 0.002}
    pattern: lattice
    lattice_jitter_m: 0.00024
    velocity_jitter_m_s: 0.05
output:
  snapshot_interval_s: 0.025
  series_interval_s: 0.0025
