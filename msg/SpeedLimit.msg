# The maximum safe speed decided for one operation mode.

uint8 SOURCE_DATABASE=0     # a_max came from the preloaded acceleration database
uint8 SOURCE_SIMULATION=1   # a_max came from simulating the vehicle on the previewed profiles
uint8 SOURCE_FALLBACK=2     # no valid decision: max_speed is the configured fallback speed

string mode                 # operation mode name, e.g. "patrol", "driving", "attack", "retreat"
float64 max_speed           # [m/s] highest speed whose predicted acceleration stays within accel_limit; 0 = must stop
float64 accel_limit         # [m/s^2] the mode's limit on the chassis vertical acceleration (gravity excluded)
float64 predicted_accel     # [m/s^2] predicted max vertical chassis acceleration at max_speed
uint8 source                # where predicted_accel came from: one of SOURCE_*
bool verified               # true when max_speed was confirmed by simulation of the actual preview
float64 solve_time          # [s] wall time of the decision this limit came from (the modes decided together, sharing their simulations)
