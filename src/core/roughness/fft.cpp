#include "fft.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace internal {

bool IsPowerOfTwo(std::size_t n) { return n != 0 && (n & (n - 1)) == 0; }

std::size_t NextPowerOfTwo(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

Fft::Fft(std::size_t n) : n_(n) {
  if (n < 2 || !IsPowerOfTwo(n)) {
    throw std::invalid_argument("Fft size: expected a power of two >= 2, got " + std::to_string(n));
  }
  std::size_t bits = 0;
  while ((std::size_t{1} << bits) < n) ++bits;
  bit_reverse_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t r = 0;
    for (std::size_t b = 0; b < bits; ++b) r |= ((i >> b) & 1u) << (bits - 1 - b);
    bit_reverse_[i] = r;
  }
  twiddle_.resize(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double angle = -2.0 * kPi * static_cast<double>(k) / static_cast<double>(n);
    twiddle_[k] = {std::cos(angle), std::sin(angle)};
  }
}

void Fft::Transform(std::complex<double>* data, bool inverse) const {
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t j = bit_reverse_[i];
    if (j > i) std::swap(data[i], data[j]);
  }
  for (std::size_t half = 1; half < n_; half <<= 1) {
    const std::size_t stride = n_ / (2 * half);
    for (std::size_t start = 0; start < n_; start += 2 * half) {
      for (std::size_t k = 0; k < half; ++k) {
        // Written out: std::complex's operator* takes the slow C99 Annex G path for inf/nan.
        const double wr = twiddle_[k * stride].real();
        const double wi = inverse ? -twiddle_[k * stride].imag() : twiddle_[k * stride].imag();
        const std::complex<double> b = data[start + k + half];
        const std::complex<double> odd(wr * b.real() - wi * b.imag(), wr * b.imag() + wi * b.real());
        const std::complex<double> even = data[start + k];
        data[start + k] = even + odd;
        data[start + k + half] = even - odd;
      }
    }
  }
}

}  // namespace internal
}  // namespace tsa
