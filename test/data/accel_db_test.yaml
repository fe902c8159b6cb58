# Acceleration database of terrain_speed_arbiter: max vertical chassis acceleration a_max [m/s^2]
# (gravity excluded) over random road pairs, per roughness level S(Omega0) [1e-6 m^3] (paper's
# two-slope PSD, Omega0 = 1/(2 pi) cycle/m) and speed [m/s]. Built by `tsa build-db`; see README.
format: terrain_speed_arbiter/accel_database
format_version: 1
vehicle:
  name: vehicle_666
  sha256: 740268611ddbb3f570bcfdfc2d44ba389c70c7518d9d3214191262ab2c67b38b
tool_version: 0.1.0
build_date_utc: 2026-12-13T02:16:39Z
base_seed: 20090101
roads_per_level: 1
shard: all
generator:
  model: paper two-slope PSD (N1 = 2, N2 = 1.5), spectral synthesis
  coherence: ammon
  length_m: 100
  ds_m: 0.050000000000000003
  min_frequency_cpm: 0.01
  track_width_m: 1.6000000000000001
  fade_in_m: 5
simulator:
  dt_s: 0.001
  newmark_beta: 0.25
  newmark_gamma: 0.5
  newton_tolerance: 1.0000000000000001e-05
  run_in_m: 5
levels_s0: [2.244924096618746, 2.8284271247461903, 3.5635948725613571, 4.4898481932374921, 5.6568542494923806, 7.1271897451227142, 8.9796963864749841, 11.313708498984761, 14.254379490245428, 17.959392772949968, 22.627416997969522, 28.508758980490857, 35.918785545899937, 45.254833995939045, 57.017517960981714, 71.837571091799873, 90.509667991878089, 114.03503592196343, 143.67514218359975, 181.01933598375618, 228.07007184392685, 287.35028436719949, 362.03867196751236, 456.14014368785371, 574.70056873439898, 724.07734393502471, 912.28028737570742, 1149.401137468798, 1448.1546878700494, 1824.5605747514148, 2298.8022749375959, 2896.3093757400989, 3649.1211495028297, 4597.6045498751919, 5792.6187514801977, 7298.2422990056593, 9195.2090997503838, 11585.237502960395, 14596.484598011319, 18390.418199500768, 23170.475005920791, 29192.969196022637]
speeds_mps: [1, 3, 5, 7, 9]
levels:
  - s0: 2.244924096618746
    fit: {intercept_mps2: 0.38605407638633132, slope_mps2_per_mps: 0.024697293993897196, max_abs_residual_mps2: 0.046433573661997019}
    cells:
      - speed_mps: 1
        mean_mps2: 0.3643177967182315
        stddev_mps2: 0
        p90_mps2: 0.3643177967182315
        max_mps2: 0.3643177967182315
        failed_runs: 0
        a_max_per_road_mps2: [0.3643177967182315]
      - speed_mps: 3
        mean_mps2: 0.47642294567553772
        stddev_mps2: 0
        p90_mps2: 0.47642294567553772
        max_mps2: 0.47642294567553772
        failed_runs: 0
        a_max_per_road_mps2: [0.47642294567553772]
      - speed_mps: 5
        mean_mps2: 0.55597412001781432
        stddev_mps2: 0
        p90_mps2: 0.55597412001781432
        max_mps2: 0.55597412001781432
        failed_runs: 0
        a_max_per_road_mps2: [0.55597412001781432]
      - speed_mps: 7
        mean_mps2: 0.51250156068161468
        stddev_mps2: 0
        p90_mps2: 0.51250156068161468
        max_mps2: 0.51250156068161468
        failed_runs: 0
        a_max_per_road_mps2: [0.51250156068161468]
      - speed_mps: 9
        mean_mps2: 0.57587265741726512
        stddev_mps2: 0
        p90_mps2: 0.57587265741726512
        max_mps2: 0.57587265741726512
        failed_runs: 0
        a_max_per_road_mps2: [0.57587265741726512]
  - s0: 2.8284271247461903
    fit: {intercept_mps2: 0.4385901359670204, slope_mps2_per_mps: 0.028708562693892693, max_abs_residual_mps2: 0.061941575409103111}
    cells:
      - speed_mps: 1
        mean_mps2: 0.40535712325181
        stddev_mps2: 0
        p90_mps2: 0.40535712325181
        max_mps2: 0.40535712325181
        failed_runs: 0
        a_max_per_road_mps2: [0.40535712325181]
      - speed_mps: 3
        mean_mps2: 0.5866573994578016
        stddev_mps2: 0
        p90_mps2: 0.5866573994578016
        max_mps2: 0.5866573994578016
        failed_runs: 0
        a_max_per_road_mps2: [0.5866573994578016]
      - speed_mps: 5
        mean_mps2: 0.61617157550891954
        stddev_mps2: 0
        p90_mps2: 0.61617157550891954
        max_mps2: 0.61617157550891954
        failed_runs: 0
        a_max_per_road_mps2: [0.61617157550891954]
      - speed_mps: 7
        mean_mps2: 0.64791233522152292
        stddev_mps2: 0
        p90_mps2: 0.64791233522152292
        max_mps2: 0.64791233522152292
        failed_runs: 0
        a_max_per_road_mps2: [0.64791233522152292]
      - speed_mps: 9
        mean_mps2: 0.63502562480295155
        stddev_mps2: 0
        p90_mps2: 0.63502562480295155
        max_mps2: 0.63502562480295155
        failed_runs: 0
        a_max_per_road_mps2: [0.63502562480295155]
  - s0: 3.5635948725613571
    fit: {intercept_mps2: 0.57037608623439584, slope_mps2_per_mps: 0.018791379811117708, max_abs_residual_mps2: 0.062483724459338252}
    cells:
      - speed_mps: 1
        mean_mps2: 0.52668374158617537
        stddev_mps2: 0
        p90_mps2: 0.52668374158617537
        max_mps2: 0.52668374158617537
        failed_runs: 0
        a_max_per_road_mps2: [0.52668374158617537]
      - speed_mps: 3
        mean_mps2: 0.68923395012708721
        stddev_mps2: 0
        p90_mps2: 0.68923395012708721
        max_mps2: 0.68923395012708721
        failed_runs: 0
        a_max_per_road_mps2: [0.68923395012708721]
      - speed_mps: 5
        mean_mps2: 0.60998336134787523
        stddev_mps2: 0
        p90_mps2: 0.60998336134787523
        max_mps2: 0.60998336134787523
        failed_runs: 0
        a_max_per_road_mps2: [0.60998336134787523]
      - speed_mps: 7
        mean_mps2: 0.63943202045288161
        stddev_mps2: 0
        p90_mps2: 0.63943202045288161
        max_mps2: 0.63943202045288161
        failed_runs: 0
        a_max_per_road_mps2: [0.63943202045288161]
      - speed_mps: 9
        mean_mps2: 0.72693169596882301
        stddev_mps2: 0
        p90_mps2: 0.72693169596882301
        max_mps2: 0.72693169596882301
        failed_runs: 0
        a_max_per_road_mps2: [0.72693169596882301]
  - s0: 4.4898481932374921
    fit: {intercept_mps2: 0.67641667410316386, slope_mps2_per_mps: 0.026369123286383161, max_abs_residual_mps2: 0.087603928784085933}
    cells:
      - speed_mps: 1
        mean_mps2: 0.61518186860546109
        stddev_mps2: 0
        p90_mps2: 0.61518186860546109
        max_mps2: 0.61518186860546109
        failed_runs: 0
        a_max_per_road_mps2: [0.61518186860546109]
      - speed_mps: 3
        mean_mps2: 0.82797427556317393
        stddev_mps2: 0
        p90_mps2: 0.82797427556317393
        max_mps2: 0.82797427556317393
        failed_runs: 0
        a_max_per_road_mps2: [0.82797427556317393]
      - speed_mps: 5
        mean_mps2: 0.89586621931916555
        stddev_mps2: 0
        p90_mps2: 0.89586621931916555
        max_mps2: 0.89586621931916555
        failed_runs: 0
        a_max_per_road_mps2: [0.89586621931916555]
      - speed_mps: 7
        mean_mps2: 0.79926759408524028
        stddev_mps2: 0
        p90_mps2: 0.79926759408524028
        max_mps2: 0.79926759408524028
        failed_runs: 0
        a_max_per_road_mps2: [0.79926759408524028]
      - speed_mps: 9
        mean_mps2: 0.82613485489652638
        stddev_mps2: 0
        p90_mps2: 0.82613485489652638
        max_mps2: 0.82613485489652638
        failed_runs: 0
        a_max_per_road_mps2: [0.82613485489652638]
  - s0: 5.6568542494923806
    fit: {intercept_mps2: 0.66336021992207173, slope_mps2_per_mps: 0.039777999112472207, max_abs_residual_mps2: 0.046133031949427916}
    cells:
      - speed_mps: 1
        mean_mps2: 0.65700518708511613
        stddev_mps2: 0
        p90_mps2: 0.65700518708511613
        max_mps2: 0.65700518708511613
        failed_runs: 0
        a_max_per_road_mps2: [0.65700518708511613]
      - speed_mps: 3
        mean_mps2: 0.82882724920891626
        stddev_mps2: 0
        p90_mps2: 0.82882724920891626
        max_mps2: 0.82882724920891626
        failed_runs: 0
        a_max_per_road_mps2: [0.82882724920891626]
      - speed_mps: 5
        mean_mps2: 0.81611718353500495
        stddev_mps2: 0
        p90_mps2: 0.81611718353500495
        max_mps2: 0.81611718353500495
        failed_runs: 0
        a_max_per_road_mps2: [0.81611718353500495]
      - speed_mps: 7
        mean_mps2: 0.90354038478070742
        stddev_mps2: 0
        p90_mps2: 0.90354038478070742
        max_mps2: 0.90354038478070742
        failed_runs: 0
        a_max_per_road_mps2: [0.90354038478070742]
      - speed_mps: 9
        mean_mps2: 1.0564575170426382
        stddev_mps2: 0
        p90_mps2: 1.0564575170426382
        max_mps2: 1.0564575170426382
        failed_runs: 0
        a_max_per_road_mps2: [1.0564575170426382]
  - s0: 7.1271897451227142
    fit: {intercept_mps2: 0.79385912846991979, slope_mps2_per_mps: 0.043467290348419049, max_abs_residual_mps2: 0.13994862989921592}
    cells:
      - speed_mps: 1
        mean_mps2: 0.69737778891912294
        stddev_mps2: 0
        p90_mps2: 0.69737778891912294
        max_mps2: 0.69737778891912294
        failed_runs: 0
        a_max_per_road_mps2: [0.69737778891912294]
      - speed_mps: 3
        mean_mps2: 1.0642096294143928
        stddev_mps2: 0
        p90_mps2: 1.0642096294143928
        max_mps2: 1.0642096294143928
        failed_runs: 0
        a_max_per_road_mps2: [1.0642096294143928]
      - speed_mps: 5
        mean_mps2: 1.0671918355672259
        stddev_mps2: 0
        p90_mps2: 1.0671918355672259
        max_mps2: 1.0671918355672259
        failed_runs: 0
        a_max_per_road_mps2: [1.0671918355672259]
      - speed_mps: 7
        mean_mps2: 0.99318088799931958
        stddev_mps2: 0
        p90_mps2: 0.99318088799931958
        max_mps2: 0.99318088799931958
        failed_runs: 0
        a_max_per_road_mps2: [0.99318088799931958]
      - speed_mps: 9
        mean_mps2: 1.0451161117064753
        stddev_mps2: 0
        p90_mps2: 1.0451161117064753
        max_mps2: 1.0451161117064753
        failed_runs: 0
        a_max_per_road_mps2: [1.0451161117064753]
  - s0: 8.9796963864749841
    fit: {intercept_mps2: 0.70323573716339394, slope_mps2_per_mps: 0.080434191470720964, max_abs_residual_mps2: 0.10983458342796454}
    cells:
      - speed_mps: 1
        mean_mps2: 0.6738353452061504
        stddev_mps2: 0
        p90_mps2: 0.6738353452061504
        max_mps2: 0.6738353452061504
        failed_runs: 0
        a_max_per_road_mps2: [0.6738353452061504]
      - speed_mps: 3
        mean_mps2: 1.0448092593460041
        stddev_mps2: 0
        p90_mps2: 1.0448092593460041
        max_mps2: 1.0448092593460041
        failed_runs: 0
        a_max_per_road_mps2: [1.0448092593460041]
      - speed_mps: 5
        mean_mps2: 1.2152412779449633
        stddev_mps2: 0
        p90_mps2: 1.2152412779449633
        max_mps2: 1.2152412779449633
        failed_runs: 0
        a_max_per_road_mps2: [1.2152412779449633]
      - speed_mps: 7
        mean_mps2: 1.3133676387765043
        stddev_mps2: 0
        p90_mps2: 1.3133676387765043
        max_mps2: 1.3133676387765043
        failed_runs: 0
        a_max_per_road_mps2: [1.3133676387765043]
      - speed_mps: 9
        mean_mps2: 1.3173088769719181
        stddev_mps2: 0
        p90_mps2: 1.3173088769719181
        max_mps2: 1.3173088769719181
        failed_runs: 0
        a_max_per_road_mps2: [1.3173088769719181]
  - s0: 11.313708498984761
    fit: {intercept_mps2: 0.75626536667781652, slope_mps2_per_mps: 0.11359993934063022, max_abs_residual_mps2: 0.086274022619687862}
    cells:
      - speed_mps: 1
        mean_mps2: 0.78359128339875894
        stddev_mps2: 0
        p90_mps2: 0.78359128339875894
        max_mps2: 0.78359128339875894
        failed_runs: 0
        a_max_per_road_mps2: [0.78359128339875894]
      - speed_mps: 3
        mean_mps2: 1.1833392073193949
        stddev_mps2: 0
        p90_mps2: 1.1833392073193949
        max_mps2: 1.1833392073193949
        failed_runs: 0
        a_max_per_road_mps2: [1.1833392073193949]
      - speed_mps: 5
        mean_mps2: 1.3473705510100715
        stddev_mps2: 0
        p90_mps2: 1.3473705510100715
        max_mps2: 1.3473705510100715
        failed_runs: 0
        a_max_per_road_mps2: [1.3473705510100715]
      - speed_mps: 7
        mean_mps2: 1.5590141016321335
        stddev_mps2: 0
        p90_mps2: 1.5590141016321335
        max_mps2: 1.5590141016321335
        failed_runs: 0
        a_max_per_road_mps2: [1.5590141016321335]
      - speed_mps: 9
        mean_mps2: 1.6923907981238007
        stddev_mps2: 0
        p90_mps2: 1.6923907981238007
        max_mps2: 1.6923907981238007
        failed_runs: 0
        a_max_per_road_mps2: [1.6923907981238007]
  - s0: 14.254379490245428
    fit: {intercept_mps2: 1.1160341219754106, slope_mps2_per_mps: 0.060935425044721034, max_abs_residual_mps2: 0.343826406687054}
    cells:
      - speed_mps: 1
        mean_mps2: 0.83314314033307768
        stddev_mps2: 0
        p90_mps2: 0.83314314033307768
        max_mps2: 0.83314314033307768
        failed_runs: 0
        a_max_per_road_mps2: [0.83314314033307768]
      - speed_mps: 3
        mean_mps2: 1.6426668037966277
        stddev_mps2: 0
        p90_mps2: 1.6426668037966277
        max_mps2: 1.6426668037966277
        failed_runs: 0
        a_max_per_road_mps2: [1.6426668037966277]
      - speed_mps: 5
        mean_mps2: 1.6275359929620747
        stddev_mps2: 0
        p90_mps2: 1.6275359929620747
        max_mps2: 1.6275359929620747
        failed_runs: 0
        a_max_per_road_mps2: [1.6275359929620747]
      - speed_mps: 7
        mean_mps2: 1.4511385076801324
        stddev_mps2: 0
        p90_mps2: 1.4511385076801324
        max_mps2: 1.4511385076801324
        failed_runs: 0
        a_max_per_road_mps2: [1.4511385076801324]
      - speed_mps: 9
        mean_mps2: 1.320626540690846
        stddev_mps2: 0
        p90_mps2: 1.320626540690846
        max_mps2: 1.320626540690846
        failed_runs: 0
        a_max_per_road_mps2: [1.320626540690846]
  - s0: 17.959392772949968
    fit: {intercept_mps2: 1.2045723305379381, slope_mps2_per_mps: 0.095814482824235853, max_abs_residual_mps2: 0.1034270971743233}
    cells:
      - speed_mps: 1
        mean_mps2: 1.1969597161878509
        stddev_mps2: 0
        p90_mps2: 1.1969597161878509
        max_mps2: 1.1969597161878509
        failed_runs: 0
        a_max_per_road_mps2: [1.1969597161878509]
      - speed_mps: 3
        mean_mps2: 1.4665619850446219
        stddev_mps2: 0
        p90_mps2: 1.4665619850446219
        max_mps2: 1.4665619850446219
        failed_runs: 0
        a_max_per_road_mps2: [1.4665619850446219]
      - speed_mps: 5
        mean_mps2: 1.7296059397080621
        stddev_mps2: 0
        p90_mps2: 1.7296059397080621
        max_mps2: 1.7296059397080621
        failed_runs: 0
        a_max_per_road_mps2: [1.7296059397080621]
      - speed_mps: 7
        mean_mps2: 1.9787008074819123
        stddev_mps2: 0
        p90_mps2: 1.9787008074819123
        max_mps2: 1.9787008074819123
        failed_runs: 0
        a_max_per_road_mps2: [1.9787008074819123]
      - speed_mps: 9
        mean_mps2: 1.9634755787817377
        stddev_mps2: 0
        p90_mps2: 1.9634755787817377
        max_mps2: 1.9634755787817377
        failed_runs: 0
        a_max_per_road_mps2: [1.9634755787817377]
  - s0: 22.627416997969522
    fit: {intercept_mps2: 1.2479187088099986, slope_mps2_per_mps: 0.091028332792713634, max_abs_residual_mps2: 0.17672959103217845}
    cells:
      - speed_mps: 1
        mean_mps2: 1.1622174505705338
        stddev_mps2: 0
        p90_mps2: 1.1622174505705338
        max_mps2: 1.1622174505705338
        failed_runs: 0
        a_max_per_road_mps2: [1.1622174505705338]
      - speed_mps: 3
        mean_mps2: 1.6977332982203179
        stddev_mps2: 0
        p90_mps2: 1.6977332982203179
        max_mps2: 1.6977332982203179
        failed_runs: 0
        a_max_per_road_mps2: [1.6977332982203179]
      - speed_mps: 5
        mean_mps2: 1.6880430477571302
        stddev_mps2: 0
        p90_mps2: 1.6880430477571302
        max_mps2: 1.6880430477571302
        failed_runs: 0
        a_max_per_road_mps2: [1.6880430477571302]
      - speed_mps: 7
        mean_mps2: 1.8278087500490654
        stddev_mps2: 0
        p90_mps2: 1.8278087500490654
        max_mps2: 1.8278087500490654
        failed_runs: 0
        a_max_per_road_mps2: [1.8278087500490654]
      - speed_mps: 9
        mean_mps2: 1.8904441129122429
        stddev_mps2: 0
        p90_mps2: 1.8904441129122429
        max_mps2: 1.8904441129122429
        failed_runs: 0
        a_max_per_road_mps2: [1.8904441129122429]
  - s0: 28.508758980490857
    fit: {intercept_mps2: 1.501943113676385, slope_mps2_per_mps: 0.052211342963081192, max_abs_residual_mps2: 0.19757073431610439}
    cells:
      - speed_mps: 1
        mean_mps2: 1.3565837223233621
        stddev_mps2: 0
        p90_mps2: 1.3565837223233621
        max_mps2: 1.3565837223233621
        failed_runs: 0
        a_max_per_road_mps2: [1.3565837223233621]
      - speed_mps: 3
        mean_mps2: 1.7980005014394107
        stddev_mps2: 0
        p90_mps2: 1.7980005014394107
        max_mps2: 1.7980005014394107
        failed_runs: 0
        a_max_per_road_mps2: [1.7980005014394107]
      - speed_mps: 5
        mean_mps2: 1.9605705628078953
        stddev_mps2: 0
        p90_mps2: 1.9605705628078953
        max_mps2: 1.9605705628078953
        failed_runs: 0
        a_max_per_road_mps2: [1.9605705628078953]
      - speed_mps: 7
        mean_mps2: 1.9190119240643244
        stddev_mps2: 0
        p90_mps2: 1.9190119240643244
        max_mps2: 1.9190119240643244
        failed_runs: 0
        a_max_per_road_mps2: [1.9190119240643244]
      - speed_mps: 9
        mean_mps2: 1.7742744660280116
        stddev_mps2: 0
        p90_mps2: 1.7742744660280116
        max_mps2: 1.7742744660280116
        failed_runs: 0
        a_max_per_road_mps2: [1.7742744660280116]
  - s0: 35.918785545899937
    fit: {intercept_mps2: 1.5680408731176891, slope_mps2_per_mps: 0.10994564802531193, max_abs_residual_mps2: 0.17719025063182203}
    cells:
      - speed_mps: 1
        mean_mps2: 1.500796270511179
        stddev_mps2: 0
        p90_mps2: 1.500796270511179
        max_mps2: 1.500796270511179
        failed_runs: 0
        a_max_per_road_mps2: [1.500796270511179]
      - speed_mps: 3
        mean_mps2: 2.0750680678254469
        stddev_mps2: 0
        p90_mps2: 2.0750680678254469
        max_mps2: 2.0750680678254469
        failed_runs: 0
        a_max_per_road_mps2: [2.0750680678254469]
      - speed_mps: 5
        mean_mps2: 1.9405788626124267
        stddev_mps2: 0
        p90_mps2: 1.9405788626124267
        max_mps2: 1.9405788626124267
        failed_runs: 0
        a_max_per_road_mps2: [1.9405788626124267]
      - speed_mps: 7
        mean_mps2: 2.2157895710208715
        stddev_mps2: 0
        p90_mps2: 2.2157895710208715
        max_mps2: 2.2157895710208715
        failed_runs: 0
        a_max_per_road_mps2: [2.2157895710208715]
      - speed_mps: 9
        mean_mps2: 2.5209707487860342
        stddev_mps2: 0
        p90_mps2: 2.5209707487860342
        max_mps2: 2.5209707487860342
        failed_runs: 0
        a_max_per_road_mps2: [2.5209707487860342]
  - s0: 45.254833995939045
    fit: {intercept_mps2: 1.874772325731743, slope_mps2_per_mps: 0.12971069750498401, max_abs_residual_mps2: 0.25107323263032832}
    cells:
      - speed_mps: 1
        mean_mps2: 1.7534097906063988
        stddev_mps2: 0
        p90_mps2: 1.7534097906063988
        max_mps2: 1.7534097906063988
        failed_runs: 0
        a_max_per_road_mps2: [1.7534097906063988]
      - speed_mps: 3
        mean_mps2: 2.5061369363874961
        stddev_mps2: 0
        p90_mps2: 2.5061369363874961
        max_mps2: 2.5061369363874961
        failed_runs: 0
        a_max_per_road_mps2: [2.5061369363874961]
      - speed_mps: 5
        mean_mps2: 2.7743990458869914
        stddev_mps2: 0
        p90_mps2: 2.7743990458869914
        max_mps2: 2.7743990458869914
        failed_runs: 0
        a_max_per_road_mps2: [2.7743990458869914]
      - speed_mps: 7
        mean_mps2: 2.5316739756363029
        stddev_mps2: 0
        p90_mps2: 2.5316739756363029
        max_mps2: 2.5316739756363029
        failed_runs: 0
        a_max_per_road_mps2: [2.5316739756363029]
      - speed_mps: 9
        mean_mps2: 2.8812937792729518
        stddev_mps2: 0
        p90_mps2: 2.8812937792729518
        max_mps2: 2.8812937792729518
        failed_runs: 0
        a_max_per_road_mps2: [2.8812937792729518]
  - s0: 57.017517960981714
    fit: {intercept_mps2: 1.8339482968406933, slope_mps2_per_mps: 0.075736776160932814, max_abs_residual_mps2: 0.24343725000420835}
    cells:
      - speed_mps: 1
        mean_mps2: 1.666247822997418
        stddev_mps2: 0
        p90_mps2: 1.666247822997418
        max_mps2: 1.666247822997418
        failed_runs: 0
        a_max_per_road_mps2: [1.666247822997418]
      - speed_mps: 3
        mean_mps2: 2.3045958753277
        stddev_mps2: 0
        p90_mps2: 2.3045958753277
        max_mps2: 2.3045958753277
        failed_runs: 0
        a_max_per_road_mps2: [2.3045958753277]
      - speed_mps: 5
        mean_mps2: 2.3186214265898824
        stddev_mps2: 0
        p90_mps2: 2.3186214265898824
        max_mps2: 2.3186214265898824
        failed_runs: 0
        a_max_per_road_mps2: [2.3186214265898824]
      - speed_mps: 7
        mean_mps2: 2.1206684799630149
        stddev_mps2: 0
        p90_mps2: 2.1206684799630149
        max_mps2: 2.1206684799630149
        failed_runs: 0
        a_max_per_road_mps2: [2.1206684799630149]
      - speed_mps: 9
        mean_mps2: 2.3761152235278882
        stddev_mps2: 0
        p90_mps2: 2.3761152235278882
        max_mps2: 2.3761152235278882
        failed_runs: 0
        a_max_per_road_mps2: [2.3761152235278882]
  - s0: 71.837571091799873
    fit: {intercept_mps2: 2.131914452681916, slope_mps2_per_mps: 0.16204555605387527, max_abs_residual_mps2: 0.48404115341949527}
    cells:
      - speed_mps: 1
        mean_mps2: 1.8099188553162961
        stddev_mps2: 0
        p90_mps2: 1.8099188553162961
        max_mps2: 1.8099188553162961
        failed_runs: 0
        a_max_per_road_mps2: [1.8099188553162961]
      - speed_mps: 3
        mean_mps2: 2.6471275681417894
        stddev_mps2: 0
        p90_mps2: 2.6471275681417894
        max_mps2: 2.6471275681417894
        failed_runs: 0
        a_max_per_road_mps2: [2.6471275681417894]
      - speed_mps: 5
        mean_mps2: 3.4261833863707873
        stddev_mps2: 0
        p90_mps2: 3.4261833863707873
        max_mps2: 3.4261833863707873
        failed_runs: 0
        a_max_per_road_mps2: [3.4261833863707873]
      - speed_mps: 7
        mean_mps2: 3.2462685067084083
        stddev_mps2: 0
        p90_mps2: 3.2462685067084083
        max_mps2: 3.2462685067084083
        failed_runs: 0
        a_max_per_road_mps2: [3.2462685067084083]
      - speed_mps: 9
        mean_mps2: 3.1062833037472983
        stddev_mps2: 0
        p90_mps2: 3.1062833037472983
        max_mps2: 3.1062833037472983
        failed_runs: 0
        a_max_per_road_mps2: [3.1062833037472983]
  - s0: 90.509667991878089
    fit: {intercept_mps2: 2.585511860996605, slope_mps2_per_mps: 0.10674909484174748, max_abs_residual_mps2: 0.55510401427058964}
    cells:
      - speed_mps: 1
        mean_mps2: 2.1371569415677629
        stddev_mps2: 0
        p90_mps2: 2.1371569415677629
        max_mps2: 2.1371569415677629
        failed_runs: 0
        a_max_per_road_mps2: [2.1371569415677629]
      - speed_mps: 3
        mean_mps2: 3.4608631597924364
        stddev_mps2: 0
        p90_mps2: 3.4608631597924364
        max_mps2: 3.4608631597924364
        failed_runs: 0
        a_max_per_road_mps2: [3.4608631597924364]
      - speed_mps: 5
        mean_mps2: 3.2972492228737535
        stddev_mps2: 0
        p90_mps2: 3.2972492228737535
        max_mps2: 3.2972492228737535
        failed_runs: 0
        a_max_per_road_mps2: [3.2972492228737535]
      - speed_mps: 7
        mean_mps2: 2.7776515106182478
        stddev_mps2: 0
        p90_mps2: 2.7776515106182478
        max_mps2: 2.7776515106182478
        failed_runs: 0
        a_max_per_road_mps2: [2.7776515106182478]
      - speed_mps: 9
        mean_mps2: 3.0045235220687352
        stddev_mps2: 0
        p90_mps2: 3.0045235220687352
        max_mps2: 3.0045235220687352
        failed_runs: 0
        a_max_per_road_mps2: [3.0045235220687352]
  - s0: 114.03503592196343
    fit: {intercept_mps2: 2.7538272573751863, slope_mps2_per_mps: 0.3369992363105816, max_abs_residual_mps2: 0.56638486382418329}
    cells:
      - speed_mps: 1
        mean_mps2: 2.5244416298615846
        stddev_mps2: 0
        p90_mps2: 2.5244416298615846
        max_mps2: 2.5244416298615846
        failed_runs: 0
        a_max_per_road_mps2: [2.5244416298615846]
      - speed_mps: 3
        mean_mps2: 3.6942205503730725
        stddev_mps2: 0
        p90_mps2: 3.6942205503730725
        max_mps2: 3.6942205503730725
        failed_runs: 0
        a_max_per_road_mps2: [3.6942205503730725]
      - speed_mps: 5
        mean_mps2: 5.0052083027522771
        stddev_mps2: 0
        p90_mps2: 5.0052083027522771
        max_mps2: 5.0052083027522771
        failed_runs: 0
        a_max_per_road_mps2: [5.0052083027522771]
      - speed_mps: 7
        mean_mps2: 4.9074451035976887
        stddev_mps2: 0
        p90_mps2: 4.9074451035976887
        max_mps2: 4.9074451035976887
        failed_runs: 0
        a_max_per_road_mps2: [4.9074451035976887]
      - speed_mps: 9
        mean_mps2: 5.2204355203462374
        stddev_mps2: 0
        p90_mps2: 5.2204355203462374
        max_mps2: 5.2204355203462374
        failed_runs: 0
        a_max_per_road_mps2: [5.2204355203462374]
  - s0: 143.67514218359975
    fit: {intercept_mps2: 3.2852242454098519, slope_mps2_per_mps: 0.10430321951431182, max_abs_residual_mps2: 0.33741220864205124}
    cells:
      - speed_mps: 1
        mean_mps2: 3.0521152562821126
        stddev_mps2: 0
        p90_mps2: 3.0521152562821126
        max_mps2: 3.0521152562821126
        failed_runs: 0
        a_max_per_road_mps2: [3.0521152562821126]
      - speed_mps: 3
        mean_mps2: 3.9355461125948383
        stddev_mps2: 0
        p90_mps2: 3.9355461125948383
        max_mps2: 3.9355461125948383
        failed_runs: 0
        a_max_per_road_mps2: [3.9355461125948383]
      - speed_mps: 5
        mean_mps2: 3.6024277266054292
        stddev_mps2: 0
        p90_mps2: 3.6024277266054292
        max_mps2: 3.6024277266054292
        failed_runs: 0
        a_max_per_road_mps2: [3.6024277266054292]
      - speed_mps: 7
        mean_mps2: 3.7832349166151582
        stddev_mps2: 0
        p90_mps2: 3.7832349166151582
        max_mps2: 3.7832349166151582
        failed_runs: 0
        a_max_per_road_mps2: [3.7832349166151582]
      - speed_mps: 9
        mean_mps2: 3.8865410123966071
        stddev_mps2: 0
        p90_mps2: 3.8865410123966071
        max_mps2: 3.8865410123966071
        failed_runs: 0
        a_max_per_road_mps2: [3.8865410123966071]
  - s0: 181.01933598375618
    fit: {intercept_mps2: 2.901814001270159, slope_mps2_per_mps: 0.41412738364137497, max_abs_residual_mps2: 0.31984692538093107}
    cells:
      - speed_mps: 1
        mean_mps2: 2.9960944595306032
        stddev_mps2: 0
        p90_mps2: 2.9960944595306032
        max_mps2: 2.9960944595306032
        failed_runs: 0
        a_max_per_road_mps2: [2.9960944595306032]
      - speed_mps: 3
        mean_mps2: 4.4640430775752149
        stddev_mps2: 0
        p90_mps2: 4.4640430775752149
        max_mps2: 4.4640430775752149
        failed_runs: 0
        a_max_per_road_mps2: [4.4640430775752149]
      - speed_mps: 5
        mean_mps2: 4.8233531618629479
        stddev_mps2: 0
        p90_mps2: 4.8233531618629479
        max_mps2: 4.8233531618629479
        failed_runs: 0
        a_max_per_road_mps2: [4.8233531618629479]
      - speed_mps: 7
        mean_mps2: 5.4808587613788529
        stddev_mps2: 0
        p90_mps2: 5.4808587613788529
        max_mps2: 5.4808587613788529
        failed_runs: 0
        a_max_per_road_mps2: [5.4808587613788529]
      - speed_mps: 9
        mean_mps2: 6.4497694588053633
        stddev_mps2: 0
        p90_mps2: 6.4497694588053633
        max_mps2: 6.4497694588053633
        failed_runs: 0
        a_max_per_road_mps2: [6.4497694588053633]
  - s0: 228.07007184392685
    fit: {intercept_mps2: 3.1441121543481647, slope_mps2_per_mps: 0.37709638567387899, max_abs_residual_mps2: 0.62859418752652441}
    cells:
      - speed_mps: 1
        mean_mps2: 2.8926143524955195
        stddev_mps2: 0
        p90_mps2: 2.8926143524955195
        max_mps2: 2.8926143524955195
        failed_runs: 0
        a_max_per_road_mps2: [2.8926143524955195]
      - speed_mps: 3
        mean_mps2: 4.9039954988963261
        stddev_mps2: 0
        p90_mps2: 4.9039954988963261
        max_mps2: 4.9039954988963261
        failed_runs: 0
        a_max_per_road_mps2: [4.9039954988963261]
      - speed_mps: 5
        mean_mps2: 5.3574558427786947
        stddev_mps2: 0
        p90_mps2: 5.3574558427786947
        max_mps2: 5.3574558427786947
        failed_runs: 0
        a_max_per_road_mps2: [5.3574558427786947]
      - speed_mps: 7
        mean_mps2: 5.3830977642581406
        stddev_mps2: 0
        p90_mps2: 5.3830977642581406
        max_mps2: 5.3830977642581406
        failed_runs: 0
        a_max_per_road_mps2: [5.3830977642581406]
      - speed_mps: 9
        mean_mps2: 5.9093854378865514
        stddev_mps2: 0
        p90_mps2: 5.9093854378865514
        max_mps2: 5.9093854378865514
        failed_runs: 0
        a_max_per_road_mps2: [5.9093854378865514]
  - s0: 287.35028436719949
    fit: {intercept_mps2: 3.4993606294951607, slope_mps2_per_mps: 0.23170727715745648, max_abs_residual_mps2: 0.50026119368297861}
    cells:
      - speed_mps: 1
        mean_mps2: 3.2308067129696387
        stddev_mps2: 0
        p90_mps2: 3.2308067129696387
        max_mps2: 3.2308067129696387
        failed_runs: 0
        a_max_per_road_mps2: [3.2308067129696387]
      - speed_mps: 3
        mean_mps2: 4.6947436546505088
        stddev_mps2: 0
        p90_mps2: 4.6947436546505088
        max_mps2: 4.6947436546505088
        failed_runs: 0
        a_max_per_road_mps2: [4.6947436546505088]
      - speed_mps: 5
        mean_mps2: 4.8990497568325289
        stddev_mps2: 0
        p90_mps2: 4.8990497568325289
        max_mps2: 4.8990497568325289
        failed_runs: 0
        a_max_per_road_mps2: [4.8990497568325289]
      - speed_mps: 7
        mean_mps2: 4.9161031074052648
        stddev_mps2: 0
        p90_mps2: 4.9161031074052648
        max_mps2: 4.9161031074052648
        failed_runs: 0
        a_max_per_road_mps2: [4.9161031074052648]
      - speed_mps: 9
        mean_mps2: 5.0844649302292906
        stddev_mps2: 0
        p90_mps2: 5.0844649302292906
        max_mps2: 5.0844649302292906
        failed_runs: 0
        a_max_per_road_mps2: [5.0844649302292906]
  - s0: 362.03867196751236
    fit: {intercept_mps2: 4.7649345648316492, slope_mps2_per_mps: 0.4040566719531572, max_abs_residual_mps2: 0.96812400620056271}
    cells:
      - speed_mps: 1
        mean_mps2: 4.2008672305842438
        stddev_mps2: 0
        p90_mps2: 4.2008672305842438
        max_mps2: 4.2008672305842438
        failed_runs: 0
        a_max_per_road_mps2: [4.2008672305842438]
      - speed_mps: 3
        mean_mps2: 6.2576012083924422
        stddev_mps2: 0
        p90_mps2: 6.2576012083924422
        max_mps2: 6.2576012083924422
        failed_runs: 0
        a_max_per_road_mps2: [6.2576012083924422]
      - speed_mps: 5
        mean_mps2: 7.7533419307979976
        stddev_mps2: 0
        p90_mps2: 7.7533419307979976
        max_mps2: 7.7533419307979976
        failed_runs: 0
        a_max_per_road_mps2: [7.7533419307979976]
      - speed_mps: 7
        mean_mps2: 7.049917761468544
        stddev_mps2: 0
        p90_mps2: 7.049917761468544
        max_mps2: 7.049917761468544
        failed_runs: 0
        a_max_per_road_mps2: [7.049917761468544]
      - speed_mps: 9
        mean_mps2: 7.4333206062095014
        stddev_mps2: 0
        p90_mps2: 7.4333206062095014
        max_mps2: 7.4333206062095014
        failed_runs: 0
        a_max_per_road_mps2: [7.4333206062095014]
  - s0: 456.14014368785371
    fit: {intercept_mps2: 5.394375058233126, slope_mps2_per_mps: 0.58021701487474342, max_abs_residual_mps2: 1.5467069853657929}
    cells:
      - speed_mps: 1
        mean_mps2: 4.4278850877420766
        stddev_mps2: 0
        p90_mps2: 4.4278850877420766
        max_mps2: 4.4278850877420766
        failed_runs: 0
        a_max_per_road_mps2: [4.4278850877420766]
      - speed_mps: 3
        mean_mps2: 8.6817330882231492
        stddev_mps2: 0
        p90_mps2: 8.6817330882231492
        max_mps2: 8.6817330882231492
        failed_runs: 0
        a_max_per_road_mps2: [8.6817330882231492]
      - speed_mps: 5
        mean_mps2: 8.5301725895507268
        stddev_mps2: 0
        p90_mps2: 8.5301725895507268
        max_mps2: 8.5301725895507268
        failed_runs: 0
        a_max_per_road_mps2: [8.5301725895507268]
      - speed_mps: 7
        mean_mps2: 9.038339206013756
        stddev_mps2: 0
        p90_mps2: 9.038339206013756
        max_mps2: 9.038339206013756
        failed_runs: 0
        a_max_per_road_mps2: [9.038339206013756]
      - speed_mps: 9
        mean_mps2: 9.0696212067400239
        stddev_mps2: 0
        p90_mps2: 9.0696212067400239
        max_mps2: 9.0696212067400239
        failed_runs: 0
        a_max_per_road_mps2: [9.0696212067400239]
  - s0: 574.70056873439898
    fit: {intercept_mps2: 6.00947497868429, slope_mps2_per_mps: 0.50246167657404761, max_abs_residual_mps2: 0.75059714872675976}
    cells:
      - speed_mps: 1
        mean_mps2: 5.761339506531578
        stddev_mps2: 0
        p90_mps2: 5.761339506531578
        max_mps2: 5.761339506531578
        failed_runs: 0
        a_max_per_road_mps2: [5.761339506531578]
      - speed_mps: 3
        mean_mps2: 8.2674571571331921
        stddev_mps2: 0
        p90_mps2: 8.2674571571331921
        max_mps2: 8.2674571571331921
        failed_runs: 0
        a_max_per_road_mps2: [8.2674571571331921]
      - speed_mps: 5
        mean_mps2: 8.1667726895738486
        stddev_mps2: 0
        p90_mps2: 8.1667726895738486
        max_mps2: 8.1667726895738486
        failed_runs: 0
        a_max_per_road_mps2: [8.1667726895738486]
      - speed_mps: 7
        mean_mps2: 8.7761095659758634
        stddev_mps2: 0
        p90_mps2: 8.7761095659758634
        max_mps2: 8.7761095659758634
        failed_runs: 0
        a_max_per_road_mps2: [8.7761095659758634]
      - speed_mps: 9
        mean_mps2: 10.721495124931923
        stddev_mps2: 0
        p90_mps2: 10.721495124931923
        max_mps2: 10.721495124931923
        failed_runs: 0
        a_max_per_road_mps2: [10.721495124931923]
  - s0: 724.07734393502471
    fit: {intercept_mps2: 5.3100075026277906, slope_mps2_per_mps: 0.44935340010769331, max_abs_residual_mps2: 1.1578103352085576}
    cells:
      - speed_mps: 1
        mean_mps2: 4.6015505675269264
        stddev_mps2: 0
        p90_mps2: 4.6015505675269264
        max_mps2: 4.6015505675269264
        failed_runs: 0
        a_max_per_road_mps2: [4.6015505675269264]
      - speed_mps: 3
        mean_mps2: 7.8158780381594282
        stddev_mps2: 0
        p90_mps2: 7.8158780381594282
        max_mps2: 7.8158780381594282
        failed_runs: 0
        a_max_per_road_mps2: [7.8158780381594282]
      - speed_mps: 5
        mean_mps2: 7.7455560151292895
        stddev_mps2: 0
        p90_mps2: 7.7455560151292895
        max_mps2: 7.7455560151292895
        failed_runs: 0
        a_max_per_road_mps2: [7.7455560151292895]
      - speed_mps: 7
        mean_mps2: 9.197019233391126
        stddev_mps2: 0
        p90_mps2: 9.197019233391126
        max_mps2: 9.197019233391126
        failed_runs: 0
        a_max_per_road_mps2: [9.197019233391126]
      - speed_mps: 9
        mean_mps2: 8.1963777683884729
        stddev_mps2: 0
        p90_mps2: 8.1963777683884729
        max_mps2: 8.1963777683884729
        failed_runs: 0
        a_max_per_road_mps2: [8.1963777683884729]
  - s0: 912.28028737570742
    fit: {intercept_mps2: 6.0768526218824945, slope_mps2_per_mps: 0.80226094532370484, max_abs_residual_mps2: 2.2138703231149783}
    cells:
      - speed_mps: 1
        mean_mps2: 4.6652432440912222
        stddev_mps2: 0
        p90_mps2: 4.6652432440912222
        max_mps2: 4.6652432440912222
        failed_runs: 0
        a_max_per_road_mps2: [4.6652432440912222]
      - speed_mps: 3
        mean_mps2: 9.4217735315069735
        stddev_mps2: 0
        p90_mps2: 9.4217735315069735
        max_mps2: 9.4217735315069735
        failed_runs: 0
        a_max_per_road_mps2: [9.4217735315069735]
      - speed_mps: 5
        mean_mps2: 12.302027671615997
        stddev_mps2: 0
        p90_mps2: 12.302027671615997
        max_mps2: 12.302027671615997
        failed_runs: 0
        a_max_per_road_mps2: [12.302027671615997]
      - speed_mps: 7
        mean_mps2: 12.638746935518046
        stddev_mps2: 0
        p90_mps2: 12.638746935518046
        max_mps2: 12.638746935518046
        failed_runs: 0
        a_max_per_road_mps2: [12.638746935518046]
      - speed_mps: 9
        mean_mps2: 11.083330806680861
        stddev_mps2: 0
        p90_mps2: 11.083330806680861
        max_mps2: 11.083330806680861
        failed_runs: 0
        a_max_per_road_mps2: [11.083330806680861]
  - s0: 1149.401137468798
    fit: {intercept_mps2: 5.5028640780080327, slope_mps2_per_mps: 0.86079433426052365, max_abs_residual_mps2: 0.92891030520666995}
    cells:
      - speed_mps: 1
        mean_mps2: 5.4347481070618864
        stddev_mps2: 0
        p90_mps2: 5.4347481070618864
        max_mps2: 5.4347481070618864
        failed_runs: 0
        a_max_per_road_mps2: [5.4347481070618864]
      - speed_mps: 3
        mean_mps2: 9.0141573859962723
        stddev_mps2: 0
        p90_mps2: 9.0141573859962723
        max_mps2: 9.0141573859962723
        failed_runs: 0
        a_max_per_road_mps2: [9.0141573859962723]
      - speed_mps: 5
        mean_mps2: 9.5828788663458493
        stddev_mps2: 0
        p90_mps2: 9.5828788663458493
        max_mps2: 9.5828788663458493
        failed_runs: 0
        a_max_per_road_mps2: [9.5828788663458493]
      - speed_mps: 7
        mean_mps2: 10.806838130251604
        stddev_mps2: 0
        p90_mps2: 10.806838130251604
        max_mps2: 10.806838130251604
        failed_runs: 0
        a_max_per_road_mps2: [10.806838130251604]
      - speed_mps: 9
        mean_mps2: 12.321102781146076
        stddev_mps2: 0
        p90_mps2: 12.321102781146076
        max_mps2: 12.321102781146076
        failed_runs: 0
        a_max_per_road_mps2: [12.321102781146076]
  - s0: 1448.1546878700494
    fit: {intercept_mps2: 5.3367878326410576, slope_mps2_per_mps: 0.98978531534371694, max_abs_residual_mps2: 1.3019146979967271}
    cells:
      - speed_mps: 1
        mean_mps2: 5.0246584499880482
        stddev_mps2: 0
        p90_mps2: 5.0246584499880482
        max_mps2: 5.0246584499880482
        failed_runs: 0
        a_max_per_road_mps2: [5.0246584499880482]
      - speed_mps: 3
        mean_mps2: 9.6080584766689334
        stddev_mps2: 0
        p90_mps2: 9.6080584766689334
        max_mps2: 9.6080584766689334
        failed_runs: 0
        a_max_per_road_mps2: [9.6080584766689334]
      - speed_mps: 5
        mean_mps2: 9.5368433629078204
        stddev_mps2: 0
        p90_mps2: 9.5368433629078204
        max_mps2: 9.5368433629078204
        failed_runs: 0
        a_max_per_road_mps2: [9.5368433629078204]
      - speed_mps: 7
        mean_mps2: 12.818956040007892
        stddev_mps2: 0
        p90_mps2: 12.818956040007892
        max_mps2: 12.818956040007892
        failed_runs: 0
        a_max_per_road_mps2: [12.818956040007892]
      - speed_mps: 9
        mean_mps2: 12.942940972737784
        stddev_mps2: 0
        p90_mps2: 12.942940972737784
        max_mps2: 12.942940972737784
        failed_runs: 0
        a_max_per_road_mps2: [12.942940972737784]
  - s0: 1824.5605747514148
    fit: {intercept_mps2: 6.6817735141337442, slope_mps2_per_mps: 0.77416121854319286, max_abs_residual_mps2: 2.413631086034687}
    cells:
      - speed_mps: 1
        mean_mps2: 5.0423036466422504
        stddev_mps2: 0
        p90_mps2: 5.0423036466422504
        max_mps2: 5.0423036466422504
        failed_runs: 0
        a_max_per_road_mps2: [5.0423036466422504]
      - speed_mps: 3
        mean_mps2: 10.4551971115615
        stddev_mps2: 0
        p90_mps2: 10.4551971115615
        max_mps2: 10.4551971115615
        failed_runs: 0
        a_max_per_road_mps2: [10.4551971115615]
      - speed_mps: 5
        mean_mps2: 12.966210692884395
        stddev_mps2: 0
        p90_mps2: 12.966210692884395
        max_mps2: 12.966210692884395
        failed_runs: 0
        a_max_per_road_mps2: [12.966210692884395]
      - speed_mps: 7
        mean_mps2: 12.420788292783467
        stddev_mps2: 0
        p90_mps2: 12.420788292783467
        max_mps2: 12.420788292783467
        failed_runs: 0
        a_max_per_road_mps2: [12.420788292783467]
      - speed_mps: 9
        mean_mps2: 11.235593394987793
        stddev_mps2: 0
        p90_mps2: 11.235593394987793
        max_mps2: 11.235593394987793
        failed_runs: 0
        a_max_per_road_mps2: [11.235593394987793]
  - s0: 2298.8022749375959
    fit: {intercept_mps2: 7.0863950361277883, slope_mps2_per_mps: 1.062615733921191, max_abs_residual_mps2: 1.4348458292870578}
    cells:
      - speed_mps: 1
        mean_mps2: 6.7141649407619219
        stddev_mps2: 0
        p90_mps2: 6.7141649407619219
        max_mps2: 6.7141649407619219
        failed_runs: 0
        a_max_per_road_mps2: [6.7141649407619219]
      - speed_mps: 3
        mean_mps2: 11.353127786062606
        stddev_mps2: 0
        p90_mps2: 11.353127786062606
        max_mps2: 11.353127786062606
        failed_runs: 0
        a_max_per_road_mps2: [11.353127786062606]
      - speed_mps: 5
        mean_mps2: 12.610728607897947
        stddev_mps2: 0
        p90_mps2: 12.610728607897947
        max_mps2: 12.610728607897947
        failed_runs: 0
        a_max_per_road_mps2: [12.610728607897947]
      - speed_mps: 7
        mean_mps2: 15.959551002863183
        stddev_mps2: 0
        p90_mps2: 15.959551002863183
        max_mps2: 15.959551002863183
        failed_runs: 0
        a_max_per_road_mps2: [15.959551002863183]
      - speed_mps: 9
        mean_mps2: 15.21509081213145
        stddev_mps2: 0
        p90_mps2: 15.21509081213145
        max_mps2: 15.21509081213145
        failed_runs: 0
        a_max_per_road_mps2: [15.21509081213145]
  - s0: 2896.3093757400989
    fit: {intercept_mps2: 9.764200705912188, slope_mps2_per_mps: 0.74879870774884216, max_abs_residual_mps2: 1.9567216233775016}
    cells:
      - speed_mps: 1
        mean_mps2: 8.556277790283529
        stddev_mps2: 0
        p90_mps2: 8.556277790283529
        max_mps2: 8.556277790283529
        failed_runs: 0
        a_max_per_road_mps2: [8.556277790283529]
      - speed_mps: 3
        mean_mps2: 12.588169020242384
        stddev_mps2: 0
        p90_mps2: 12.588169020242384
        max_mps2: 12.588169020242384
        failed_runs: 0
        a_max_per_road_mps2: [12.588169020242384]
      - speed_mps: 5
        mean_mps2: 15.4649158680339
        stddev_mps2: 0
        p90_mps2: 15.4649158680339
        max_mps2: 15.4649158680339
        failed_runs: 0
        a_max_per_road_mps2: [15.4649158680339]
      - speed_mps: 7
        mean_mps2: 13.049070036776582
        stddev_mps2: 0
        p90_mps2: 13.049070036776582
        max_mps2: 13.049070036776582
        failed_runs: 0
        a_max_per_road_mps2: [13.049070036776582]
      - speed_mps: 9
        mean_mps2: 14.656584902934886
        stddev_mps2: 0
        p90_mps2: 14.656584902934886
        max_mps2: 14.656584902934886
        failed_runs: 0
        a_max_per_road_mps2: [14.656584902934886]
  - s0: 3649.1211495028297
    fit: {intercept_mps2: 7.5446897915703985, slope_mps2_per_mps: 1.7551664103560463, max_abs_residual_mps2: 0.88857635485094733}
    cells:
      - speed_mps: 1
        mean_mps2: 8.4112798470754981
        stddev_mps2: 0
        p90_mps2: 8.4112798470754981
        max_mps2: 8.4112798470754981
        failed_runs: 0
        a_max_per_road_mps2: [8.4112798470754981]
      - speed_mps: 3
        mean_mps2: 13.698765377489485
        stddev_mps2: 0
        p90_mps2: 13.698765377489485
        max_mps2: 13.698765377489485
        failed_runs: 0
        a_max_per_road_mps2: [13.698765377489485]
      - speed_mps: 5
        mean_mps2: 16.158227077395907
        stddev_mps2: 0
        p90_mps2: 16.158227077395907
        max_mps2: 16.158227077395907
        failed_runs: 0
        a_max_per_road_mps2: [16.158227077395907]
      - speed_mps: 7
        mean_mps2: 18.942278309211776
        stddev_mps2: 0
        p90_mps2: 18.942278309211776
        max_mps2: 18.942278309211776
        failed_runs: 0
        a_max_per_road_mps2: [18.942278309211776]
      - speed_mps: 9
        mean_mps2: 22.808268445662421
        stddev_mps2: 0
        p90_mps2: 22.808268445662421
        max_mps2: 22.808268445662421
        failed_runs: 0
        a_max_per_road_mps2: [22.808268445662421]
  - s0: 4597.6045498751919
    fit: {intercept_mps2: 9.9575527854446033, slope_mps2_per_mps: 0.95945773599014628, max_abs_residual_mps2: 2.1127809519283849}
    cells:
      - speed_mps: 1
        mean_mps2: 8.804229569506365
        stddev_mps2: 0
        p90_mps2: 8.804229569506365
        max_mps2: 8.804229569506365
        failed_runs: 0
        a_max_per_road_mps2: [8.804229569506365]
      - speed_mps: 3
        mean_mps2: 14.219840080340303
        stddev_mps2: 0
        p90_mps2: 14.219840080340303
        max_mps2: 14.219840080340303
        failed_runs: 0
        a_max_per_road_mps2: [14.219840080340303]
      - speed_mps: 5
        mean_mps2: 16.867622417323719
        stddev_mps2: 0
        p90_mps2: 16.867622417323719
        max_mps2: 16.867622417323719
        failed_runs: 0
        a_max_per_road_mps2: [16.867622417323719]
      - speed_mps: 7
        mean_mps2: 14.560975985447243
        stddev_mps2: 0
        p90_mps2: 14.560975985447243
        max_mps2: 14.560975985447243
        failed_runs: 0
        a_max_per_road_mps2: [14.560975985447243]
      - speed_mps: 9
        mean_mps2: 17.897929240139728
        stddev_mps2: 0
        p90_mps2: 17.897929240139728
        max_mps2: 17.897929240139728
        failed_runs: 0
        a_max_per_road_mps2: [17.897929240139728]
  - s0: 5792.6187514801977
    fit: {intercept_mps2: 12.028391058959595, slope_mps2_per_mps: 1.3802717040608061, max_abs_residual_mps2: 3.2601994180634311}
    cells:
      - speed_mps: 1
        mean_mps2: 10.148463344956973
        stddev_mps2: 0
        p90_mps2: 10.148463344956973
        max_mps2: 10.148463344956973
        failed_runs: 0
        a_max_per_road_mps2: [10.148463344956973]
      - speed_mps: 3
        mean_mps2: 19.429405589205444
        stddev_mps2: 0
        p90_mps2: 19.429405589205444
        max_mps2: 19.429405589205444
        failed_runs: 0
        a_max_per_road_mps2: [19.429405589205444]
      - speed_mps: 5
        mean_mps2: 17.080980482082875
        stddev_mps2: 0
        p90_mps2: 17.080980482082875
        max_mps2: 17.080980482082875
        failed_runs: 0
        a_max_per_road_mps2: [17.080980482082875]
      - speed_mps: 7
        mean_mps2: 21.917597612556332
        stddev_mps2: 0
        p90_mps2: 21.917597612556332
        max_mps2: 21.917597612556332
        failed_runs: 0
        a_max_per_road_mps2: [21.917597612556332]
      - speed_mps: 9
        mean_mps2: 21.190636977443422
        stddev_mps2: 0
        p90_mps2: 21.190636977443422
        max_mps2: 21.190636977443422
        failed_runs: 0
        a_max_per_road_mps2: [21.190636977443422]
  - s0: 7298.2422990056593
    fit: {intercept_mps2: 9.3611149416511239, slope_mps2_per_mps: 1.8972400262577671, max_abs_residual_mps2: 2.5661953660495853}
    cells:
      - speed_mps: 1
        mean_mps2: 8.6921596018593057
        stddev_mps2: 0
        p90_mps2: 8.6921596018593057
        max_mps2: 8.6921596018593057
        failed_runs: 0
        a_max_per_road_mps2: [8.6921596018593057]
      - speed_mps: 3
        mean_mps2: 17.619030386474009
        stddev_mps2: 0
        p90_mps2: 17.619030386474009
        max_mps2: 17.619030386474009
        failed_runs: 0
        a_max_per_road_mps2: [17.619030386474009]
      - speed_mps: 5
        mean_mps2: 19.627033292009127
        stddev_mps2: 0
        p90_mps2: 19.627033292009127
        max_mps2: 19.627033292009127
        failed_runs: 0
        a_max_per_road_mps2: [19.627033292009127]
      - speed_mps: 7
        mean_mps2: 24.669224127916795
        stddev_mps2: 0
        p90_mps2: 24.669224127916795
        max_mps2: 24.669224127916795
        failed_runs: 0
        a_max_per_road_mps2: [24.669224127916795]
      - speed_mps: 9
        mean_mps2: 23.870079811921443
        stddev_mps2: 0
        p90_mps2: 23.870079811921443
        max_mps2: 23.870079811921443
        failed_runs: 0
        a_max_per_road_mps2: [23.870079811921443]
  - s0: 9195.2090997503838
    fit: {intercept_mps2: 10.839031197929206, slope_mps2_per_mps: 1.8380213137739394, max_abs_residual_mps2: 2.8296059464302044}
    cells:
      - speed_mps: 1
        mean_mps2: 9.847446565272941
        stddev_mps2: 0
        p90_mps2: 9.847446565272941
        max_mps2: 9.847446565272941
        failed_runs: 0
        a_max_per_road_mps2: [9.847446565272941]
      - speed_mps: 3
        mean_mps2: 19.182701085681227
        stddev_mps2: 0
        p90_mps2: 19.182701085681227
        max_mps2: 19.182701085681227
        failed_runs: 0
        a_max_per_road_mps2: [19.182701085681227]
      - speed_mps: 5
        mean_mps2: 19.221863280835578
        stddev_mps2: 0
        p90_mps2: 19.221863280835578
        max_mps2: 19.221863280835578
        failed_runs: 0
        a_max_per_road_mps2: [19.221863280835578]
      - speed_mps: 7
        mean_mps2: 20.875574447916577
        stddev_mps2: 0
        p90_mps2: 20.875574447916577
        max_mps2: 20.875574447916577
        failed_runs: 0
        a_max_per_road_mps2: [20.875574447916577]
      - speed_mps: 9
        mean_mps2: 25.540707707072173
        stddev_mps2: 0
        p90_mps2: 25.540707707072173
        max_mps2: 25.540707707072173
        failed_runs: 0
        a_max_per_road_mps2: [25.540707707072173]
  - s0: 11585.237502960395
    fit: {intercept_mps2: 12.079748623393989, slope_mps2_per_mps: 2.4797690665352037, max_abs_residual_mps2: 2.5646289288963153}
    cells:
      - speed_mps: 1
        mean_mps2: 11.994888761032879
        stddev_mps2: 0
        p90_mps2: 11.994888761032879
        max_mps2: 11.994888761032879
        failed_runs: 0
        a_max_per_road_mps2: [11.994888761032879]
      - speed_mps: 3
        mean_mps2: 20.871731924781923
        stddev_mps2: 0
        p90_mps2: 20.871731924781923
        max_mps2: 20.871731924781923
        failed_runs: 0
        a_max_per_road_mps2: [20.871731924781923]
      - speed_mps: 5
        mean_mps2: 27.043222884966323
        stddev_mps2: 0
        p90_mps2: 27.043222884966323
        max_mps2: 27.043222884966323
        failed_runs: 0
        a_max_per_road_mps2: [27.043222884966323]
      - speed_mps: 7
        mean_mps2: 27.028857179031142
        stddev_mps2: 0
        p90_mps2: 27.028857179031142
        max_mps2: 27.028857179031142
        failed_runs: 0
        a_max_per_road_mps2: [27.028857179031142]
      - speed_mps: 9
        mean_mps2: 31.833041293314508
        stddev_mps2: 0
        p90_mps2: 31.833041293314508
        max_mps2: 31.833041293314508
        failed_runs: 0
        a_max_per_road_mps2: [31.833041293314508]
  - s0: 14596.484598011319
    fit: {intercept_mps2: 10.519730610729406, slope_mps2_per_mps: 2.6560441178287837, max_abs_residual_mps2: 3.7005057624281861}
    cells:
      - speed_mps: 1
        mean_mps2: 9.4752689661300042
        stddev_mps2: 0
        p90_mps2: 9.4752689661300042
        max_mps2: 9.4752689661300042
        failed_runs: 0
        a_max_per_road_mps2: [9.4752689661300042]
      - speed_mps: 3
        mean_mps2: 18.922323051011837
        stddev_mps2: 0
        p90_mps2: 18.922323051011837
        max_mps2: 18.922323051011837
        failed_runs: 0
        a_max_per_road_mps2: [18.922323051011837]
      - speed_mps: 5
        mean_mps2: 27.500456962301509
        stddev_mps2: 0
        p90_mps2: 27.500456962301509
        max_mps2: 27.500456962301509
        failed_runs: 0
        a_max_per_road_mps2: [27.500456962301509]
      - speed_mps: 7
        mean_mps2: 27.047834232598113
        stddev_mps2: 0
        p90_mps2: 27.047834232598113
        max_mps2: 27.047834232598113
        failed_runs: 0
        a_max_per_road_mps2: [27.047834232598113]
      - speed_mps: 9
        mean_mps2: 30.723621908760276
        stddev_mps2: 0
        p90_mps2: 30.723621908760276
        max_mps2: 30.723621908760276
        failed_runs: 0
        a_max_per_road_mps2: [30.723621908760276]
  - s0: 18390.418199500768
    fit: {intercept_mps2: 8.455831891797704, slope_mps2_per_mps: 3.3105653491432974, max_abs_residual_mps2: 2.3386857933326262}
    cells:
      - speed_mps: 1
        mean_mps2: 13.418329792893735
        stddev_mps2: 0
        p90_mps2: 13.418329792893735
        max_mps2: 13.418329792893735
        failed_runs: 0
        a_max_per_road_mps2: [13.418329792893735]
      - speed_mps: 3
        mean_mps2: 20.726213732560218
        stddev_mps2: 0
        p90_mps2: 20.726213732560218
        max_mps2: 20.726213732560218
        failed_runs: 0
        a_max_per_road_mps2: [20.726213732560218]
      - speed_mps: 5
        mean_mps2: 22.669972844181569
        stddev_mps2: 0
        p90_mps2: 22.669972844181569
        max_mps2: 22.669972844181569
        failed_runs: 0
        a_max_per_road_mps2: [22.669972844181569]
      - speed_mps: 7
        mean_mps2: 33.452842832140789
        stddev_mps2: 0
        p90_mps2: 33.452842832140789
        max_mps2: 33.452842832140789
        failed_runs: 0
        a_max_per_road_mps2: [33.452842832140789]
      - speed_mps: 9
        mean_mps2: 40.589605827420002
        stddev_mps2: 0
        p90_mps2: 40.589605827420002
        max_mps2: 40.589605827420002
        failed_runs: 0
        a_max_per_road_mps2: [40.589605827420002]
  - s0: 23170.475005920791
    fit: {intercept_mps2: 9.5223390718544376, slope_mps2_per_mps: 2.6200434243270312, max_abs_residual_mps2: 1.8804986399254915}
    cells:
      - speed_mps: 1
        mean_mps2: 13.66280426715802
        stddev_mps2: 0
        p90_mps2: 13.66280426715802
        max_mps2: 13.66280426715802
        failed_runs: 0
        a_max_per_road_mps2: [13.66280426715802]
      - speed_mps: 3
        mean_mps2: 19.262967984761023
        stddev_mps2: 0
        p90_mps2: 19.262967984761023
        max_mps2: 19.262967984761023
        failed_runs: 0
        a_max_per_road_mps2: [19.262967984761023]
      - speed_mps: 5
        mean_mps2: 20.742057553564102
        stddev_mps2: 0
        p90_mps2: 20.742057553564102
        max_mps2: 20.742057553564102
        failed_runs: 0
        a_max_per_road_mps2: [20.742057553564102]
      - speed_mps: 7
        mean_mps2: 29.743141682069147
        stddev_mps2: 0
        p90_mps2: 29.743141682069147
        max_mps2: 29.743141682069147
        failed_runs: 0
        a_max_per_road_mps2: [29.743141682069147]
      - speed_mps: 9
        mean_mps2: 31.496626980708015
        stddev_mps2: 0
        p90_mps2: 31.496626980708015
        max_mps2: 31.496626980708015
        failed_runs: 0
        a_max_per_road_mps2: [31.496626980708015]
  - s0: 29192.969196022637
    fit: {intercept_mps2: 13.194581353741359, slope_mps2_per_mps: 2.9090701057216837, max_abs_residual_mps2: 2.7678337691526202}
    cells:
      - speed_mps: 1
        mean_mps2: 13.335817690310423
        stddev_mps2: 0
        p90_mps2: 13.335817690310423
        max_mps2: 13.335817690310423
        failed_runs: 0
        a_max_per_road_mps2: [13.335817690310423]
      - speed_mps: 3
        mean_mps2: 24.689625440059029
        stddev_mps2: 0
        p90_mps2: 24.689625440059029
        max_mps2: 24.689625440059029
        failed_runs: 0
        a_max_per_road_mps2: [24.689625440059029]
      - speed_mps: 5
        mean_mps2: 25.931140101500144
        stddev_mps2: 0
        p90_mps2: 25.931140101500144
        max_mps2: 25.931140101500144
        failed_runs: 0
        a_max_per_road_mps2: [25.931140101500144]
      - speed_mps: 7
        mean_mps2: 33.272569614205899
        stddev_mps2: 0
        p90_mps2: 33.272569614205899
        max_mps2: 33.272569614205899
        failed_runs: 0
        a_max_per_road_mps2: [33.272569614205899]
      - speed_mps: 9
        mean_mps2: 36.60837853608389
        stddev_mps2: 0
        p90_mps2: 36.60837853608389
        max_mps2: 36.60837853608389
        failed_runs: 0
        a_max_per_road_mps2: [36.60837853608389]
