/// @file lanes.hpp
/// The Khepera simulator in single precision, several episodes at once.
///
/// LaneSimulator runs a batch of episodes of the model of simulator.hpp side
/// by side, one episode per SIMD lane (4 with SSE2, 8 with AVX2, 16 with
/// AVX-512, the widest the processor runs unless NOISEBENCH_LANES_ISA says
/// otherwise), each with its own random stream. It is the `khepera` problem's
/// `engine: "lanes"` (docs/khepera.md, "Engines"). The model is the same:
/// arena, sensors, motors, slip, collisions, controllers and fitness follow
/// docs/khepera.md; what differs is
/// - single precision for the state of a step (positions, headings, speeds,
///   readings, the network's activations); the episode's sums are single
///   precision too, the fitness is formed from them in double;
/// - one random stream per episode (xoshiro128+ seeded from the episode's
///   seed), where the exact engine draws every episode of a batch from one
///   stream; sensor noise comes from the Box-Muller method on that stream;
/// - no shortcut paths: every lane takes the same sub-steps, the results of
///   the exact engine's closed-form free motion are reached step by step.
/// So its episodes are not those of Simulator for the same seed, but they
/// follow the same distribution (tests/plugins/problems/khepera/lanes_test.cpp checks
/// the fitness distributions of fixed controllers against Simulator's).
///
/// An episode's result depends only on its seed and its controllers: not on
/// the other episodes of the batch, the lane it runs in, the batch size or
/// the instruction set (tests check SSE2, AVX2 and AVX-512 bit for bit).
///
/// Supported: the linear sensor model and every other option of SimConfig;
/// robots driven by the 22-weight network or the Braitenberg vehicle.
/// `supports()` says whether a configuration can run here.
///
/// Example:
///   LaneSimulator lanes(SimConfig{}, 1);
///   std::vector<LaneDriver> drivers(episodes);          // one per robot and episode
///   for (e...) drivers[e] = LaneDriver::network(w[e]);  // 22 weights each
///   std::vector<std::uint64_t> seeds = ...;             // one per episode
///   std::vector<FitnessTerms> out(episodes);
///   lanes.run(drivers, seeds, 240, 0.5, out);
#pragma once

#include <noisebench/khepera/simulator.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace noisebench::khepera {

/// Who drives one robot of one episode.
struct LaneDriver {
  /// 22 network weights (controller.hpp's order), or null for the Braitenberg vehicle.
  const double* weights = nullptr;
  static LaneDriver network(const double* w) noexcept { return {w}; }
  static LaneDriver braitenberg() noexcept { return {nullptr}; }
};

/// The instruction sets LaneSimulator can use.
enum class LaneIsa {
  best,    ///< the widest this processor runs (the default)
  sse2,    ///< 4 lanes (x86-64), or the platform's baseline vectors elsewhere
  avx2,    ///< 8 lanes; only where the processor has AVX2
  avx512,  ///< 16 lanes; only where the processor has AVX-512F
};

namespace lanes_detail {
struct Constants;
}  // namespace lanes_detail

class LaneSimulator {
 public:
  /// Throws std::invalid_argument like Simulator for a bad config or robot
  /// count, and for a configuration supports() refuses.
  LaneSimulator(const SimConfig& config, std::size_t robots);
  ~LaneSimulator();
  LaneSimulator(LaneSimulator&&) noexcept;
  LaneSimulator& operator=(LaneSimulator&&) noexcept;

  /// Whether `config` can run here: "" when it can, else the reason.
  static std::string unsupported(const SimConfig& config);
  /// Whether `isa` runs on this processor (best always does).
  static bool available(LaneIsa isa) noexcept;
  /// The name of what `isa` resolves to here ("sse2", "avx2", "avx512").
  static const char* name(LaneIsa isa) noexcept;
  /// Lanes per vector with `isa`.
  static std::size_t width(LaneIsa isa) noexcept;

  /// Uses `isa` from now on (tests, benchmarks). Throws std::invalid_argument
  /// if this processor does not run it.
  void use(LaneIsa isa);
  /// The instruction set the environment variable NOISEBENCH_LANES_ISA asks
  /// for (best, sse2, avx2, avx512; unset or empty: best), which every new
  /// LaneSimulator uses. Throws std::invalid_argument for another value or
  /// one this processor does not run.
  static LaneIsa isa_from_environment();

  std::size_t robot_count() const noexcept { return robots_; }
  const SimConfig& config() const noexcept { return config_; }

  /// Runs seeds.size() episodes of `steps` steps. Episode e: robot i is driven
  /// by drivers[e * robot_count() + i] and its fitness written to
  /// out[e * robot_count() + i]; placement and noise come from seeds[e].
  /// Every network starts from `initial_output`. The weights must be finite.
  void run(std::span<const LaneDriver> drivers, std::span<const std::uint64_t> seeds, int steps, double initial_output,
           std::span<FitnessTerms> out);

  /// Episodes run so far.
  std::uint64_t episodes() const noexcept { return episodes_; }

 private:
  SimConfig config_;
  std::size_t robots_;
  LaneIsa isa_ = LaneIsa::best;
  Simulator placer_;  // place_randomly, with its rules, for each episode's start
  std::unique_ptr<const lanes_detail::Constants> constants_;  // config_ in single precision
  // Buffers of the last batch (structure of arrays, reused).
  std::vector<float> poses_, weights_, braitenberg_, sums_;
  std::vector<std::uint32_t> streams_;
  std::vector<unsigned char> scratch_;  // the loop's robot state
  std::uint64_t episodes_ = 0;
};

}  // namespace noisebench::khepera
