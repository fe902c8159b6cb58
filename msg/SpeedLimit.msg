# The maximum safe speed decided for one operation mode.

uint8 SOURCE_DATABASE=0     # a_max came from the preloaded acceleration database
uint8 SOURCE_SIMULATION=1   # a_max came from simulating the vehicle on the previewed profiles
uint8 SOURCE_FALLBACK=2     # no valid decision: max_speed is the configured fallback speed

string mode                 # operation mode name, e.g. "patrol", "driving", "attack", "retreat"
float64 max_speed           # [m/s] highest speed at which every limit of the mode holds, with probability confidence; 0 = must stop
float64 accel_limit         # [m/s^2] the mode's limit on the chassis vertical acceleration (gravity excluded); 0 when it has none
string limits               # every limit of the mode, e.g. "a_max_mps2 <= 24.5, absorbed_power_w <= 6"
string binding_criterion    # the criterion nearest its limit at max_speed, e.g. "a_max_mps2"; empty on a fallback
float64 confidence          # probability with which max_speed keeps the limits on random road (the roughness's and the roads' spread)
float64 max_speed_at_point_estimate  # [m/s] the same decision at the roughness's point estimate and the cell mean: the cost of the margin is max_speed_at_point_estimate - max_speed
float64 predicted_accel     # [m/s^2] predicted max vertical chassis acceleration at max_speed (at the confidence)
uint8 source                # where predicted_accel came from: one of SOURCE_*
bool verified               # true when max_speed was confirmed by simulation of the actual preview
float64 ride_scale          # the model check's scale on the predictions the limit was decided with (adapt_to_imu; 1: none): predicted_accel includes it
float64 solve_time          # [s] wall time of the decision this limit came from (the modes decided together, sharing their simulations)
