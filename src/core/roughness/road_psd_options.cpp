// The checks of the roughness estimate's options, and the names of its noise sources.
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

#include <cmath>
#include <string>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool RoadPsdOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(segment_length_m) && segment_length_m > 0.0)) {
    return Invalid(why, "segment_length_m: expected a finite value > 0 [m], got " + DescribeValue(segment_length_m));
  }
  if (!(std::isfinite(max_segment_length_m) && max_segment_length_m >= segment_length_m)) {
    return Invalid(why, "max_segment_length_m: expected a finite value >= segment_length_m " +
                            DescribeValue(segment_length_m) + " [m], got " + DescribeValue(max_segment_length_m));
  }
  if (!(std::isfinite(gappy_segment_length_m) && gappy_segment_length_m >= 0.0)) {
    return Invalid(why, "gappy_segment_length_m: expected a finite value >= 0 [m], got " + DescribeValue(gappy_segment_length_m));
  }
  if (!(std::isfinite(overlap_fraction) && overlap_fraction >= 0.0 && overlap_fraction <= 0.75)) {
    return Invalid(why, "overlap_fraction: expected a value in [0, 0.75], got " + DescribeValue(overlap_fraction));
  }
  if (!(std::isfinite(max_frequency_cpm) && max_frequency_cpm > 0.0)) {
    return Invalid(why, "max_frequency_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(max_frequency_cpm));
  }
  if (!(std::isfinite(noise_band_top_fraction) && noise_band_top_fraction > 0.0 && noise_band_top_fraction <= 1.0)) {
    return Invalid(why, "noise_band_top_fraction: expected a value in (0, 1], got " +
                            DescribeValue(noise_band_top_fraction));
  }
  if (!(std::isfinite(stated_noise_relative_sigma) && stated_noise_relative_sigma > 0.0)) {
    return Invalid(why, "stated_noise_relative_sigma: expected a finite value > 0, got " +
                            DescribeValue(stated_noise_relative_sigma));
  }
  if (!(std::isfinite(coherence_low_max_cpm) && coherence_low_max_cpm > 0.0)) {
    return Invalid(why, "coherence_low_max_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(coherence_low_max_cpm));
  }
  if (!(std::isfinite(coherence_high_min_cpm) && coherence_high_min_cpm > 0.0)) {
    return Invalid(why, "coherence_high_min_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(coherence_high_min_cpm));
  }
  return true;
}

const char* NoiseSourceName(NoiseSource source) {
  switch (source) {
    case NoiseSource::kNone: return "none";
    case NoiseSource::kProfile: return "profile";
    case NoiseSource::kStated: return "stated";
  }
  return "none";
}

}  // namespace tsa
