# Everything the arbiter decided in one cycle: every mode's limit, the road it was decided on,
# and the speed profile of the active mode along the path.

uint8 STATUS_OK=0         # all inputs fresh and valid, every limit decided
uint8 STATUS_DEGRADED=1   # a limit stands but part of the decision was degraded (e.g. unverified); see reason
uint8 STATUS_FAILSAFE=2   # inputs missing, stale or invalid: commanded_speed is the fallback speed; see reason

Header header             # stamp of the terrain data used; frame_id of the path
string active_mode        # operation mode whose limit is commanded
float64 commanded_speed   # [m/s] active mode's limit at the vehicle's position, braking envelope applied
uint8 status              # one of STATUS_*
string reason             # human-readable why, for DEGRADED and FAILSAFE (may note details when OK)
RoadAssessment road       # assessment of the previewed road
SpeedLimit[] limits       # one entry per configured operation mode
float64[] profile_s       # [m] arc length along the path from the vehicle's position (negative: under the vehicle)
float64[] profile_speed   # [m/s] active mode's speed limit at each profile_s (same size)
