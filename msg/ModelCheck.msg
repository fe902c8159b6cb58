# The model check of one driven stretch: the ride the vehicle's IMU measured against the ride the
# arbiter's simulator predicts for the same previewed ground at the speed driven (doc/model_check.md).

Header header              # stamp: when the vehicle's reference point left the stretch; frame_id: the base frame
bool checked               # false: the stretch was not checked (see reason) and left the estimate as it stood
string reason              # why not checked; empty when checked
float64 stretch_start      # [m] the reference point's odometer where the stretch begins
float64 stretch_end        # [m] and where it ends
float64 speed              # [m/s] mean speed driven over it
string criterion           # the criterion compared, e.g. "a_max_mps2"
float64 predicted          # the criterion predicted over the stretch (its unit); 0 when not checked
float64 measured           # the criterion measured by the IMU (its unit); 0 when not checked
float64 ratio              # measured / predicted; 0 when not checked
float64 estimate           # running robust estimate of measured / predicted (1 before any stretch)
float64 estimate_lower     # its interval at estimate_confidence
float64 estimate_upper
float64 estimate_confidence
int32 stretches            # stretches in the running estimate
float64 scale              # the scale in force on the predictions, within [min_scale, max_scale]
bool applied               # adapt_to_imu: the published limits use scale
bool warn                  # measured > (1 + warn_excess) x predicted on warn_stretches stretches in a row
