# Acceleration database of terrain_speed_arbiter: max vertical chassis acceleration a_max [m/s^2]
# (gravity excluded) over random road pairs, per roughness level S(Omega0) [1e-6 m^3] (paper's
# two-slope PSD, Omega0 = 1/(2 pi) cycle/m) and speed [m/s]. Built by `tsa build-db`; see README.
format: terrain_speed_arbiter/accel_database
format_version: 1
vehicle:
  name: vehicle_666
  sha256: 822f3438a625fd3cf944c787c47a8c65faf675842bb37fed456e01c94964db05
tool_version: 0.1.0
build_date_utc: 2026-12-17T21:58:17Z
base_seed: 20090101
roads_per_level: 1
shard: all
generator:
  model: paper two-slope PSD (N1 = 2, N2 = 1.5), spectral synthesis
  coherence: ammon
  length_m: 100
  ds_m: 0.050000000000000003
  min_frequency_cpm: 0.01
  max_frequency_cpm: 0
  track_width_m: 1.6000000000000001
  ammon_omega_p_radpm: 0.80000000000000004
  ammon_p: 0.5
  ammon_a: 1
  ammon_w: 2
  fade_in_m: 5
simulator:
  dt_s: 0.001
  newmark_beta: 0.25
  newmark_gamma: 0.5
  newton_tolerance: 0.001
  newton_max_iterations: 50
  run_in_m: 5
  max_tilt_rad: 1.0471975511965976
  speed_control_kp: 0.5
  speed_control_ki_per_s: 2
  speed_control_max_correction_fraction: 0.5
levels_s0: [2.244924096618746, 2.8284271247461903, 3.5635948725613571, 4.4898481932374921, 5.6568542494923806, 7.1271897451227142, 8.9796963864749841, 11.313708498984761, 14.254379490245428, 17.959392772949968, 22.627416997969522, 28.508758980490857, 35.918785545899937, 45.254833995939045, 57.017517960981714, 71.837571091799873, 90.509667991878089, 114.03503592196343, 143.67514218359975, 181.01933598375618, 228.07007184392685, 287.35028436719949, 362.03867196751236, 456.14014368785371, 574.70056873439898, 724.07734393502471, 912.28028737570742, 1149.401137468798, 1448.1546878700494, 1824.5605747514148, 2298.8022749375959, 2896.3093757400989, 3649.1211495028297, 4597.6045498751919, 5792.6187514801977, 7298.2422990056593, 9195.2090997503838, 11585.237502960395, 14596.484598011319, 18390.418199500768, 23170.475005920791, 29192.969196022637]
speeds_mps: [1, 3, 5, 7, 9]
levels:
  - s0: 2.244924096618746
    fit: {intercept_mps2: 0.39393709656469128, slope_mps2_per_mps: 0.022685951155923832, max_abs_residual_mps2: 0.033067990648028824}
    cells:
      - speed_mps: 1
        mean_mps2: 0.44969103836864394
        stddev_mps2: 0
        p90_mps2: 0.44969103836864394
        max_mps2: 0.44969103836864394
        failed_runs: 0
        a_max_per_road_mps2: [0.44969103836864394]
      - speed_mps: 3
        mean_mps2: 0.45595941641148707
        stddev_mps2: 0
        p90_mps2: 0.45595941641148707
        max_mps2: 0.45595941641148707
        failed_runs: 0
        a_max_per_road_mps2: [0.45595941641148707]
      - speed_mps: 5
        mean_mps2: 0.48103209798162849
        stddev_mps2: 0
        p90_mps2: 0.48103209798162849
        max_mps2: 0.48103209798162849
        failed_runs: 0
        a_max_per_road_mps2: [0.48103209798162849]
      - speed_mps: 7
        mean_mps2: 0.51967076400812928
        stddev_mps2: 0
        p90_mps2: 0.51967076400812928
        max_mps2: 0.51967076400812928
        failed_runs: 0
        a_max_per_road_mps2: [0.51967076400812928]
      - speed_mps: 9
        mean_mps2: 0.63117864761603459
        stddev_mps2: 0
        p90_mps2: 0.63117864761603459
        max_mps2: 0.63117864761603459
        failed_runs: 0
        a_max_per_road_mps2: [0.63117864761603459]
  - s0: 2.8284271247461903
    fit: {intercept_mps2: 0.47285794754531929, slope_mps2_per_mps: 0.024221559127435038, max_abs_residual_mps2: 0.047764341987504594}
    cells:
      - speed_mps: 1
        mean_mps2: 0.44931516468524979
        stddev_mps2: 0
        p90_mps2: 0.44931516468524979
        max_mps2: 0.44931516468524979
        failed_runs: 0
        a_max_per_road_mps2: [0.44931516468524979]
      - speed_mps: 3
        mean_mps2: 0.58410499823816109
        stddev_mps2: 0
        p90_mps2: 0.58410499823816109
        max_mps2: 0.58410499823816109
        failed_runs: 0
        a_max_per_road_mps2: [0.58410499823816109]
      - speed_mps: 5
        mean_mps2: 0.64173008516999908
        stddev_mps2: 0
        p90_mps2: 0.64173008516999908
        max_mps2: 0.64173008516999908
        failed_runs: 0
        a_max_per_road_mps2: [0.64173008516999908]
      - speed_mps: 7
        mean_mps2: 0.67768118562403945
        stddev_mps2: 0
        p90_mps2: 0.67768118562403945
        max_mps2: 0.67768118562403945
        failed_runs: 0
        a_max_per_road_mps2: [0.67768118562403945]
      - speed_mps: 9
        mean_mps2: 0.6430876377047301
        stddev_mps2: 0
        p90_mps2: 0.6430876377047301
        max_mps2: 0.6430876377047301
        failed_runs: 0
        a_max_per_road_mps2: [0.6430876377047301]
  - s0: 3.5635948725613571
    fit: {intercept_mps2: 0.53165416973030544, slope_mps2_per_mps: 0.03413004457431449, max_abs_residual_mps2: 0.10941815220133233}
    cells:
      - speed_mps: 1
        mean_mps2: 0.45636606210328767
        stddev_mps2: 0
        p90_mps2: 0.45636606210328767
        max_mps2: 0.45636606210328767
        failed_runs: 0
        a_max_per_road_mps2: [0.45636606210328767]
      - speed_mps: 3
        mean_mps2: 0.74346245565458124
        stddev_mps2: 0
        p90_mps2: 0.74346245565458124
        max_mps2: 0.74346245565458124
        failed_runs: 0
        a_max_per_road_mps2: [0.74346245565458124]
      - speed_mps: 5
        mean_mps2: 0.71091625949126858
        stddev_mps2: 0
        p90_mps2: 0.71091625949126858
        max_mps2: 0.71091625949126858
        failed_runs: 0
        a_max_per_road_mps2: [0.71091625949126858]
      - speed_mps: 7
        mean_mps2: 0.66114632954917463
        stddev_mps2: 0
        p90_mps2: 0.66114632954917463
        max_mps2: 0.66114632954917463
        failed_runs: 0
        a_max_per_road_mps2: [0.66114632954917463]
      - speed_mps: 9
        mean_mps2: 0.77567359383568513
        stddev_mps2: 0
        p90_mps2: 0.77567359383568513
        max_mps2: 0.77567359383568513
        failed_runs: 0
        a_max_per_road_mps2: [0.77567359383568513]
  - s0: 4.4898481932374921
    fit: {intercept_mps2: 0.74046415129403231, slope_mps2_per_mps: 0.014018200656558621, max_abs_residual_mps2: 0.11148067805764478}
    cells:
      - speed_mps: 1
        mean_mps2: 0.64300167389294616
        stddev_mps2: 0
        p90_mps2: 0.64300167389294616
        max_mps2: 0.64300167389294616
        failed_runs: 0
        a_max_per_road_mps2: [0.64300167389294616]
      - speed_mps: 3
        mean_mps2: 0.73796132267249293
        stddev_mps2: 0
        p90_mps2: 0.73796132267249293
        max_mps2: 0.73796132267249293
        failed_runs: 0
        a_max_per_road_mps2: [0.73796132267249293]
      - speed_mps: 5
        mean_mps2: 0.9220358326344702
        stddev_mps2: 0
        p90_mps2: 0.9220358326344702
        max_mps2: 0.9220358326344702
        failed_runs: 0
        a_max_per_road_mps2: [0.9220358326344702]
      - speed_mps: 7
        mean_mps2: 0.81647191991789181
        stddev_mps2: 0
        p90_mps2: 0.81647191991789181
        max_mps2: 0.81647191991789181
        failed_runs: 0
        a_max_per_road_mps2: [0.81647191991789181]
      - speed_mps: 9
        mean_mps2: 0.75514727914541513
        stddev_mps2: 0
        p90_mps2: 0.75514727914541513
        max_mps2: 0.75514727914541513
        failed_runs: 0
        a_max_per_road_mps2: [0.75514727914541513]
  - s0: 5.6568542494923806
    fit: {intercept_mps2: 0.59338775518681131, slope_mps2_per_mps: 0.038883025172605279, max_abs_residual_mps2: 0.056753392082360354}
    cells:
      - speed_mps: 1
        mean_mps2: 0.57551738827705623
        stddev_mps2: 0
        p90_mps2: 0.57551738827705623
        max_mps2: 0.57551738827705623
        failed_runs: 0
        a_max_per_road_mps2: [0.57551738827705623]
      - speed_mps: 3
        mean_mps2: 0.7667902227869875
        stddev_mps2: 0
        p90_mps2: 0.7667902227869875
        max_mps2: 0.7667902227869875
        failed_runs: 0
        a_max_per_road_mps2: [0.7667902227869875]
      - speed_mps: 5
        mean_mps2: 0.73104948896747735
        stddev_mps2: 0
        p90_mps2: 0.73104948896747735
        max_mps2: 0.73104948896747735
        failed_runs: 0
        a_max_per_road_mps2: [0.73104948896747735]
      - speed_mps: 7
        mean_mps2: 0.83868634169315237
        stddev_mps2: 0
        p90_mps2: 0.83868634169315237
        max_mps2: 0.83868634169315237
        failed_runs: 0
        a_max_per_road_mps2: [0.83868634169315237]
      - speed_mps: 9
        mean_mps2: 0.99518047479176808
        stddev_mps2: 0
        p90_mps2: 0.99518047479176808
        max_mps2: 0.99518047479176808
        failed_runs: 0
        a_max_per_road_mps2: [0.99518047479176808]
  - s0: 7.1271897451227142
    fit: {intercept_mps2: 0.77989660591491861, slope_mps2_per_mps: 0.052167396266716945, max_abs_residual_mps2: 0.10869806684666528}
    cells:
      - speed_mps: 1
        mean_mps2: 0.72336593533497029
        stddev_mps2: 0
        p90_mps2: 0.72336593533497029
        max_mps2: 0.72336593533497029
        failed_runs: 0
        a_max_per_road_mps2: [0.72336593533497029]
      - speed_mps: 3
        mean_mps2: 1.0450968615617346
        stddev_mps2: 0
        p90_mps2: 1.0450968615617346
        max_mps2: 1.0450968615617346
        failed_runs: 0
        a_max_per_road_mps2: [1.0450968615617346]
      - speed_mps: 5
        mean_mps2: 0.93326556823849205
        stddev_mps2: 0
        p90_mps2: 0.93326556823849205
        max_mps2: 0.93326556823849205
        failed_runs: 0
        a_max_per_road_mps2: [0.93326556823849205]
      - speed_mps: 7
        mean_mps2: 1.0464191387576729
        stddev_mps2: 0
        p90_mps2: 1.0464191387576729
        max_mps2: 1.0464191387576729
        failed_runs: 0
        a_max_per_road_mps2: [1.0464191387576729]
      - speed_mps: 9
        mean_mps2: 1.1407051054687058
        stddev_mps2: 0
        p90_mps2: 1.1407051054687058
        max_mps2: 1.1407051054687058
        failed_runs: 0
        a_max_per_road_mps2: [1.1407051054687058]
  - s0: 8.9796963864749841
    fit: {intercept_mps2: 0.74911070565028415, slope_mps2_per_mps: 0.0777270553462798, max_abs_residual_mps2: 0.038961397414419841}
    cells:
      - speed_mps: 1
        mean_mps2: 0.78787636358214419
        stddev_mps2: 0
        p90_mps2: 0.78787636358214419
        max_mps2: 0.78787636358214419
        failed_runs: 0
        a_max_per_road_mps2: [0.78787636358214419]
      - speed_mps: 3
        mean_mps2: 1.0075503444208576
        stddev_mps2: 0
        p90_mps2: 1.0075503444208576
        max_mps2: 1.0075503444208576
        failed_runs: 0
        a_max_per_road_mps2: [1.0075503444208576]
      - speed_mps: 5
        mean_mps2: 1.176707379796103
        stddev_mps2: 0
        p90_mps2: 1.176707379796103
        max_mps2: 1.176707379796103
        failed_runs: 0
        a_max_per_road_mps2: [1.176707379796103]
      - speed_mps: 7
        mean_mps2: 1.2966806369203674
        stddev_mps2: 0
        p90_mps2: 1.2966806369203674
        max_mps2: 1.2966806369203674
        failed_runs: 0
        a_max_per_road_mps2: [1.2966806369203674]
      - speed_mps: 9
        mean_mps2: 1.4096928063523826
        stddev_mps2: 0
        p90_mps2: 1.4096928063523826
        max_mps2: 1.4096928063523826
        failed_runs: 0
        a_max_per_road_mps2: [1.4096928063523826]
  - s0: 11.313708498984761
    fit: {intercept_mps2: 0.78240709972206435, slope_mps2_per_mps: 0.11361762758156874, max_abs_residual_mps2: 0.22209108518821929}
    cells:
      - speed_mps: 1
        mean_mps2: 0.67393364211541384
        stddev_mps2: 0
        p90_mps2: 0.67393364211541384
        max_mps2: 0.67393364211541384
        failed_runs: 0
        a_max_per_road_mps2: [0.67393364211541384]
      - speed_mps: 3
        mean_mps2: 1.3453510676549898
        stddev_mps2: 0
        p90_mps2: 1.3453510676549898
        max_mps2: 1.3453510676549898
        failed_runs: 0
        a_max_per_road_mps2: [1.3453510676549898]
      - speed_mps: 5
        mean_mps2: 1.3288071114366724
        stddev_mps2: 0
        p90_mps2: 1.3288071114366724
        max_mps2: 1.3288071114366724
        failed_runs: 0
        a_max_per_road_mps2: [1.3288071114366724]
      - speed_mps: 7
        mean_mps2: 1.5379038525092439
        stddev_mps2: 0
        p90_mps2: 1.5379038525092439
        max_mps2: 1.5379038525092439
        failed_runs: 0
        a_max_per_road_mps2: [1.5379038525092439]
      - speed_mps: 9
        mean_mps2: 1.5828746627679637
        stddev_mps2: 0
        p90_mps2: 1.5828746627679637
        max_mps2: 1.5828746627679637
        failed_runs: 0
        a_max_per_road_mps2: [1.5828746627679637]
  - s0: 14.254379490245428
    fit: {intercept_mps2: 1.1653530411187552, slope_mps2_per_mps: 0.065624553502962327, max_abs_residual_mps2: 0.31647102370549174}
    cells:
      - speed_mps: 1
        mean_mps2: 0.914506570916226
        stddev_mps2: 0
        p90_mps2: 0.914506570916226
        max_mps2: 0.914506570916226
        failed_runs: 0
        a_max_per_road_mps2: [0.914506570916226]
      - speed_mps: 3
        mean_mps2: 1.6786977253331339
        stddev_mps2: 0
        p90_mps2: 1.6786977253331339
        max_mps2: 1.6786977253331339
        failed_runs: 0
        a_max_per_road_mps2: [1.6786977253331339]
      - speed_mps: 5
        mean_mps2: 1.7001558693556367
        stddev_mps2: 0
        p90_mps2: 1.7001558693556367
        max_mps2: 1.7001558693556367
        failed_runs: 0
        a_max_per_road_mps2: [1.7001558693556367]
      - speed_mps: 7
        mean_mps2: 1.409214431750258
        stddev_mps2: 0
        p90_mps2: 1.409214431750258
        max_mps2: 1.409214431750258
        failed_runs: 0
        a_max_per_road_mps2: [1.409214431750258]
      - speed_mps: 9
        mean_mps2: 1.4395029989399246
        stddev_mps2: 0
        p90_mps2: 1.4395029989399246
        max_mps2: 1.4395029989399246
        failed_runs: 0
        a_max_per_road_mps2: [1.4395029989399246]
  - s0: 17.959392772949968
    fit: {intercept_mps2: 1.0133353108401142, slope_mps2_per_mps: 0.11198789999338775, max_abs_residual_mps2: 0.16329559861835463}
    cells:
      - speed_mps: 1
        mean_mps2: 0.96202761221514732
        stddev_mps2: 0
        p90_mps2: 0.96202761221514732
        max_mps2: 0.96202761221514732
        failed_runs: 0
        a_max_per_road_mps2: [0.96202761221514732]
      - speed_mps: 3
        mean_mps2: 1.512594609438632
        stddev_mps2: 0
        p90_mps2: 1.512594609438632
        max_mps2: 1.512594609438632
        failed_runs: 0
        a_max_per_road_mps2: [1.512594609438632]
      - speed_mps: 5
        mean_mps2: 1.5652345619985579
        stddev_mps2: 0
        p90_mps2: 1.5652345619985579
        max_mps2: 1.5652345619985579
        failed_runs: 0
        a_max_per_road_mps2: [1.5652345619985579]
      - speed_mps: 7
        mean_mps2: 1.6950426867712711
        stddev_mps2: 0
        p90_mps2: 1.6950426867712711
        max_mps2: 1.6950426867712711
        failed_runs: 0
        a_max_per_road_mps2: [1.6950426867712711]
      - speed_mps: 9
        mean_mps2: 1.8579308121622493
        stddev_mps2: 0
        p90_mps2: 1.8579308121622493
        max_mps2: 1.8579308121622493
        failed_runs: 0
        a_max_per_road_mps2: [1.8579308121622493]
  - s0: 22.627416997969522
    fit: {intercept_mps2: 1.2182712810228618, slope_mps2_per_mps: 0.098988202650185125, max_abs_residual_mps2: 0.23014965012060074}
    cells:
      - speed_mps: 1
        mean_mps2: 1.0871098335524463
        stddev_mps2: 0
        p90_mps2: 1.0871098335524463
        max_mps2: 1.0871098335524463
        failed_runs: 0
        a_max_per_road_mps2: [1.0871098335524463]
      - speed_mps: 3
        mean_mps2: 1.7453855390940178
        stddev_mps2: 0
        p90_mps2: 1.7453855390940178
        max_mps2: 1.7453855390940178
        failed_runs: 0
        a_max_per_road_mps2: [1.7453855390940178]
      - speed_mps: 5
        mean_mps2: 1.6016669100869294
        stddev_mps2: 0
        p90_mps2: 1.6016669100869294
        max_mps2: 1.6016669100869294
        failed_runs: 0
        a_max_per_road_mps2: [1.6016669100869294]
      - speed_mps: 7
        mean_mps2: 1.8680132027923064
        stddev_mps2: 0
        p90_mps2: 1.8680132027923064
        max_mps2: 1.8680132027923064
        failed_runs: 0
        a_max_per_road_mps2: [1.8680132027923064]
      - speed_mps: 9
        mean_mps2: 1.8790154547539273
        stddev_mps2: 0
        p90_mps2: 1.8790154547539273
        max_mps2: 1.8790154547539273
        failed_runs: 0
        a_max_per_road_mps2: [1.8790154547539273]
  - s0: 28.508758980490857
    fit: {intercept_mps2: 1.4376246943204087, slope_mps2_per_mps: 0.049996568840997235, max_abs_residual_mps2: 0.10140325578786291}
    cells:
      - speed_mps: 1
        mean_mps2: 1.3862180073735431
        stddev_mps2: 0
        p90_mps2: 1.3862180073735431
        max_mps2: 1.3862180073735431
        failed_runs: 0
        a_max_per_road_mps2: [1.3862180073735431]
      - speed_mps: 3
        mean_mps2: 1.6280156051833816
        stddev_mps2: 0
        p90_mps2: 1.6280156051833816
        max_mps2: 1.6280156051833816
        failed_runs: 0
        a_max_per_road_mps2: [1.6280156051833816]
      - speed_mps: 5
        mean_mps2: 1.7890107943132576
        stddev_mps2: 0
        p90_mps2: 1.7890107943132576
        max_mps2: 1.7890107943132576
        failed_runs: 0
        a_max_per_road_mps2: [1.7890107943132576]
      - speed_mps: 7
        mean_mps2: 1.8087279973289092
        stddev_mps2: 0
        p90_mps2: 1.8087279973289092
        max_mps2: 1.8087279973289092
        failed_runs: 0
        a_max_per_road_mps2: [1.8087279973289092]
      - speed_mps: 9
        mean_mps2: 1.7861905581015209
        stddev_mps2: 0
        p90_mps2: 1.7861905581015209
        max_mps2: 1.7861905581015209
        failed_runs: 0
        a_max_per_road_mps2: [1.7861905581015209]
  - s0: 35.918785545899937
    fit: {intercept_mps2: 1.5303002531367245, slope_mps2_per_mps: 0.10787373403162141, max_abs_residual_mps2: 0.26681834217613554}
    cells:
      - speed_mps: 1
        mean_mps2: 1.3713556449922104
        stddev_mps2: 0
        p90_mps2: 1.3713556449922104
        max_mps2: 1.3713556449922104
        failed_runs: 0
        a_max_per_road_mps2: [1.3713556449922104]
      - speed_mps: 3
        mean_mps2: 2.1207397974077242
        stddev_mps2: 0
        p90_mps2: 2.1207397974077242
        max_mps2: 2.1207397974077242
        failed_runs: 0
        a_max_per_road_mps2: [2.1207397974077242]
      - speed_mps: 5
        mean_mps2: 2.0853079207747585
        stddev_mps2: 0
        p90_mps2: 2.0853079207747585
        max_mps2: 2.0853079207747585
        failed_runs: 0
        a_max_per_road_mps2: [2.0853079207747585]
      - speed_mps: 7
        mean_mps2: 2.0185980491819389
        stddev_mps2: 0
        p90_mps2: 2.0185980491819389
        max_mps2: 2.0185980491819389
        failed_runs: 0
        a_max_per_road_mps2: [2.0185980491819389]
      - speed_mps: 9
        mean_mps2: 2.2743727264705007
        stddev_mps2: 0
        p90_mps2: 2.2743727264705007
        max_mps2: 2.2743727264705007
        failed_runs: 0
        a_max_per_road_mps2: [2.2743727264705007]
  - s0: 45.254833995939045
    fit: {intercept_mps2: 1.7832171238172512, slope_mps2_per_mps: 0.12707734198075124, max_abs_residual_mps2: 0.30477666304083795}
    cells:
      - speed_mps: 1
        mean_mps2: 1.6055178027571646
        stddev_mps2: 0
        p90_mps2: 1.6055178027571646
        max_mps2: 1.6055178027571646
        failed_runs: 0
        a_max_per_road_mps2: [1.6055178027571646]
      - speed_mps: 3
        mean_mps2: 2.4692258128003428
        stddev_mps2: 0
        p90_mps2: 2.4692258128003428
        max_mps2: 2.4692258128003428
        failed_runs: 0
        a_max_per_road_mps2: [2.4692258128003428]
      - speed_mps: 5
        mean_mps2: 2.4658404241065508
        stddev_mps2: 0
        p90_mps2: 2.4658404241065508
        max_mps2: 2.4658404241065508
        failed_runs: 0
        a_max_per_road_mps2: [2.4658404241065508]
      - speed_mps: 7
        mean_mps2: 2.367981854641672
        stddev_mps2: 0
        p90_mps2: 2.367981854641672
        max_mps2: 2.367981854641672
        failed_runs: 0
        a_max_per_road_mps2: [2.367981854641672]
      - speed_mps: 9
        mean_mps2: 2.8374166675719259
        stddev_mps2: 0
        p90_mps2: 2.8374166675719259
        max_mps2: 2.8374166675719259
        failed_runs: 0
        a_max_per_road_mps2: [2.8374166675719259]
  - s0: 57.017517960981714
    fit: {intercept_mps2: 1.8495611823635909, slope_mps2_per_mps: 0.10960073045674484, max_abs_residual_mps2: 0.36771173939317064}
    cells:
      - speed_mps: 1
        mean_mps2: 1.5914501734271651
        stddev_mps2: 0
        p90_mps2: 1.5914501734271651
        max_mps2: 1.5914501734271651
        failed_runs: 0
        a_max_per_road_mps2: [1.5914501734271651]
      - speed_mps: 3
        mean_mps2: 2.5460751131269959
        stddev_mps2: 0
        p90_mps2: 2.5460751131269959
        max_mps2: 2.5460751131269959
        failed_runs: 0
        a_max_per_road_mps2: [2.5460751131269959]
      - speed_mps: 5
        mean_mps2: 2.3241091641100553
        stddev_mps2: 0
        p90_mps2: 2.3241091641100553
        max_mps2: 2.3241091641100553
        failed_runs: 0
        a_max_per_road_mps2: [2.3241091641100553]
      - speed_mps: 7
        mean_mps2: 2.4321225334003516
        stddev_mps2: 0
        p90_mps2: 2.4321225334003516
        max_mps2: 2.4321225334003516
        failed_runs: 0
        a_max_per_road_mps2: [2.4321225334003516]
      - speed_mps: 9
        mean_mps2: 2.4682560170811239
        stddev_mps2: 0
        p90_mps2: 2.4682560170811239
        max_mps2: 2.4682560170811239
        failed_runs: 0
        a_max_per_road_mps2: [2.4682560170811239]
  - s0: 71.837571091799873
    fit: {intercept_mps2: 1.9271680184797311, slope_mps2_per_mps: 0.17922693569248968, max_abs_residual_mps2: 0.36229561919454045}
    cells:
      - speed_mps: 1
        mean_mps2: 1.7440993349776803
        stddev_mps2: 0
        p90_mps2: 1.7440993349776803
        max_mps2: 1.7440993349776803
        failed_runs: 0
        a_max_per_road_mps2: [1.7440993349776803]
      - speed_mps: 3
        mean_mps2: 2.7202055312481077
        stddev_mps2: 0
        p90_mps2: 2.7202055312481077
        max_mps2: 2.7202055312481077
        failed_runs: 0
        a_max_per_road_mps2: [2.7202055312481077]
      - speed_mps: 5
        mean_mps2: 3.1855983161367196
        stddev_mps2: 0
        p90_mps2: 3.1855983161367196
        max_mps2: 3.1855983161367196
        failed_runs: 0
        a_max_per_road_mps2: [3.1855983161367196]
      - speed_mps: 7
        mean_mps2: 3.0177266189889873
        stddev_mps2: 0
        p90_mps2: 3.0177266189889873
        max_mps2: 3.0177266189889873
        failed_runs: 0
        a_max_per_road_mps2: [3.0177266189889873]
      - speed_mps: 9
        mean_mps2: 3.1779148205175978
        stddev_mps2: 0
        p90_mps2: 3.1779148205175978
        max_mps2: 3.1779148205175978
        failed_runs: 0
        a_max_per_road_mps2: [3.1779148205175978]
  - s0: 90.509667991878089
    fit: {intercept_mps2: 2.454399617908269, slope_mps2_per_mps: 0.11444312481162652, max_abs_residual_mps2: 0.62251379396297224}
    cells:
      - speed_mps: 1
        mean_mps2: 1.9463289487569233
        stddev_mps2: 0
        p90_mps2: 1.9463289487569233
        max_mps2: 1.9463289487569233
        failed_runs: 0
        a_max_per_road_mps2: [1.9463289487569233]
      - speed_mps: 3
        mean_mps2: 3.4202427863061207
        stddev_mps2: 0
        p90_mps2: 3.4202427863061207
        max_mps2: 3.4202427863061207
        failed_runs: 0
        a_max_per_road_mps2: [3.4202427863061207]
      - speed_mps: 5
        mean_mps2: 3.244925172319066
        stddev_mps2: 0
        p90_mps2: 3.244925172319066
        max_mps2: 3.244925172319066
        failed_runs: 0
        a_max_per_road_mps2: [3.244925172319066]
      - speed_mps: 7
        mean_mps2: 2.8895830536667244
        stddev_mps2: 0
        p90_mps2: 2.8895830536667244
        max_mps2: 2.8895830536667244
        failed_runs: 0
        a_max_per_road_mps2: [2.8895830536667244]
      - speed_mps: 9
        mean_mps2: 2.8618739472499355
        stddev_mps2: 0
        p90_mps2: 2.8618739472499355
        max_mps2: 2.8618739472499355
        failed_runs: 0
        a_max_per_road_mps2: [2.8618739472499355]
  - s0: 114.03503592196343
    fit: {intercept_mps2: 2.5482887582215596, slope_mps2_per_mps: 0.29942653589634172, max_abs_residual_mps2: 0.33365428342249115}
    cells:
      - speed_mps: 1
        mean_mps2: 2.5140610106954107
        stddev_mps2: 0
        p90_mps2: 2.5140610106954107
        max_mps2: 2.5140610106954107
        failed_runs: 0
        a_max_per_road_mps2: [2.5140610106954107]
      - speed_mps: 3
        mean_mps2: 3.6895054462809633
        stddev_mps2: 0
        p90_mps2: 3.6895054462809633
        max_mps2: 3.6895054462809633
        failed_runs: 0
        a_max_per_road_mps2: [3.6895054462809633]
      - speed_mps: 5
        mean_mps2: 4.3790757211257594
        stddev_mps2: 0
        p90_mps2: 4.3790757211257594
        max_mps2: 4.3790757211257594
        failed_runs: 0
        a_max_per_road_mps2: [4.3790757211257594]
      - speed_mps: 7
        mean_mps2: 4.4922014799377834
        stddev_mps2: 0
        p90_mps2: 4.4922014799377834
        max_mps2: 4.4922014799377834
        failed_runs: 0
        a_max_per_road_mps2: [4.4922014799377834]
      - speed_mps: 9
        mean_mps2: 4.9094732978661444
        stddev_mps2: 0
        p90_mps2: 4.9094732978661444
        max_mps2: 4.9094732978661444
        failed_runs: 0
        a_max_per_road_mps2: [4.9094732978661444]
  - s0: 143.67514218359975
    fit: {intercept_mps2: 3.1657638771485743, slope_mps2_per_mps: 0.17609793127418683, max_abs_residual_mps2: 0.6804964881170894}
    cells:
      - speed_mps: 1
        mean_mps2: 2.6613653203056717
        stddev_mps2: 0
        p90_mps2: 2.6613653203056717
        max_mps2: 2.6613653203056717
        failed_runs: 0
        a_max_per_road_mps2: [2.6613653203056717]
      - speed_mps: 3
        mean_mps2: 4.3745541590882242
        stddev_mps2: 0
        p90_mps2: 4.3745541590882242
        max_mps2: 4.3745541590882242
        failed_runs: 0
        a_max_per_road_mps2: [4.3745541590882242]
      - speed_mps: 5
        mean_mps2: 3.9332967425326126
        stddev_mps2: 0
        p90_mps2: 3.9332967425326126
        max_mps2: 3.9332967425326126
        failed_runs: 0
        a_max_per_road_mps2: [3.9332967425326126]
      - speed_mps: 7
        mean_mps2: 3.9757546718575867
        stddev_mps2: 0
        p90_mps2: 3.9757546718575867
        max_mps2: 3.9757546718575867
        failed_runs: 0
        a_max_per_road_mps2: [3.9757546718575867]
      - speed_mps: 9
        mean_mps2: 4.0701487704991663
        stddev_mps2: 0
        p90_mps2: 4.0701487704991663
        max_mps2: 4.0701487704991663
        failed_runs: 0
        a_max_per_road_mps2: [4.0701487704991663]
  - s0: 181.01933598375618
    fit: {intercept_mps2: 3.213625664129856, slope_mps2_per_mps: 0.40230810130461081, max_abs_residual_mps2: 0.7999540958003839}
    cells:
      - speed_mps: 1
        mean_mps2: 2.8159796696340829
        stddev_mps2: 0
        p90_mps2: 2.8159796696340829
        max_mps2: 2.8159796696340829
        failed_runs: 0
        a_max_per_road_mps2: [2.8159796696340829]
      - speed_mps: 3
        mean_mps2: 5.2205040638440723
        stddev_mps2: 0
        p90_mps2: 5.2205040638440723
        max_mps2: 5.2205040638440723
        failed_runs: 0
        a_max_per_road_mps2: [5.2205040638440723]
      - speed_mps: 5
        mean_mps2: 5.4259752587567309
        stddev_mps2: 0
        p90_mps2: 5.4259752587567309
        max_mps2: 5.4259752587567309
        failed_runs: 0
        a_max_per_road_mps2: [5.4259752587567309]
      - speed_mps: 7
        mean_mps2: 5.5037977254314097
        stddev_mps2: 0
        p90_mps2: 5.5037977254314097
        max_mps2: 5.5037977254314097
        failed_runs: 0
        a_max_per_road_mps2: [5.5037977254314097]
      - speed_mps: 9
        mean_mps2: 6.0344444800709693
        stddev_mps2: 0
        p90_mps2: 6.0344444800709693
        max_mps2: 6.0344444800709693
        failed_runs: 0
        a_max_per_road_mps2: [6.0344444800709693]
  - s0: 228.07007184392685
    fit: {intercept_mps2: 3.4401265028136807, slope_mps2_per_mps: 0.2988043068550626, max_abs_residual_mps2: 0.57433387331658059}
    cells:
      - speed_mps: 1
        mean_mps2: 3.1645969363521629
        stddev_mps2: 0
        p90_mps2: 3.1645969363521629
        max_mps2: 3.1645969363521629
        failed_runs: 0
        a_max_per_road_mps2: [3.1645969363521629]
      - speed_mps: 3
        mean_mps2: 4.9108732966954491
        stddev_mps2: 0
        p90_mps2: 4.9108732966954491
        max_mps2: 4.9108732966954491
        failed_runs: 0
        a_max_per_road_mps2: [4.9108732966954491]
      - speed_mps: 5
        mean_mps2: 5.4293119571734962
        stddev_mps2: 0
        p90_mps2: 5.4293119571734962
        max_mps2: 5.4293119571734962
        failed_runs: 0
        a_max_per_road_mps2: [5.4293119571734962]
      - speed_mps: 7
        mean_mps2: 5.0420493984558128
        stddev_mps2: 0
        p90_mps2: 5.0420493984558128
        max_mps2: 5.0420493984558128
        failed_runs: 0
        a_max_per_road_mps2: [5.0420493984558128]
      - speed_mps: 9
        mean_mps2: 5.5550313911926636
        stddev_mps2: 0
        p90_mps2: 5.5550313911926636
        max_mps2: 5.5550313911926636
        failed_runs: 0
        a_max_per_road_mps2: [5.5550313911926636]
  - s0: 287.35028436719949
    fit: {intercept_mps2: 3.184557214347298, slope_mps2_per_mps: 0.31870634687454408, max_abs_residual_mps2: 0.56387742050812029}
    cells:
      - speed_mps: 1
        mean_mps2: 2.9393861407137218
        stddev_mps2: 0
        p90_mps2: 2.9393861407137218
        max_mps2: 2.9393861407137218
        failed_runs: 0
        a_max_per_road_mps2: [2.9393861407137218]
      - speed_mps: 3
        mean_mps2: 4.685560986888933
        stddev_mps2: 0
        p90_mps2: 4.685560986888933
        max_mps2: 4.685560986888933
        failed_runs: 0
        a_max_per_road_mps2: [4.685560986888933]
      - speed_mps: 5
        mean_mps2: 5.3419663692281381
        stddev_mps2: 0
        p90_mps2: 5.3419663692281381
        max_mps2: 5.3419663692281381
        failed_runs: 0
        a_max_per_road_mps2: [5.3419663692281381]
      - speed_mps: 7
        mean_mps2: 4.9169495962858596
        stddev_mps2: 0
        p90_mps2: 4.9169495962858596
        max_mps2: 4.9169495962858596
        failed_runs: 0
        a_max_per_road_mps2: [4.9169495962858596]
      - speed_mps: 9
        mean_mps2: 5.4890369157100745
        stddev_mps2: 0
        p90_mps2: 5.4890369157100745
        max_mps2: 5.4890369157100745
        failed_runs: 0
        a_max_per_road_mps2: [5.4890369157100745]
  - s0: 362.03867196751236
    fit: {intercept_mps2: 4.0119747998868593, slope_mps2_per_mps: 0.46671944871753135, max_abs_residual_mps2: 0.76643921579521235}
    cells:
      - speed_mps: 1
        mean_mps2: 3.7122550328091783
        stddev_mps2: 0
        p90_mps2: 3.7122550328091783
        max_mps2: 3.7122550328091783
        failed_runs: 0
        a_max_per_road_mps2: [3.7122550328091783]
      - speed_mps: 3
        mean_mps2: 5.6821263065222629
        stddev_mps2: 0
        p90_mps2: 5.6821263065222629
        max_mps2: 5.6821263065222629
        failed_runs: 0
        a_max_per_road_mps2: [5.6821263065222629]
      - speed_mps: 5
        mean_mps2: 7.1120112592697282
        stddev_mps2: 0
        p90_mps2: 7.1120112592697282
        max_mps2: 7.1120112592697282
        failed_runs: 0
        a_max_per_road_mps2: [7.1120112592697282]
      - speed_mps: 7
        mean_mps2: 7.6331596109745021
        stddev_mps2: 0
        p90_mps2: 7.6331596109745021
        max_mps2: 7.6331596109745021
        failed_runs: 0
        a_max_per_road_mps2: [7.6331596109745021]
      - speed_mps: 9
        mean_mps2: 7.4460106225494291
        stddev_mps2: 0
        p90_mps2: 7.4460106225494291
        max_mps2: 7.4460106225494291
        failed_runs: 0
        a_max_per_road_mps2: [7.4460106225494291]
  - s0: 456.14014368785371
    fit: {intercept_mps2: 4.4425725552411794, slope_mps2_per_mps: 0.66311924924019761, max_abs_residual_mps2: 1.3193855916796853}
    cells:
      - speed_mps: 1
        mean_mps2: 3.7863062128016929
        stddev_mps2: 0
        p90_mps2: 3.7863062128016929
        max_mps2: 3.7863062128016929
        failed_runs: 0
        a_max_per_road_mps2: [3.7863062128016929]
      - speed_mps: 3
        mean_mps2: 7.3000088530187481
        stddev_mps2: 0
        p90_mps2: 7.3000088530187481
        max_mps2: 7.3000088530187481
        failed_runs: 0
        a_max_per_road_mps2: [7.3000088530187481]
      - speed_mps: 5
        mean_mps2: 9.0775543931218525
        stddev_mps2: 0
        p90_mps2: 9.0775543931218525
        max_mps2: 9.0775543931218525
        failed_runs: 0
        a_max_per_road_mps2: [9.0775543931218525]
      - speed_mps: 7
        mean_mps2: 9.4288643966937968
        stddev_mps2: 0
        p90_mps2: 9.4288643966937968
        max_mps2: 9.4288643966937968
        failed_runs: 0
        a_max_per_road_mps2: [9.4288643966937968]
      - speed_mps: 9
        mean_mps2: 9.0912602067232733
        stddev_mps2: 0
        p90_mps2: 9.0912602067232733
        max_mps2: 9.0912602067232733
        failed_runs: 0
        a_max_per_road_mps2: [9.0912602067232733]
  - s0: 574.70056873439898
    fit: {intercept_mps2: 5.964258233239665, slope_mps2_per_mps: 0.42200784225107163, max_abs_residual_mps2: 0.9969292429850356}
    cells:
      - speed_mps: 1
        mean_mps2: 5.3893368325057009
        stddev_mps2: 0
        p90_mps2: 5.3893368325057009
        max_mps2: 5.3893368325057009
        failed_runs: 0
        a_max_per_road_mps2: [5.3893368325057009]
      - speed_mps: 3
        mean_mps2: 8.2272110029779153
        stddev_mps2: 0
        p90_mps2: 8.2272110029779153
        max_mps2: 8.2272110029779153
        failed_runs: 0
        a_max_per_road_mps2: [8.2272110029779153]
      - speed_mps: 5
        mean_mps2: 7.6023562826304536
        stddev_mps2: 0
        p90_mps2: 7.6023562826304536
        max_mps2: 7.6023562826304536
        failed_runs: 0
        a_max_per_road_mps2: [7.6023562826304536]
      - speed_mps: 7
        mean_mps2: 7.9213838860121308
        stddev_mps2: 0
        p90_mps2: 7.9213838860121308
        max_mps2: 7.9213838860121308
        failed_runs: 0
        a_max_per_road_mps2: [7.9213838860121308]
      - speed_mps: 9
        mean_mps2: 9.9142487567857778
        stddev_mps2: 0
        p90_mps2: 9.9142487567857778
        max_mps2: 9.9142487567857778
        failed_runs: 0
        a_max_per_road_mps2: [9.9142487567857778]
  - s0: 724.07734393502471
    fit: {intercept_mps2: 5.6267613047315752, slope_mps2_per_mps: 0.43542853508567148, max_abs_residual_mps2: 1.1530933052559114}
    cells:
      - speed_mps: 1
        mean_mps2: 4.9090965345613355
        stddev_mps2: 0
        p90_mps2: 4.9090965345613355
        max_mps2: 4.9090965345613355
        failed_runs: 0
        a_max_per_road_mps2: [4.9090965345613355]
      - speed_mps: 3
        mean_mps2: 8.0516254509924234
        stddev_mps2: 0
        p90_mps2: 8.0516254509924234
        max_mps2: 8.0516254509924234
        failed_runs: 0
        a_max_per_road_mps2: [8.0516254509924234]
      - speed_mps: 5
        mean_mps2: 8.9569972854158433
        stddev_mps2: 0
        p90_mps2: 8.9569972854158433
        max_mps2: 8.9569972854158433
        failed_runs: 0
        a_max_per_road_mps2: [8.9569972854158433]
      - speed_mps: 7
        mean_mps2: 8.7162070467688899
        stddev_mps2: 0
        p90_mps2: 8.7162070467688899
        max_mps2: 8.7162070467688899
        failed_runs: 0
        a_max_per_road_mps2: [8.7162070467688899]
      - speed_mps: 9
        mean_mps2: 8.3925248152467073
        stddev_mps2: 0
        p90_mps2: 8.3925248152467073
        max_mps2: 8.3925248152467073
        failed_runs: 0
        a_max_per_road_mps2: [8.3925248152467073]
  - s0: 912.28028737570742
    fit: {intercept_mps2: 6.4827103607593113, slope_mps2_per_mps: 0.6382208284458436, max_abs_residual_mps2: 2.2751558333718327}
    cells:
      - speed_mps: 1
        mean_mps2: 4.8457753558333225
        stddev_mps2: 0
        p90_mps2: 4.8457753558333225
        max_mps2: 4.8457753558333225
        failed_runs: 0
        a_max_per_road_mps2: [4.8457753558333225]
      - speed_mps: 3
        mean_mps2: 8.384671131768668
        stddev_mps2: 0
        p90_mps2: 8.384671131768668
        max_mps2: 8.384671131768668
        failed_runs: 0
        a_max_per_road_mps2: [8.384671131768668]
      - speed_mps: 5
        mean_mps2: 10.606644198379191
        stddev_mps2: 0
        p90_mps2: 10.606644198379191
        max_mps2: 10.606644198379191
        failed_runs: 0
        a_max_per_road_mps2: [10.606644198379191]
      - speed_mps: 7
        mean_mps2: 13.225411993252047
        stddev_mps2: 0
        p90_mps2: 13.225411993252047
        max_mps2: 13.225411993252047
        failed_runs: 0
        a_max_per_road_mps2: [13.225411993252047]
      - speed_mps: 9
        mean_mps2: 9.9515419834000713
        stddev_mps2: 0
        p90_mps2: 9.9515419834000713
        max_mps2: 9.9515419834000713
        failed_runs: 0
        a_max_per_road_mps2: [9.9515419834000713]
  - s0: 1149.401137468798
    fit: {intercept_mps2: 5.7904599878545007, slope_mps2_per_mps: 0.69850766432106925, max_abs_residual_mps2: 1.4317576908433027}
    cells:
      - speed_mps: 1
        mean_mps2: 5.0572099613322674
        stddev_mps2: 0
        p90_mps2: 5.0572099613322674
        max_mps2: 5.0572099613322674
        failed_runs: 0
        a_max_per_road_mps2: [5.0572099613322674]
      - speed_mps: 3
        mean_mps2: 8.9853541979378111
        stddev_mps2: 0
        p90_mps2: 8.9853541979378111
        max_mps2: 8.9853541979378111
        failed_runs: 0
        a_max_per_road_mps2: [8.9853541979378111]
      - speed_mps: 5
        mean_mps2: 10.714756000303149
        stddev_mps2: 0
        p90_mps2: 10.714756000303149
        max_mps2: 10.714756000303149
        failed_runs: 0
        a_max_per_road_mps2: [10.714756000303149]
      - speed_mps: 7
        mean_mps2: 10.577947924900606
        stddev_mps2: 0
        p90_mps2: 10.577947924900606
        max_mps2: 10.577947924900606
        failed_runs: 0
        a_max_per_road_mps2: [10.577947924900606]
      - speed_mps: 9
        mean_mps2: 10.645271275900821
        stddev_mps2: 0
        p90_mps2: 10.645271275900821
        max_mps2: 10.645271275900821
        failed_runs: 0
        a_max_per_road_mps2: [10.645271275900821]
  - s0: 1448.1546878700494
    fit: {intercept_mps2: 5.38224678013116, slope_mps2_per_mps: 1.0044896751064878, max_abs_residual_mps2: 0.6634799022064517}
    cells:
      - speed_mps: 1
        mean_mps2: 5.7232565530311961
        stddev_mps2: 0
        p90_mps2: 5.7232565530311961
        max_mps2: 5.7232565530311961
        failed_runs: 0
        a_max_per_road_mps2: [5.7232565530311961]
      - speed_mps: 3
        mean_mps2: 9.059195707657075
        stddev_mps2: 0
        p90_mps2: 9.059195707657075
        max_mps2: 9.059195707657075
        failed_runs: 0
        a_max_per_road_mps2: [9.059195707657075]
      - speed_mps: 5
        mean_mps2: 9.7412152534571472
        stddev_mps2: 0
        p90_mps2: 9.7412152534571472
        max_mps2: 9.7412152534571472
        failed_runs: 0
        a_max_per_road_mps2: [9.7412152534571472]
      - speed_mps: 7
        mean_mps2: 11.956274101118259
        stddev_mps2: 0
        p90_mps2: 11.956274101118259
        max_mps2: 11.956274101118259
        failed_runs: 0
        a_max_per_road_mps2: [11.956274101118259]
      - speed_mps: 9
        mean_mps2: 14.357813994645394
        stddev_mps2: 0
        p90_mps2: 14.357813994645394
        max_mps2: 14.357813994645394
        failed_runs: 0
        a_max_per_road_mps2: [14.357813994645394]
  - s0: 1824.5605747514148
    fit: {intercept_mps2: 6.8334721325345571, slope_mps2_per_mps: 0.72023821757228168, max_abs_residual_mps2: 1.5359174884923958}
    cells:
      - speed_mps: 1
        mean_mps2: 6.0177928616144438
        stddev_mps2: 0
        p90_mps2: 6.0177928616144438
        max_mps2: 6.0177928616144438
        failed_runs: 0
        a_max_per_road_mps2: [6.0177928616144438]
      - speed_mps: 3
        mean_mps2: 9.8727764698100113
        stddev_mps2: 0
        p90_mps2: 9.8727764698100113
        max_mps2: 9.8727764698100113
        failed_runs: 0
        a_max_per_road_mps2: [9.8727764698100113]
      - speed_mps: 5
        mean_mps2: 11.970580708888361
        stddev_mps2: 0
        p90_mps2: 11.970580708888361
        max_mps2: 11.970580708888361
        failed_runs: 0
        a_max_per_road_mps2: [11.970580708888361]
      - speed_mps: 7
        mean_mps2: 11.721619883888582
        stddev_mps2: 0
        p90_mps2: 11.721619883888582
        max_mps2: 11.721619883888582
        failed_runs: 0
        a_max_per_road_mps2: [11.721619883888582]
      - speed_mps: 9
        mean_mps2: 11.779698602192697
        stddev_mps2: 0
        p90_mps2: 11.779698602192697
        max_mps2: 11.779698602192697
        failed_runs: 0
        a_max_per_road_mps2: [11.779698602192697]
  - s0: 2298.8022749375959
    fit: {intercept_mps2: 6.1046169090504279, slope_mps2_per_mps: 1.3224328679167761, max_abs_residual_mps2: 1.5494439979990711}
    cells:
      - speed_mps: 1
        mean_mps2: 5.8776057789681335
        stddev_mps2: 0
        p90_mps2: 5.8776057789681335
        max_mps2: 5.8776057789681335
        failed_runs: 0
        a_max_per_road_mps2: [5.8776057789681335]
      - speed_mps: 3
        mean_mps2: 11.621359510799827
        stddev_mps2: 0
        p90_mps2: 11.621359510799827
        max_mps2: 11.621359510799827
        failed_runs: 0
        a_max_per_road_mps2: [11.621359510799827]
      - speed_mps: 5
        mean_mps2: 13.146699634451874
        stddev_mps2: 0
        p90_mps2: 13.146699634451874
        max_mps2: 13.146699634451874
        failed_runs: 0
        a_max_per_road_mps2: [13.146699634451874]
      - speed_mps: 7
        mean_mps2: 15.429414598305623
        stddev_mps2: 0
        p90_mps2: 15.429414598305623
        max_mps2: 15.429414598305623
        failed_runs: 0
        a_max_per_road_mps2: [15.429414598305623]
      - speed_mps: 9
        mean_mps2: 16.457068722302342
        stddev_mps2: 0
        p90_mps2: 16.457068722302342
        max_mps2: 16.457068722302342
        failed_runs: 0
        a_max_per_road_mps2: [16.457068722302342]
  - s0: 2896.3093757400989
    fit: {intercept_mps2: 7.3554432900757094, slope_mps2_per_mps: 1.2641559506367459, max_abs_residual_mps2: 2.0814753025264734}
    cells:
      - speed_mps: 1
        mean_mps2: 6.5381239381859819
        stddev_mps2: 0
        p90_mps2: 6.5381239381859819
        max_mps2: 6.5381239381859819
        failed_runs: 0
        a_max_per_road_mps2: [6.5381239381859819]
      - speed_mps: 3
        mean_mps2: 13.22938644451242
        stddev_mps2: 0
        p90_mps2: 13.22938644451242
        max_mps2: 13.22938644451242
        failed_runs: 0
        a_max_per_road_mps2: [13.22938644451242]
      - speed_mps: 5
        mean_mps2: 14.972066696042074
        stddev_mps2: 0
        p90_mps2: 14.972066696042074
        max_mps2: 14.972066696042074
        failed_runs: 0
        a_max_per_road_mps2: [14.972066696042074]
      - speed_mps: 7
        mean_mps2: 17.410630044614379
        stddev_mps2: 0
        p90_mps2: 17.410630044614379
        max_mps2: 17.410630044614379
        failed_runs: 0
        a_max_per_road_mps2: [17.410630044614379]
      - speed_mps: 9
        mean_mps2: 16.65137154327995
        stddev_mps2: 0
        p90_mps2: 16.65137154327995
        max_mps2: 16.65137154327995
        failed_runs: 0
        a_max_per_road_mps2: [16.65137154327995]
  - s0: 3649.1211495028297
    fit: {intercept_mps2: 8.4375924955118116, slope_mps2_per_mps: 1.3284880159276282, max_abs_residual_mps2: 1.4318329594572532}
    cells:
      - speed_mps: 1
        mean_mps2: 8.3342475519821875
        stddev_mps2: 0
        p90_mps2: 8.3342475519821875
        max_mps2: 8.3342475519821875
        failed_runs: 0
        a_max_per_road_mps2: [8.3342475519821875]
      - speed_mps: 3
        mean_mps2: 12.528138013850091
        stddev_mps2: 0
        p90_mps2: 12.528138013850091
        max_mps2: 12.528138013850091
        failed_runs: 0
        a_max_per_road_mps2: [12.528138013850091]
      - speed_mps: 5
        mean_mps2: 15.099298844621103
        stddev_mps2: 0
        p90_mps2: 15.099298844621103
        max_mps2: 15.099298844621103
        failed_runs: 0
        a_max_per_road_mps2: [15.099298844621103]
      - speed_mps: 7
        mean_mps2: 19.168841566462461
        stddev_mps2: 0
        p90_mps2: 19.168841566462461
        max_mps2: 19.168841566462461
        failed_runs: 0
        a_max_per_road_mps2: [19.168841566462461]
      - speed_mps: 9
        mean_mps2: 18.962151679403213
        stddev_mps2: 0
        p90_mps2: 18.962151679403213
        max_mps2: 18.962151679403213
        failed_runs: 0
        a_max_per_road_mps2: [18.962151679403213]
  - s0: 4597.6045498751919
    fit: {intercept_mps2: 8.7452885044015396, slope_mps2_per_mps: 1.0871493445515223, max_abs_residual_mps2: 2.4729874378673404}
    cells:
      - speed_mps: 1
        mean_mps2: 7.3594504110857226
        stddev_mps2: 0
        p90_mps2: 7.3594504110857226
        max_mps2: 7.3594504110857226
        failed_runs: 0
        a_max_per_road_mps2: [7.3594504110857226]
      - speed_mps: 3
        mean_mps2: 12.862373569747215
        stddev_mps2: 0
        p90_mps2: 12.862373569747215
        max_mps2: 12.862373569747215
        failed_runs: 0
        a_max_per_road_mps2: [12.862373569747215]
      - speed_mps: 5
        mean_mps2: 16.654022665026492
        stddev_mps2: 0
        p90_mps2: 16.654022665026492
        max_mps2: 16.654022665026492
        failed_runs: 0
        a_max_per_road_mps2: [16.654022665026492]
      - speed_mps: 7
        mean_mps2: 14.34494460604148
        stddev_mps2: 0
        p90_mps2: 14.34494460604148
        max_mps2: 14.34494460604148
        failed_runs: 0
        a_max_per_road_mps2: [14.34494460604148]
      - speed_mps: 9
        mean_mps2: 16.056645167497901
        stddev_mps2: 0
        p90_mps2: 16.056645167497901
        max_mps2: 16.056645167497901
        failed_runs: 0
        a_max_per_road_mps2: [16.056645167497901]
  - s0: 5792.6187514801977
    fit: {intercept_mps2: 9.1583206038613785, slope_mps2_per_mps: 1.4259571744740089, max_abs_residual_mps2: 3.1655409164207917}
    cells:
      - speed_mps: 1
        mean_mps2: 7.4187368619145957
        stddev_mps2: 0
        p90_mps2: 7.4187368619145957
        max_mps2: 7.4187368619145957
        failed_runs: 0
        a_max_per_road_mps2: [7.4187368619145957]
      - speed_mps: 3
        mean_mps2: 16.601733043704197
        stddev_mps2: 0
        p90_mps2: 16.601733043704197
        max_mps2: 16.601733043704197
        failed_runs: 0
        a_max_per_road_mps2: [16.601733043704197]
      - speed_mps: 5
        mean_mps2: 18.515948818773296
        stddev_mps2: 0
        p90_mps2: 18.515948818773296
        max_mps2: 18.515948818773296
        failed_runs: 0
        a_max_per_road_mps2: [18.515948818773296]
      - speed_mps: 7
        mean_mps2: 15.974479908758649
        stddev_mps2: 0
        p90_mps2: 15.974479908758649
        max_mps2: 15.974479908758649
        failed_runs: 0
        a_max_per_road_mps2: [15.974479908758649]
      - speed_mps: 9
        mean_mps2: 18.991495938623377
        stddev_mps2: 0
        p90_mps2: 18.991495938623377
        max_mps2: 18.991495938623377
        failed_runs: 0
        a_max_per_road_mps2: [18.991495938623377]
  - s0: 7298.2422990056593
    fit: {intercept_mps2: 9.0820250400563083, slope_mps2_per_mps: 1.6318678413842926, max_abs_residual_mps2: 2.8234541901829964}
    cells:
      - speed_mps: 1
        mean_mps2: 7.8904386912576063
        stddev_mps2: 0
        p90_mps2: 7.8904386912576063
        max_mps2: 7.8904386912576063
        failed_runs: 0
        a_max_per_road_mps2: [7.8904386912576063]
      - speed_mps: 3
        mean_mps2: 16.688687883589562
        stddev_mps2: 0
        p90_mps2: 16.688687883589562
        max_mps2: 16.688687883589562
        failed_runs: 0
        a_max_per_road_mps2: [16.688687883589562]
      - speed_mps: 5
        mean_mps2: 20.064818437160767
        stddev_mps2: 0
        p90_mps2: 20.064818437160767
        max_mps2: 20.064818437160767
        failed_runs: 0
        a_max_per_road_mps2: [20.064818437160767]
      - speed_mps: 7
        mean_mps2: 22.870025529273345
        stddev_mps2: 0
        p90_mps2: 22.870025529273345
        max_mps2: 22.870025529273345
        failed_runs: 0
        a_max_per_road_mps2: [22.870025529273345]
      - speed_mps: 9
        mean_mps2: 20.945381422331948
        stddev_mps2: 0
        p90_mps2: 20.945381422331948
        max_mps2: 20.945381422331948
        failed_runs: 0
        a_max_per_road_mps2: [20.945381422331948]
  - s0: 9195.2090997503838
    fit: {intercept_mps2: 10.510630741506962, slope_mps2_per_mps: 1.5805867502732971, max_abs_residual_mps2: 2.3741994859991324}
    cells:
      - speed_mps: 1
        mean_mps2: 9.7170180057811262
        stddev_mps2: 0
        p90_mps2: 9.7170180057811262
        max_mps2: 9.7170180057811262
        failed_runs: 0
        a_max_per_road_mps2: [9.7170180057811262]
      - speed_mps: 3
        mean_mps2: 17.626590478325983
        stddev_mps2: 0
        p90_mps2: 17.626590478325983
        max_mps2: 17.626590478325983
        failed_runs: 0
        a_max_per_road_mps2: [17.626590478325983]
      - speed_mps: 5
        mean_mps2: 19.631731196555183
        stddev_mps2: 0
        p90_mps2: 19.631731196555183
        max_mps2: 19.631731196555183
        failed_runs: 0
        a_max_per_road_mps2: [19.631731196555183]
      - speed_mps: 7
        mean_mps2: 19.200538507420909
        stddev_mps2: 0
        p90_mps2: 19.200538507420909
        max_mps2: 19.200538507420909
        failed_runs: 0
        a_max_per_road_mps2: [19.200538507420909]
      - speed_mps: 9
        mean_mps2: 24.088923543270099
        stddev_mps2: 0
        p90_mps2: 24.088923543270099
        max_mps2: 24.088923543270099
        failed_runs: 0
        a_max_per_road_mps2: [24.088923543270099]
  - s0: 11585.237502960395
    fit: {intercept_mps2: 14.210684754607598, slope_mps2_per_mps: 1.8036996433386427, max_abs_residual_mps2: 3.3402299001818569}
    cells:
      - speed_mps: 1
        mean_mps2: 12.674154497764384
        stddev_mps2: 0
        p90_mps2: 12.674154497764384
        max_mps2: 12.674154497764384
        failed_runs: 0
        a_max_per_road_mps2: [12.674154497764384]
      - speed_mps: 3
        mean_mps2: 18.503528882190867
        stddev_mps2: 0
        p90_mps2: 18.503528882190867
        max_mps2: 18.503528882190867
        failed_runs: 0
        a_max_per_road_mps2: [18.503528882190867]
      - speed_mps: 5
        mean_mps2: 26.569412871482669
        stddev_mps2: 0
        p90_mps2: 26.569412871482669
        max_mps2: 26.569412871482669
        failed_runs: 0
        a_max_per_road_mps2: [26.569412871482669]
      - speed_mps: 7
        mean_mps2: 25.514457270843454
        stddev_mps2: 0
        p90_mps2: 25.514457270843454
        max_mps2: 25.514457270843454
        failed_runs: 0
        a_max_per_road_mps2: [25.514457270843454]
      - speed_mps: 9
        mean_mps2: 27.103751644473526
        stddev_mps2: 0
        p90_mps2: 27.103751644473526
        max_mps2: 27.103751644473526
        failed_runs: 0
        a_max_per_road_mps2: [27.103751644473526]
  - s0: 14596.484598011319
    fit: {intercept_mps2: 10.432287038731202, slope_mps2_per_mps: 2.4123414348527072, max_abs_residual_mps2: 2.4359510054213089}
    cells:
      - speed_mps: 1
        mean_mps2: 10.408677468162603
        stddev_mps2: 0
        p90_mps2: 10.408677468162603
        max_mps2: 10.408677468162603
        failed_runs: 0
        a_max_per_road_mps2: [10.408677468162603]
      - speed_mps: 3
        mean_mps2: 19.457824457740671
        stddev_mps2: 0
        p90_mps2: 19.457824457740671
        max_mps2: 19.457824457740671
        failed_runs: 0
        a_max_per_road_mps2: [19.457824457740671]
      - speed_mps: 5
        mean_mps2: 24.929945218416044
        stddev_mps2: 0
        p90_mps2: 24.929945218416044
        max_mps2: 24.929945218416044
        failed_runs: 0
        a_max_per_road_mps2: [24.929945218416044]
      - speed_mps: 7
        mean_mps2: 27.054239310421945
        stddev_mps2: 0
        p90_mps2: 27.054239310421945
        max_mps2: 27.054239310421945
        failed_runs: 0
        a_max_per_road_mps2: [27.054239310421945]
      - speed_mps: 9
        mean_mps2: 29.707408946984259
        stddev_mps2: 0
        p90_mps2: 29.707408946984259
        max_mps2: 29.707408946984259
        failed_runs: 0
        a_max_per_road_mps2: [29.707408946984259]
  - s0: 18390.418199500768
    fit: {intercept_mps2: 5.8634057954626915, slope_mps2_per_mps: 3.5419704030926806, max_abs_residual_mps2: 3.4262332179043753}
    cells:
      - speed_mps: 1
        mean_mps2: 12.831609416459745
        stddev_mps2: 0
        p90_mps2: 12.831609416459745
        max_mps2: 12.831609416459745
        failed_runs: 0
        a_max_per_road_mps2: [12.831609416459745]
      - speed_mps: 3
        mean_mps2: 18.798439388033401
        stddev_mps2: 0
        p90_mps2: 18.798439388033401
        max_mps2: 18.798439388033401
        failed_runs: 0
        a_max_per_road_mps2: [18.798439388033401]
      - speed_mps: 5
        mean_mps2: 20.147024593021722
        stddev_mps2: 0
        p90_mps2: 20.147024593021722
        max_mps2: 20.147024593021722
        failed_runs: 0
        a_max_per_road_mps2: [20.147024593021722]
      - speed_mps: 7
        mean_mps2: 28.995656638735433
        stddev_mps2: 0
        p90_mps2: 28.995656638735433
        max_mps2: 28.995656638735433
        failed_runs: 0
        a_max_per_road_mps2: [28.995656638735433]
      - speed_mps: 9
        mean_mps2: 41.16737264120119
        stddev_mps2: 0
        p90_mps2: 41.16737264120119
        max_mps2: 41.16737264120119
        failed_runs: 0
        a_max_per_road_mps2: [41.16737264120119]
  - s0: 23170.475005920791
    fit: {intercept_mps2: 14.923600368095126, slope_mps2_per_mps: 1.6272405477085774, max_abs_residual_mps2: 3.4640966927177548}
    cells:
      - speed_mps: 1
        mean_mps2: 13.086744223085949
        stddev_mps2: 0
        p90_mps2: 13.086744223085949
        max_mps2: 13.086744223085949
        failed_runs: 0
        a_max_per_road_mps2: [13.086744223085949]
      - speed_mps: 3
        mean_mps2: 23.269418703938612
        stddev_mps2: 0
        p90_mps2: 23.269418703938612
        max_mps2: 23.269418703938612
        failed_runs: 0
        a_max_per_road_mps2: [23.269418703938612]
      - speed_mps: 5
        mean_mps2: 20.241347787368547
        stddev_mps2: 0
        p90_mps2: 20.241347787368547
        max_mps2: 20.241347787368547
        failed_runs: 0
        a_max_per_road_mps2: [20.241347787368547]
      - speed_mps: 7
        mean_mps2: 22.850187509337413
        stddev_mps2: 0
        p90_mps2: 22.850187509337413
        max_mps2: 22.850187509337413
        failed_runs: 0
        a_max_per_road_mps2: [22.850187509337413]
      - speed_mps: 9
        mean_mps2: 29.694051489234408
        stddev_mps2: 0
        p90_mps2: 29.694051489234408
        max_mps2: 29.694051489234408
        failed_runs: 0
        a_max_per_road_mps2: [29.694051489234408]
  - s0: 29192.969196022637
    fit: {intercept_mps2: 12.247312505465114, slope_mps2_per_mps: 2.9662193438232887, max_abs_residual_mps2: 2.5434505351195504}
    cells:
      - speed_mps: 1
        mean_mps2: 12.670081314168854
        stddev_mps2: 0
        p90_mps2: 12.670081314168854
        max_mps2: 12.670081314168854
        failed_runs: 0
        a_max_per_road_mps2: [12.670081314168854]
      - speed_mps: 3
        mean_mps2: 22.036941552869184
        stddev_mps2: 0
        p90_mps2: 22.036941552869184
        max_mps2: 22.036941552869184
        failed_runs: 0
        a_max_per_road_mps2: [22.036941552869184]
      - speed_mps: 5
        mean_mps2: 26.153689767950532
        stddev_mps2: 0
        p90_mps2: 26.153689767950532
        max_mps2: 26.153689767950532
        failed_runs: 0
        a_max_per_road_mps2: [26.153689767950532]
      - speed_mps: 7
        mean_mps2: 35.554298447347684
        stddev_mps2: 0
        p90_mps2: 35.554298447347684
        max_mps2: 35.554298447347684
        failed_runs: 0
        a_max_per_road_mps2: [35.554298447347684]
      - speed_mps: 9
        mean_mps2: 36.399836064755164
        stddev_mps2: 0
        p90_mps2: 36.399836064755164
        max_mps2: 36.399836064755164
        failed_runs: 0
        a_max_per_road_mps2: [36.399836064755164]
