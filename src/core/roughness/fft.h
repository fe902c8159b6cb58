// Radix-2 complex FFT used by the roughness estimator (Welch segments) and the road generator
// (spectral synthesis). Internal to the core: sizes are powers of two, the plan (bit-reversal
// permutation and twiddle factors) is computed once, and Transform() allocates nothing.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace tsa {
namespace internal {

/// True when n is a power of two (1, 2, 4, ...).
bool IsPowerOfTwo(std::size_t n);

/// Smallest power of two >= n (n >= 1).
std::size_t NextPowerOfTwo(std::size_t n);

class Fft {
 public:
  Fft() = default;
  /// Plan for size n; throws std::invalid_argument unless n is a power of two >= 2.
  explicit Fft(std::size_t n);

  std::size_t size() const { return n_; }

  /// In place, unnormalised: forward X_k = sum_n x_n e^{-2 pi i k n / N}; inverse uses e^{+...}.
  /// `data` must hold size() values.
  void Transform(std::complex<double>* data, bool inverse) const;

 private:
  std::size_t n_ = 0;
  std::vector<std::size_t> bit_reverse_;
  std::vector<std::complex<double>> twiddle_;  // e^{-2 pi i k / N}, k < N/2
};

}  // namespace internal
}  // namespace tsa
