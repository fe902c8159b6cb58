// The Welch model of one segment length and map cell size (internal to the roughness estimator): the
// window, the road and noise bands, the expected Welch response of the road shapes and of unit noise at
// every bin, and the correlation of periodogram terms (road_psd.h, RoadPsdEstimator).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "fft.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace internal {

// Everything that depends on the segment length and the map's cell size: the window, the bands, the
// expected Welch response of the road shapes and of unit noise at every fitted bin, and the
// correlation of periodogram terms.
struct WelchModel {
  static constexpr std::size_t kMaxDk = 4;  // bins further apart than this are treated as uncorrelated

  std::size_t n = 0;          // segment samples
  double map_cell_m = 0.0;    // cell side of the map's interpolation, 0 = direct samples
  std::size_t k_first = 0;    // first bin of the road band
  std::size_t k_last = 0;     // last bin of the road band (inclusive)
  std::size_t k_noise_last = 0;  // last bin of the noise band (inclusive); == k_last when there is none
  std::vector<double> window;
  double window_power = 0.0;  // sum of w^2
  std::vector<double> m_paper;  // dim n/2 + 1: expected Welch value for S(Omega0) = 1 m^3 (0 outside the bands)
  std::vector<double> m_iso;    // the same for Gd(n0) = 1 m^3
  // Noise shapes, each the expected Welch value of a noise of unit variance per sample [m^3 per m^2],
  // dim n/2 + 1: for direct samples one (white); for a map two, the sampling phases at the ends of the
  // range (samples on cell centres, and a quarter cell off them), whose non-negative combinations cover
  // every offset of a track to the cells.
  std::vector<std::vector<double>> q_basis;
  std::vector<std::vector<double>> q_single;  // one shape: white, or the mean of the map's two
  std::vector<double> rho2;     // (shift, dk): squared correlation of periodogram terms, dim n * (kMaxDk + 1)
  std::shared_ptr<const Fft> fft;

  double Rho2(std::size_t shift, std::size_t dk) const { return rho2[shift * (kMaxDk + 1) + dk]; }
};


/// Builds the model; throws std::invalid_argument when the road band holds no bin at this ds.
std::unique_ptr<WelchModel> BuildWelchModel(std::size_t n, double ds_m, double map_cell_m,
                                            const RoadPsdOptions& options);

}  // namespace internal
}  // namespace tsa
