#include <noisebench/khepera/lanes.hpp>

#include "lanes_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace noisebench::khepera {

using lanes_detail::Constants;
using lanes_detail::Job;
using lanes_detail::kMaxLanes;
using lanes_detail::kSensors;
using lanes_detail::kSums;
using lanes_detail::kWeights;

namespace {

// The processor and the operating system both support the instruction set
// (GCC's and Clang's check reads the OS-enabled register state too).
bool runs(LaneIsa isa) noexcept {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  if (isa == LaneIsa::avx2) return lanes_detail::built_avx2() && __builtin_cpu_supports("avx2");
  if (isa == LaneIsa::avx512) return lanes_detail::built_avx512() && __builtin_cpu_supports("avx512f");
  return true;
#else
  return isa == LaneIsa::sse2 || isa == LaneIsa::best;
#endif
}

LaneIsa resolve(LaneIsa isa) noexcept {
  if (isa != LaneIsa::best) return isa;
  if (runs(LaneIsa::avx512)) return LaneIsa::avx512;
  return runs(LaneIsa::avx2) ? LaneIsa::avx2 : LaneIsa::sse2;
}

// The single-precision numbers of the kernel, from the config.
Constants constants(const SimConfig& c) {
  Constants k;
  const Arena arena(c.arena_size, c.arena_corner);
  const auto walls = arena.walls();
  k.walls = walls.size();
  for (std::size_t w = 0; w < lanes_detail::kWalls; ++w) {
    // Unused slots: a line no robot is ever near.
    const bool used = w < walls.size();
    k.nx[w] = used ? static_cast<float>(walls[w].normal.x) : 0.0f;
    k.ny[w] = used ? static_cast<float>(walls[w].normal.y) : 0.0f;
    k.offset[w] = used ? static_cast<float>(walls[w].offset) : -1e30f;
  }
  double mount_radius = 0.0;
  for (std::size_t s = 0; s < kSensors; ++s) {
    const SensorMount& m = kSensorLayout[s];
    mount_radius = std::max(mount_radius, norm(m.position));
    const double a = m.heading_deg * std::numbers::pi / 180.0;
    k.mount_x[s] = static_cast<float>(m.position.x);
    k.mount_y[s] = static_cast<float>(m.position.y);
    k.ray_x[s] = static_cast<float>(std::cos(a));
    k.ray_y[s] = static_cast<float>(std::sin(a));
    k.braitenberg_left[s] = static_cast<float>(BraitenbergController::kDefaultLeft[s]);
    k.braitenberg_right[s] = static_cast<float>(BraitenbergController::kDefaultRight[s]);
  }
  k.radius = static_cast<float>(c.robot_radius);
  k.range = static_cast<float>(c.sensor_range);
  k.inv_range = static_cast<float>(1.0 / c.sensor_range);
  // The culling reach has a margin of 0.1 mm over the geometric one, far
  // above single-precision rounding: a wall or robot culled for every lane
  // is then surely one that no ray of any lane could read.
  k.reach = static_cast<float>(mount_radius + c.sensor_range + 1e-4);
  // As simulator.cpp's wall_slack_: more than a robot travels in a step.
  const double slack = 2.0 * c.v_max * (1.0 + c.slip) * c.control_period + 1e-3;
  k.near = static_cast<float>(c.robot_radius + slack);
  k.sensor_noise = static_cast<float>(c.sensor_noise);
  k.slip = static_cast<float>(c.slip);
  k.v_max = static_cast<float>(c.v_max);
  const double dt = c.control_period / c.substeps;
  k.dt = static_cast<float>(dt);
  k.substeps = c.substeps;
  const double half_turn_rate = 0.5 * dt / c.wheel_base;
  k.half_turn_rate = static_cast<float>(half_turn_rate);
  const double ramp = c.wheel_acceleration * c.control_period / c.v_max;
  k.ramp = static_cast<float>(ramp);
  k.inv_ramp = static_cast<float>(1.0 / ramp);
  k.instant = c.motor_model == MotorModel::instant;
  k.per_step = c.fitness == FitnessVariant::per_step;
  // The largest half turn: wheels at +-v_max (1 + slip) in opposite directions.
  k.series = 2.0 * c.v_max * (1.0 + c.slip) * half_turn_rate < 0.25;
  return k;
}

// splitmix64's finaliser: spreads a 64-bit word over all bits.
std::uint64_t mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string LaneSimulator::unsupported(const SimConfig& config) {
  if (config.sensor_model != SensorModel::linear) {
    return "sensor_model must be \"linear\" with engine \"lanes\", got \"enki\"";
  }
  return "";
}

bool LaneSimulator::available(LaneIsa isa) noexcept { return isa == LaneIsa::best || runs(isa); }

const char* LaneSimulator::name(LaneIsa isa) noexcept {
  const LaneIsa r = resolve(isa);
  if (r == LaneIsa::avx512) return "avx512";
  if (r == LaneIsa::avx2) return "avx2";
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
  return "sse2";
#else
  return "baseline";
#endif
}

std::size_t LaneSimulator::width(LaneIsa isa) noexcept {
  switch (resolve(isa)) {
    case LaneIsa::avx512:
      return lanes_detail::width_avx512();
    case LaneIsa::avx2:
      return lanes_detail::width_avx2();
    default:
      return lanes_detail::width_sse2();
  }
}

LaneSimulator::LaneSimulator(const SimConfig& config, std::size_t robots)
    : config_(config), robots_(robots), placer_(config, robots) {
  const std::string why = unsupported(config);
  if (!why.empty()) throw std::invalid_argument(why);
  scratch_.resize(robots * lanes_detail::kScratchPerRobot);
  constants_ = std::make_unique<const Constants>(constants(config_));
  isa_ = isa_from_environment();
}

LaneSimulator::~LaneSimulator() = default;
LaneSimulator::LaneSimulator(LaneSimulator&&) noexcept = default;
LaneSimulator& LaneSimulator::operator=(LaneSimulator&&) noexcept = default;

LaneIsa LaneSimulator::isa_from_environment() {
  const char* value = std::getenv("NOISEBENCH_LANES_ISA");
  if (value == nullptr || *value == '\0') return LaneIsa::best;
  const std::string v = value;
  LaneIsa isa = LaneIsa::best;
  if (v == "sse2") {
    isa = LaneIsa::sse2;
  } else if (v == "avx2") {
    isa = LaneIsa::avx2;
  } else if (v == "avx512") {
    isa = LaneIsa::avx512;
  } else if (v != "best") {
    throw std::invalid_argument("NOISEBENCH_LANES_ISA must be best, sse2, avx2 or avx512, got '" + v + "'");
  }
  if (!available(isa)) throw std::invalid_argument("NOISEBENCH_LANES_ISA: this processor does not run " + v);
  return isa;
}

void LaneSimulator::use(LaneIsa isa) {
  if (!available(isa)) {
    throw std::invalid_argument(std::string("engine lanes: this processor does not run ") + name(isa));
  }
  isa_ = isa;
}

void LaneSimulator::run(std::span<const LaneDriver> drivers, std::span<const std::uint64_t> seeds, int steps,
                        double initial_output, std::span<FitnessTerms> out) {
  const std::size_t episodes = seeds.size(), n = robots_;
  if (drivers.size() < episodes * n || out.size() < episodes * n) {
    throw std::invalid_argument("khepera: LaneSimulator::run needs one driver and one output per robot and episode");
  }
  if (episodes == 0) return;
  if (steps < 1) throw std::invalid_argument("khepera: steps must be >= 1");
  const std::size_t lanes = (episodes + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
  poses_.assign(4 * n * lanes, 0.0f);
  weights_.assign(n * kWeights * lanes, 0.0f);
  braitenberg_.assign(n * lanes, 0.0f);
  streams_.assign(4 * lanes, 0);
  sums_.assign(n * kSums * lanes, 0.0f);
  for (std::size_t lane = 0; lane < lanes; ++lane) {
    // Lanes past the last episode repeat it; their results are dropped.
    const std::size_t e = std::min(lane, episodes - 1);
    Rng rng(seeds[e]);
    placer_.place_randomly(rng);
    for (std::size_t i = 0; i < n; ++i) {
      const Pose p = placer_.pose(i);
      poses_[(0 * n + i) * lanes + lane] = static_cast<float>(p.position.x);
      poses_[(1 * n + i) * lanes + lane] = static_cast<float>(p.position.y);
      poses_[(2 * n + i) * lanes + lane] = static_cast<float>(std::cos(p.heading));
      poses_[(3 * n + i) * lanes + lane] = static_cast<float>(std::sin(p.heading));
      const LaneDriver& d = drivers[e * n + i];
      if (d.weights == nullptr) {
        braitenberg_[i * lanes + lane] = 1.0f;
      } else {
        for (std::size_t w = 0; w < kWeights; ++w) {
          // Finite doubles beyond the float range saturate (a weight of
          // 1e39 would round to infinity).
          const double limit = std::numeric_limits<float>::max();
          weights_[(i * kWeights + w) * lanes + lane] = static_cast<float>(std::clamp(d.weights[w], -limit, limit));
        }
      }
    }
    // The stream of the step loop, from the episode's own generator after
    // the placement; xoshiro128+ needs a state that is not all zero.
    const std::uint64_t a = mix(rng.next_u64()), b = mix(rng.next_u64());
    std::uint32_t words[4] = {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32),
                              static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32)};
    if ((words[0] | words[1] | words[2] | words[3]) == 0) words[0] = 1;
    for (std::size_t q = 0; q < 4; ++q) streams_[q * lanes + lane] = words[q];
  }
  Job job;
  job.k = constants_.get();
  job.robots = n;
  job.lanes = lanes;
  job.steps = steps;
  job.initial_output = static_cast<float>(initial_output);
  job.poses = poses_.data();
  job.weights = weights_.data();
  job.vehicle = braitenberg_.data();
  job.streams = streams_.data();
  job.sums = sums_.data();
  job.scratch = scratch_.data();
  job.scratch_bytes = scratch_.size();
  switch (resolve(isa_)) {
    case LaneIsa::avx512:
      lanes_detail::run_avx512(job);
      break;
    case LaneIsa::avx2:
      lanes_detail::run_avx2(job);
      break;
    default:
      lanes_detail::run_sse2(job);
      break;
  }
  const double count = steps;
  for (std::size_t e = 0; e < episodes; ++e) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto sum = [&](std::size_t s) { return static_cast<double>(sums_[(i * kSums + s) * lanes + e]); };
      FitnessTerms f;
      f.speed = sum(0) / count;
      f.turn = sum(1) / count;
      double most = 0.0;
      for (std::size_t s = 0; s < kSensors; ++s) most = std::max(most, sum(3 + s));
      f.proximity = most / count;
      f.fitness = config_.fitness == FitnessVariant::episode ? f.speed * (1.0 - std::sqrt(f.turn)) * (1.0 - f.proximity)
                                                             : sum(2) / count;
      out[e * n + i] = f;
    }
  }
  episodes_ += episodes;
}

}  // namespace noisebench::khepera
