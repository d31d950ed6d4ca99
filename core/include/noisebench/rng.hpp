/// @file rng.hpp
/// Random number streams.
///
/// Every run owns one `Rng` per purpose (initialisation, algorithm, problem,
/// noise, assessment), each seeded by `stream_seed(matrix seed, cell key, run,
/// purpose)`. Because a stream depends only on those four values, results do
/// not depend on thread count, MPI ranks, run order or resumption.
///
/// The generator is PCG64 (pcg-cpp). All distributions are implemented here,
/// not taken from <random>, so that a seed gives the same numbers with any
/// standard library.
///
/// Example:
///   noisebench::Rng rng(42);
///   double u = rng.uniform(-5.12, 5.12);
///   double z = rng.normal();
#pragma once

#include <pcg_random.hpp>

#include <cmath>
#include <cstdint>
#include <string_view>

namespace noisebench {

/// What a stream is used for; part of its seed.
enum class Purpose : std::uint32_t {
  initialisation = 1,
  algorithm = 2,
  problem = 3,
  noise = 4,
  assessment = 5,
};

/// SplitMix64 finaliser: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a 64-bit hash of a string, stable across platforms and releases.
constexpr std::uint64_t hash_string(std::string_view s) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

/// The seed of one run: a hash of the matrix seed, the cell key and the run index.
constexpr std::uint64_t run_seed(std::uint64_t matrix_seed, std::string_view cell_key, std::uint64_t run) noexcept {
  return mix64(mix64(matrix_seed ^ mix64(hash_string(cell_key))) ^ mix64(run + 0x51ED2705ULL));
}

/// The seed of one purpose's stream within a run.
constexpr std::uint64_t stream_seed(std::uint64_t run_seed_value, Purpose purpose) noexcept {
  return mix64(run_seed_value ^ mix64(static_cast<std::uint64_t>(purpose) * 0xA24BAED4963EE407ULL));
}

namespace detail {
__extension__ using uint128 = unsigned __int128;
}  // namespace detail

/// PCG64 with one more way to draw: two outputs from one step of the state.
/// The state advances as s' = a s + c (mod 2^128), so two steps are
/// s'' = a^2 s + (a + 1) c, and both s' and s'' can be computed from s at
/// once. next_pair() gives exactly what two calls of operator() give, with one
/// multiply-add instead of two on the chain that links one draw to the next.
/// It adds no data: the layout is pcg64's.
class PairedPcg64 : public pcg64 {
 public:
  using pcg64::pcg64;

  void next_pair(std::uint64_t& first, std::uint64_t& second) noexcept {
    const state_type a = multiplier();
    const state_type c = increment();
    const state_type s = state_;
    const state_type s1 = s * a + c;
    const state_type s2 = s * (a * a) + (a + 1) * c;
    state_ = s2;
    first = output(s1);
    second = output(s2);
  }
};

/// A PCG64 generator with the distributions noisebench needs.
/// Not thread-safe; one per purpose per run.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept : engine_(seed, mix64(seed ^ 0x5851F42D4C957F2DULL)) {}

  /// Re-seeds the stream (and drops the cached normal deviate).
  void seed(std::uint64_t seed) noexcept {
    engine_.seed(seed, mix64(seed ^ 0x5851F42D4C957F2DULL));
    has_spare_ = false;
  }

  /// 64 random bits.
  std::uint64_t next_u64() noexcept { return engine_(); }

  /// The next two 64-bit draws, the same as two calls of next_u64() in
  /// order, with a shorter dependency chain between one pair and the next.
  void next_u64_pair(std::uint64_t& first, std::uint64_t& second) noexcept { engine_.next_pair(first, second); }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return unit(engine_()); }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), unbiased (Lemire's method); n must be > 0.
  std::uint64_t below(std::uint64_t n) noexcept {
    detail::uint128 m = static_cast<detail::uint128>(engine_()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<detail::uint128>(engine_()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// True with probability p.
  bool bernoulli(double p) noexcept { return uniform() < p; }

  /// Standard normal deviate (Marsaglia's polar method).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      std::uint64_t a, b;
      engine_.next_pair(a, b);  // as two calls of uniform(), in order
      u = 2.0 * unit(a) - 1.0;
      v = 2.0 * unit(b) - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  /// Normal deviate with the given mean and standard deviation.
  double normal(double mean, double sd) noexcept { return mean + sd * normal(); }

  /// Gamma(shape, 1) deviate (Marsaglia & Tsang); shape > 0.
  double gamma(double shape) noexcept {
    if (shape < 1.0) {
      const double u = uniform();
      return gamma(shape + 1.0) * std::pow(u > 0.0 ? u : 0x1.0p-53, 1.0 / shape);
    }
    const double d = shape - 1.0 / 3.0;
    const double c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      double x, v;
      do {
        x = normal();
        v = 1.0 + c * x;
      } while (v <= 0.0);
      v = v * v * v;
      const double u = uniform();
      if (u < 1.0 - 0.0331 * x * x * x * x) return d * v;
      if (std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) return d * v;
    }
  }

  /// Student-t deviate with nu > 0 degrees of freedom.
  double student_t(double nu) noexcept { return normal() / std::sqrt(2.0 * gamma(0.5 * nu) / nu); }

 private:
  /// A 64-bit draw as a uniform in [0, 1): its top 53 bits.
  static double unit(std::uint64_t u) noexcept { return static_cast<double>(u >> 11) * 0x1.0p-53; }

  PairedPcg64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace noisebench
