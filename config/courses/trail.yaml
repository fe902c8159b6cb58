# Trail course, 3000 m: random roads of the paper's classes C and D (class averages and sub-levels)
# with grades of 5-15 % up and down (the rise of each persists) and occasional steps of 0.05-0.15 m,
# on gentle curves. For the arbiter on moderate roughness with slopes and small ledges.
format: terrain_speed_arbiter/course
format_version: 1
name: trail
ds_m: 0.05
track_width_m: 1.6
coherence: ammon
stretches:
  - {type: road, name: C start, length_m: 300, class: C, seed: 501}
  - {type: grade, name: climb 8 %, length_m: 150, percent: 8, class: C, seed: 502}
  - {type: road, name: D, length_m: 300, turn_deg: 30, class: D, seed: 503}
  - {type: step, name: ledge up 0.10, length_m: 20, class: D, seed: 504, height_m: 0.10}
  - {type: grade, name: descent 10 %, length_m: 200, percent: -10, class: D, sub_level: 2, seed: 505}
  - {type: road, name: C4, length_m: 350, turn_deg: -40, class: C, sub_level: 4, seed: 506}
  - {type: step, name: ledge down 0.15, length_m: 20, class: C, seed: 507, height_m: -0.15}
  - {type: grade, name: climb 15 %, length_m: 120, percent: 15, class: C, seed: 508}
  - {type: road, name: D5, length_m: 400, turn_deg: 35, class: D, sub_level: 5, seed: 509}
  - {type: grade, name: descent 5 %, length_m: 250, percent: -5, class: D, seed: 510}
  - {type: step, name: ledge up 0.05, length_m: 20, class: D, seed: 511, height_m: 0.05}
  - {type: road, name: C, length_m: 350, turn_deg: -25, class: C, seed: 512}
  - {type: grade, name: climb 12 %, length_m: 100, percent: 12, class: C, sub_level: 3, seed: 513}
  - {type: step, name: ledge up 0.08 left, length_m: 20, class: C, seed: 514, height_m: 0.08, side: left}
  - {type: road, name: D end, length_m: 400, class: D, seed: 515}
