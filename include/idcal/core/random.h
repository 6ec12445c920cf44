// Seeded random numbers that give the same sequence on every platform and standard library.
#ifndef IDCAL_CORE_RANDOM_H_
#define IDCAL_CORE_RANDOM_H_

#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace idcal {

// Wraps std::mt19937_64, whose output sequence the C++ standard specifies, with distributions
// implemented here (the std:: distributions are implementation-defined). Normal() uses std::log and
// std::sqrt, so it is reproducible wherever the math library rounds log the same way.
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  // The next raw 64-bit output of the engine.
  uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1), from the 53 high bits of one engine output.
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n) without modulo bias (rejection sampling). Throws
  // std::invalid_argument when n == 0.
  uint64_t UniformInt(uint64_t n);
  // Standard normal (Marsaglia polar method; every second call returns the cached partner value).
  double Normal();
  // Normal with the given mean and standard deviation.
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // Fisher-Yates shuffle driven by UniformInt.
  template <class T>
  void Shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(UniformInt(i));
      using std::swap;
      swap(v[i - 1], v[j]);
    }
  }
  // A random permutation of 0..n-1. Throws std::invalid_argument when n < 0.
  std::vector<int> Permutation(int n);

 private:
  std::mt19937_64 engine_;
  bool has_cached_normal_ = false;
  double cached_normal_ = 0.0;
};

}  // namespace idcal

#endif  // IDCAL_CORE_RANDOM_H_
