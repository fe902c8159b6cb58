# What the arbiter knows about the previewed road under the two wheel tracks.
# Two roughness conventions are reported side by side and never mixed:
#  - roughness: the paper's S(Omega0), two-slope PSD (N1 = 2, N2 = 1.5), Omega0 = 1/(2 pi) cycle/m
#  - iso8608_gd_n0: ISO 8608:2016 Gd(n0), single slope w = 2, n0 = 0.1 cycle/m

float64 preview_length    # [m] arc length of the previewed stretch that was assessed
float64 valid_fraction    # [0..1] fraction of preview samples with known height on both tracks
uint32 hole_filled_samples  # preview samples (both tracks) whose height used map cells filled across small holes
float64 roughness         # [1e-6 m^3] S(Omega0), the paper's convention; 0 when not estimated
string road_class         # paper's class "A".."H"; empty when not estimated
uint8 sub_level           # detail level inside road_class, 1 (smoothest) .. number of levels; 0 = none
float64 iso8608_gd_n0     # [1e-6 m^3] ISO 8608:2016 Gd(n0) at n0 = 0.1 cycle/m; 0 when not estimated
string iso8608_class      # ISO 8608:2016 class "A".."H"; empty when not estimated
float64 max_step_height   # [m] largest discrete step or bump above the local baseline on either track
float64 max_grade         # [rad] largest magnitude of the longitudinal slope along the path
float64 max_cross_slope   # [rad] largest magnitude of the left-right slope across the track width
float64 noise_sigma       # [m] standard deviation of the height measurement noise the roughness estimate used; 0 when none
bool noise_limited        # true when the noise swamps the road: roughness is then an upper bound
string noise_source       # where noise_sigma came from: "stated" (the map's variances with the profile's estimate), "profile" (the profile's own), "none"; "" when not estimated
