# Mixed course, 3000 m: random roads of the paper's classes A to F in that order (class averages,
# smoothest first), each followed by a 20 m stretch with one bump of 0.10-0.20 m (cosine or half-round,
# on both tracks or on one), on gentle curves (at most 35 deg over several hundred metres, the headings
# summing to zero). For driving the arbiter from easy to rough ground in one run.
format: terrain_speed_arbiter/course
format_version: 1
name: mixed
ds_m: 0.05
track_width_m: 1.6          # the reference vehicle's (config/vehicle_666.yaml pivots at y = +-0.80)
coherence: ammon
stretches:
  - {type: road, name: A smooth, length_m: 400, class: A, seed: 101}
  - {type: bump, name: cosine 0.10, length_m: 20, height_m: 0.10, bump_length_m: 0.5}
  - {type: road, name: B, length_m: 380, turn_deg: 20, class: B, seed: 102}
  - {type: bump, name: half-round 0.12 on B, length_m: 20, class: B, seed: 202, height_m: 0.12, bump_length_m: 0.3,
     shape: halfround}
  - {type: road, name: C, length_m: 430, turn_deg: -30, class: C, seed: 103}
  - {type: bump, name: cosine 0.15, length_m: 20, height_m: 0.15, bump_length_m: 0.8}
  - {type: road, name: D, length_m: 460, turn_deg: 25, class: D, seed: 104}
  - {type: bump, name: cosine 0.20 left, length_m: 20, height_m: 0.20, bump_length_m: 1.0, side: left}
  - {type: road, name: E, length_m: 580, turn_deg: -35, class: E, seed: 105}
  - {type: bump, name: cosine 0.15 on E, length_m: 20, class: E, seed: 205, height_m: 0.15, bump_length_m: 0.6}
  - {type: road, name: F, length_m: 650, turn_deg: 20, class: F, seed: 106}
