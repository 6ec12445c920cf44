#include "idcal/core/random.h"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace idcal {

double Rng::Uniform() {
  // 2^-53 times a 53-bit integer: every value is exact and below 1.
  return static_cast<double>(NextU64() >> 11) * (1.0 / 9007199254740992.0);
}

uint64_t Rng::UniformInt(uint64_t n) {
  if (n == 0) throw std::invalid_argument("Rng::UniformInt: n must be positive");
  // Outputs below 2^64 mod n are rejected so that the accepted range is a multiple of n.
  const uint64_t threshold = (0 - n) % n;
  for (;;) {
    const uint64_t x = NextU64();
    if (x >= threshold) return x % n;
  }
}

double Rng::Normal() {
  if (has_cached_normal_) {
    has_cached_normal_ = false;
    return cached_normal_;
  }
  // Draw a point uniformly in the unit disc (excluding the centre), then map it to two normals.
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  cached_normal_ = v * factor;
  has_cached_normal_ = true;
  return u * factor;
}

std::vector<int> Rng::Permutation(int n) {
  if (n < 0) throw std::invalid_argument("Rng::Permutation: n must be non-negative");
  std::vector<int> result(static_cast<std::size_t>(n));
  std::iota(result.begin(), result.end(), 0);
  Shuffle(result);
  return result;
}

}  // namespace idcal
