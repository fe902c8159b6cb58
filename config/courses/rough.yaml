# Rough course, 2000 m: random roads of the paper's classes E and F (class averages and sub-levels)
# broken by bumps (0.15-0.30 m), potholes (0.15-0.30 m deep, on one track) and steps (0.10-0.25 m, up
# and down, on both tracks or one), on gentle curves. For the arbiter's slow end: high roughness with
# obstacles it must see in the preview.
format: terrain_speed_arbiter/course
format_version: 1
name: rough
ds_m: 0.05
track_width_m: 1.6
coherence: ammon
stretches:
  - {type: road, name: E lead-in, length_m: 250, class: E, seed: 301}
  - {type: bump, name: bump 0.15 on E, length_m: 30, class: E, seed: 302, height_m: 0.15, bump_length_m: 0.8}
  - {type: road, name: F2, length_m: 200, turn_deg: 15, class: F, sub_level: 2, seed: 303}
  - {type: pothole, name: pothole 0.15 left, length_m: 20, depth_m: 0.15, pothole_length_m: 0.6, side: left}
  - {type: road, name: E4, length_m: 200, turn_deg: -20, class: E, sub_level: 4, seed: 304}
  - {type: step, name: step up 0.20, length_m: 20, height_m: 0.20}
  - {type: road, name: F, length_m: 250, turn_deg: 25, class: F, seed: 305}
  - {type: step, name: step down 0.25 right, length_m: 20, class: F, seed: 306, height_m: -0.25, side: right}
  - {type: road, name: E, length_m: 200, class: E, seed: 307}
  - {type: pothole, name: pothole 0.30 right on E, length_m: 20, class: E, seed: 308, depth_m: 0.30,
     pothole_length_m: 1.0, side: right}
  - {type: bump, name: half-round 0.30, length_m: 20, height_m: 0.30, bump_length_m: 0.6, shape: halfround}
  - {type: road, name: F5, length_m: 250, turn_deg: -20, class: F, sub_level: 5, seed: 309}
  - {type: step, name: step up 0.10 right, length_m: 20, height_m: 0.10, side: right}
  - {type: road, name: E2, length_m: 250, class: E, sub_level: 2, seed: 310}
  - {type: bump, name: bump 0.25 on F, length_m: 30, class: F, seed: 311, height_m: 0.25, bump_length_m: 1.5}
  - {type: road, name: F run-out, length_m: 220, turn_deg: 10, class: F, seed: 312}
