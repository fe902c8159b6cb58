# The model check's course (test/ros/model_check.test, scripts/make_imu_bag.py): 260 m straight, random
# roads of the paper's classes D and E and a 0.12 m cosine bump, driven in driving mode at the arbiter's
# limit: the mode's speed cap on D and E2, where the model check learns the vehicle's scale, the limit on E5,
# where a scale lowers it. Every 10 m stretch predicts a peak well above an IMU's noise.
format: terrain_speed_arbiter/course
format_version: 1
name: model check
ds_m: 0.05
track_width_m: 1.6
coherence: ammon
stretches:
  - {type: road, name: D5, length_m: 80, class: D, sub_level: 5, seed: 2501}
  - {type: road, name: E2, length_m: 60, class: E, sub_level: 2, seed: 2502}
  - {type: bump, name: bump 0.12, length_m: 20, class: E, seed: 2503, height_m: 0.12, bump_length_m: 0.6, at_m: 10}
  - {type: road, name: E5, length_m: 100, class: E, sub_level: 5, seed: 2504}
