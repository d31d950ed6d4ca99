#include <noisebench/khepera/simulator.hpp>

#include "act.hpp"

#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace noisebench::khepera {

namespace {

// Shortest text that reads back as the same double ("0.028", not "0.028000").
std::string show(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

[[noreturn]] void fail(const std::string& field, const std::string& rule, double value) {
  throw std::invalid_argument(field + " must " + rule + ", got " + show(value));
}

// (cos a, sin a). The angles turned per sub-step are small (at most
// 2 v_max (1 + slip) dt / wheel_base ~ 0.11 rad with the defaults, half that
// for the half turns), where the series below is within two units in the
// last place and several times cheaper than the library calls; larger angles
// (unusual parameters) take the library.
inline Vec2 turn_vector(double a) noexcept {
  if (std::abs(a) >= 0.25) return {std::cos(a), std::sin(a)};
  const double a2 = a * a, a4 = a2 * a2, a8 = a4 * a4;
  // Estrin's scheme (pairs of terms, then powers a^4 and a^8): a shorter
  // chain of dependent operations than Horner's, on the simulator's critical
  // path. Reciprocal constants, as a division by 24.0 is not turned into a
  // multiplication without -ffast-math. Truncation errors below a^14 / 14!
  // and a^13 / 13!: < 1e-17 for |a| < 0.25.
  constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320, c10 = -1.0 / 3628800,
                   c12 = 1.0 / 479001600;
  constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880, s11 = -1.0 / 39916800;
  const double c = (1.0 + c2 * a2) + a4 * (c4 + c6 * a2) + a8 * ((c8 + c10 * a2) + a4 * c12);
  const double s = a * ((1.0 + s3 * a2) + a4 * (s5 + s7 * a2) + a8 * (s9 + s11 * a2));
  return {c, s};
}

// The rotation r^n (n >= 1), by squaring.
inline Vec2 power(Vec2 r, int n) noexcept {
  Vec2 out = r;
  bool first = true;
  for (; n > 0; n >>= 1) {
    if (n & 1) {
      out = first ? r : rotate(out, r);
      first = false;
    }
    if (n > 1) r = rotate(r, r);
  }
  return out;
}

// A command component clamped to [-1, 1]; NaN (a broken custom controller)
// stops the wheel rather than poisoning the poses.
inline double clamp_unit(double x) noexcept {
  if (std::isnan(x)) return 0.0;
  return std::clamp(x, -1.0, 1.0);
}

// A motor's speed over one control step under the acceleration model: it
// moves from `from` towards `target` at `ramp` per step (both in fractions
// of v_max; ramp = wheel_acceleration control_period / v_max) along a linear
// ramp, exactly as in continuous time. Updates `from` to the speed at the
// end of the step and returns the mean over the step (the distance the
// wheel rolls divided by the period, what its encoder would measure).
inline double ramp_towards(double& from, double target, double ramp, double inv_ramp) noexcept {
  const double d = target - from;
  // The share of the step spent ramping, when the target is reached within
  // it (a multiplication: this is on the step's chain of dependent operations).
  const double share = std::abs(d) * inv_ramp;
  if (share <= 1.0) {
    // Reached after that share of the step, then held: the mean is the
    // target less half the change times the share.
    from = target;
    return target - 0.5 * d * share;
  }
  const double change = d > 0.0 ? ramp : -ramp;
  const double mean = from + 0.5 * change;
  from += change;
  return mean;
}

// A speed as the fitness counts it: its magnitude at most v_max (slip may
// push the ground speed a little past it; the score stays in [0, 1]).
inline double scored(double v) noexcept { return std::clamp(v, -1.0, 1.0); }

// The stream's 64-bit draws as a uniform random bit generator, for
// Boost.Random's ziggurat normal distribution: one draw per deviate in
// almost every case, several times cheaper than Rng::normal()'s polar method,
// and stateless (no cached second deviate), so each reading's noise depends
// only on the stream's position. `first` is handed out before the stream's
// next draws.
struct Replay {
  using result_type = std::uint64_t;
  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type{0}; }
  result_type operator()() noexcept {
    if (!used) {
      used = true;
      return first;
    }
    return rng.next_u64();
  }
  std::uint64_t first;
  bool used;
  Rng& rng;
};

inline double standard_normal(Rng& rng) noexcept {
  // Boost's ziggurat accepts its first candidate in about 97% of the draws;
  // that case is written out here with Boost's own arithmetic for a 64-bit
  // generator (generate_int_float_pair<double, 8>: the low 8 bits pick the
  // layer and the sign, bits 8..63 with bit 11 cleared make the uniform;
  // then normal_distribution's `* sigma + mean` with sigma 1, mean 0). Any
  // other case replays the same 64 bits to Boost itself, so every deviate
  // and every draw of the stream are Boost's (KheperaMotors.
  // InstantModelIsBitIdenticalToEarlierReleases compares with the previous
  // simulator, which calls Boost for every deviate).
  const std::uint64_t u = rng.next_u64();
  const double* const table_x = boost::random::detail::normal_table<double>::table_x;
  const int bucket = static_cast<int>(u & 0xff);
  const double r = static_cast<double>((u & ~(std::uint64_t{1} << 11)) >> 8) * (1.0 / 72057594037927936.0);  // 2^56
  const int sign = (bucket & 1) * 2 - 1;
  const int i = bucket >> 1;
  const double x = r * table_x[i];
  if (x < table_x[i + 1]) return x * sign * 1.0 + 0.0;
  Replay replay{u, false, rng};
  return boost::random::normal_distribution<double>()(replay);
}

const SimConfig& checked(const SimConfig& config) {
  Simulator::validate(config);
  return config;
}

// Every wall index, for push_out_of_walls over all walls.
constexpr std::array<std::uint8_t, Arena::kMaxWalls> kAllWalls{0, 1, 2, 3, 4, 5, 6, 7};

// Attempts per robot before place_randomly gives up; with at most
// kMaxPacking of the area covered a robot needs a handful on average.
constexpr int kMaxPlacementAttempts = 100000;

}  // namespace

void Simulator::validate(const SimConfig& c) {
  // Written as !(x > lo) so that NaN fails too.
  if (!(c.arena_size > 0.0)) fail("arena_size", "be > 0", c.arena_size);
  if (!(c.arena_corner >= 0.0 && c.arena_corner < 0.5 * c.arena_size)) {
    fail("arena_corner", "be in [0, arena_size / 2)", c.arena_corner);
  }
  if (!(c.robot_radius > 0.0)) fail("robot_radius", "be > 0", c.robot_radius);
  if (!(c.wheel_base > 0.0)) fail("wheel_base", "be > 0", c.wheel_base);
  if (!(c.v_max > 0.0)) fail("v_max", "be > 0", c.v_max);
  if (!(c.control_period > 0.0)) fail("control_period", "be > 0", c.control_period);
  if (c.substeps < 1) fail("substeps", "be >= 1", c.substeps);
  if (!(c.slip >= 0.0 && c.slip < 1.0)) fail("slip", "be in [0, 1)", c.slip);
  if (!(c.wheel_acceleration > 0.0)) fail("wheel_acceleration", "be > 0", c.wheel_acceleration);
  if (!(c.sensor_range > 0.0)) fail("sensor_range", "be > 0", c.sensor_range);
  if (!(c.sensor_noise >= 0.0)) fail("sensor_noise", "be >= 0", c.sensor_noise);
  if (!(c.wall_clearance >= 0.0)) fail("wall_clearance", "be >= 0", c.wall_clearance);
  if (!(c.enki.range > 0.0)) fail("enki_range", "be > 0", c.enki.range);
  if (!(c.enki.ray_angle_deg >= 0.0 && c.enki.ray_angle_deg < 90.0)) {
    fail("enki_ray_angle", "be in [0, 90)", c.enki.ray_angle_deg);
  }
  if (!(c.enki.m > 0.0)) fail("enki_m", "be > 0", c.enki.m);
  if (!std::isfinite(c.enki.x0)) fail("enki_x0", "be finite", c.enki.x0);
  // c > x0^2 keeps the falloff's denominator (x - x0)^2 + c - x0^2 positive.
  if (!(c.enki.c > c.enki.x0 * c.enki.x0)) fail("enki_c", "be > enki_x0^2", c.enki.c);
  if (!(c.enki.noise >= 0.0)) fail("enki_noise", "be >= 0", c.enki.noise);
  const Arena arena(c.arena_size, c.arena_corner);
  if (!(arena.inner_area(c.robot_radius + c.wall_clearance) > 0.0)) {
    fail("robot_radius", "leave room for a robot (2 (robot_radius + wall_clearance) < arena_size)", c.robot_radius);
  }
}

std::size_t Simulator::max_robots(const SimConfig& c) {
  validate(c);
  const Arena arena(c.arena_size, c.arena_corner);
  const double area = arena.inner_area(c.robot_radius + c.wall_clearance);
  const double disc = std::numbers::pi * c.robot_radius * c.robot_radius;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(kMaxPacking * area / disc)));
}

Simulator::Simulator(const SimConfig& config, std::size_t robots)
    : config_(checked(config)), arena_(config.arena_size, config.arena_corner) {
  const bool enki = config_.sensor_model == SensorModel::enki;
  rays_per_sensor_ = enki ? 3 : 1;
  range_ = enki ? config_.enki.range : config_.sensor_range;
  const double spread = config_.enki.ray_angle_deg;
  double mount_radius = 0.0;
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    mount_radius = std::max(mount_radius, norm(kSensorLayout[s].position));
    for (int k = 0; k < rays_per_sensor_; ++k) {
      const double offset = enki ? (k - 1) * spread : 0.0;
      const double a = (kSensorLayout[s].heading_deg + offset) * std::numbers::pi / 180.0;
      ray_dirs_[s * rays_per_sensor_ + k] = {std::cos(a), std::sin(a)};
    }
  }
  reach_ = mount_radius + range_;
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    mount_x_[s] = kSensorLayout[s].position.x;
    mount_y_[s] = kSensorLayout[s].position.y;
    const double a = kSensorLayout[s].heading_deg * std::numbers::pi / 180.0;
    ray_x_[s] = std::cos(a);
    ray_y_[s] = std::sin(a);
  }
  inv_range_ = 1.0 / range_;
  const auto walls = arena_.walls();
  for (std::size_t w = 0; w < Arena::kMaxWalls; ++w) {
    // Unused slots: a line no robot is ever near.
    const bool used = w < walls.size();
    wall_nx_[w] = used ? walls[w].normal.x : 0.0;
    wall_ny_[w] = used ? walls[w].normal.y : 0.0;
    wall_offset_[w] = used ? walls[w].offset : -1e300;
  }
  // A robot travels at most v_max (1 + slip) control_period in a step and is
  // pushed back by walls by no more than that: twice it, plus a margin.
  wall_slack_ = 2.0 * config_.v_max * (1.0 + config_.slip) * config_.control_period + 1e-3;
  ramp_ = config_.wheel_acceleration * config_.control_period / config_.v_max;
  inv_ramp_ = 1.0 / ramp_;
  dt_ = config_.control_period / config_.substeps;
  // Half a sub-step's turn per unit of wheel speed difference.
  half_turn_rate_ = 0.5 * dt_ / config_.wheel_base;
  near_ = config_.robot_radius + wall_slack_;
  enki_raw0_ = config_.enki.m * (config_.enki.c - config_.enki.x0 * config_.enki.x0) / config_.enki.c;
  set_robot_count(robots);
}

void Simulator::set_robot_count(std::size_t robots) {
  if (robots < 1) fail("robots", "be >= 1", 0.0);
  const std::size_t most = max_robots(config_);
  if (robots > most) {
    fail("robots", "be at most " + std::to_string(most) + " for this arena and robot_radius",
         static_cast<double>(robots));
  }
  Body centre;
  centre.position = {0.5 * config_.arena_size, 0.5 * config_.arena_size};
  bodies_.assign(robots, centre);
  kinds_.assign(robots, Kind::other);
  steps_ = 0;
}

Pose Simulator::pose(std::size_t i) const noexcept {
  const Body& b = bodies_[i];
  return {b.position, std::atan2(b.heading.y, b.heading.x)};
}

void Simulator::set_pose(std::size_t i, const Pose& pose) noexcept {
  bodies_[i].position = pose.position;
  bodies_[i].heading = {std::cos(pose.heading), std::sin(pose.heading)};
}

void Simulator::place_randomly(Rng& rng) {
  const double r = config_.robot_radius;
  const double margin = r + config_.wall_clearance;
  const double lo = margin, hi = config_.arena_size - margin;
  const double min_d2 = 4.0 * r * r;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    bool placed = false;
    for (int attempt = 0; attempt < kMaxPlacementAttempts && !placed; ++attempt) {
      const Vec2 p{rng.uniform(lo, hi), rng.uniform(lo, hi)};
      // The square [lo, hi]^2 already keeps the margin from the four sides;
      // the clearance test rejects the corner blocks.
      if (arena_.clearance(p) < margin) continue;
      placed = true;
      for (std::size_t j = 0; j < i && placed; ++j) {
        const Vec2 d = p - bodies_[j].position;
        placed = dot(d, d) >= min_d2;
      }
      if (placed) b.position = p;
    }
    if (!placed) {
      throw std::runtime_error("khepera: could not place robot " + std::to_string(i) + " of " +
                               std::to_string(bodies_.size()) + " in the arena");
    }
    const double heading = rng.uniform(0.0, 2.0 * std::numbers::pi);
    b.heading = {std::cos(heading), std::sin(heading)};
    b.readings.fill(0.0);
    b.command = {};
    b.motor = {};
    b.actual = {};
  }
}

void Simulator::set_motor_speed(std::size_t i, WheelCommand speed) noexcept {
  bodies_[i].motor = {clamp_unit(speed.left), clamp_unit(speed.right)};
}

double Simulator::response(double distance) const noexcept {
  if (!(distance < range_)) return 0.0;
  if (config_.sensor_model == SensorModel::linear) return 1.0 - distance * inv_range_;
  // raw(x) / raw(0) with x in cm simplifies to c / (x^2 - 2 x0 x + c).
  const double x = 100.0 * distance;
  const EnkiSensor& e = config_.enki;
  return e.c / (x * x - 2.0 * e.x0 * x + e.c);
}

void Simulator::wall_distances(Body& b) const noexcept {
  // All kMaxWalls slots (unused ones are far away): a fixed-length loop the
  // compiler vectorises.
  const double px = b.position.x, py = b.position.y;
  for (std::size_t w = 0; w < Arena::kMaxWalls; ++w) {
    b.wall_distance[w] = wall_nx_[w] * px + wall_ny_[w] * py - wall_offset_[w];
  }
  // The nearest line, as a tree of pairwise minima (no NaN here: positions are finite).
  const auto& d = b.wall_distance;
  b.nearest_wall = std::min(std::min(std::min(d[0], d[1]), std::min(d[2], d[3])),
                            std::min(std::min(d[4], d[5]), std::min(d[6], d[7])));
}

std::size_t Simulator::walls_within(const Body& b, double limit, std::uint8_t* out) const noexcept {
  // Most steps no wall is within the limit: one comparison.
  if (!(b.nearest_wall < limit)) return 0;
  unsigned mask = 0;
#if defined(__SSE2__)
  const __m128d l = _mm_set1_pd(limit);
  for (std::size_t w = 0; w < Arena::kMaxWalls; w += 2) {
    mask |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmplt_pd(_mm_loadu_pd(&b.wall_distance[w]), l))) << w;
  }
#else
  for (std::size_t w = 0; w < Arena::kMaxWalls; ++w) mask |= static_cast<unsigned>(b.wall_distance[w] < limit) << w;
#endif
  std::size_t count = 0;
  for (; mask != 0; mask &= mask - 1) out[count++] = static_cast<std::uint8_t>(std::countr_zero(mask));
  return count;
}

void Simulator::read_sensors(std::size_t i, SensorReadings& out) const noexcept {
  Body b = bodies_[i];
  wall_distances(b);
  sense(i, b, out);
}

bool Simulator::sense(std::size_t i, const Body& b, SensorReadings& out) const noexcept {
  const double r = config_.robot_radius;
  const auto walls = arena_.walls();

  // Only walls whose line is nearer than reach_ to the centre, and robots
  // nearer than reach_ + r, can be seen by any sensor. Most steps of a good
  // controller see nothing at all: then no ray is cast.
  std::array<std::uint8_t, Arena::kMaxWalls> seen_walls;
  const std::size_t wall_count = walls_within(b, reach_, seen_walls.data());
  const double see2 = (reach_ + r) * (reach_ + r);
  bool robot_near = false;
  for (std::size_t j = 0; j < bodies_.size() && !robot_near; ++j) {
    const Vec2 d = bodies_[j].position - b.position;
    robot_near = j != i && dot(d, d) < see2;
  }
  if (wall_count == 0 && !robot_near) {
    out.fill(0.0);
    return true;
  }

  if (rays_per_sensor_ == 1) {
    read_linear(b, seen_walls.data(), wall_count, robot_near ? i : bodies_.size(), out);
    return false;
  }

  const auto per = static_cast<std::size_t>(rays_per_sensor_);
  const std::size_t rays = kSensorCount * per;
  std::array<Vec2, kSensorCount> origin;
  std::array<Vec2, 3 * kSensorCount> dir;
  std::array<double, kSensorCount> dist;
  dist.fill(kNoHit);
  for (std::size_t s = 0; s < kSensorCount; ++s) origin[s] = b.position + rotate(kSensorLayout[s].position, b.heading);
  for (std::size_t k = 0; k < rays; ++k) dir[k] = rotate(ray_dirs_[k], b.heading);

  // Walls as half-planes: the robot is inside the convex arena, so a ray's
  // first wall is the nearest line it crosses going outwards. A ray that
  // would meet a line beyond the range is dropped before the division.
  for (std::size_t n = 0; n < wall_count; ++n) {
    const Wall& w = walls[seen_walls[n]];
    for (std::size_t s = 0; s < kSensorCount; ++s) {
      const double sd = w.signed_distance(origin[s]);
      if (sd <= 0.0) {
        dist[s] = 0.0;  // a mount on the rim may poke a hair past a touching wall
        continue;
      }
      for (std::size_t k = s * per; k < (s + 1) * per; ++k) {
        const double towards = -dot(w.normal, dir[k]);
        if (sd >= range_ * towards) continue;  // parallel, away, or out of range
        dist[s] = std::min(dist[s], sd / towards);
      }
    }
  }

  if (robot_near) {
    for (std::size_t j = 0; j < bodies_.size(); ++j) {
      if (j == i) continue;
      const Vec2 d = bodies_[j].position - b.position;
      if (dot(d, d) >= see2) continue;
      for (std::size_t s = 0; s < kSensorCount; ++s) {
        for (std::size_t k = s * per; k < (s + 1) * per; ++k) {
          dist[s] = std::min(dist[s], ray_disc_distance(origin[s], dir[k], bodies_[j].position, r));
        }
      }
    }
  }

  for (std::size_t s = 0; s < kSensorCount; ++s) out[s] = response(dist[s]);
  return false;
}

void Simulator::read_linear(const Body& b, const std::uint8_t* seen_walls, std::size_t wall_count, std::size_t self,
                            SensorReadings& out) const noexcept {
  // One ray per sensor, written as branch-free loops over the eight sensors
  // (structure of arrays) so that the compiler vectorises them: this is the
  // hot path of every evaluation with the default sensor model.
  alignas(16) std::array<double, kSensorCount> ox, oy, dx, dy, dist;
  const double px = b.position.x, py = b.position.y, hx = b.heading.x, hy = b.heading.y;
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    ox[s] = px + hx * mount_x_[s] - hy * mount_y_[s];
    oy[s] = py + hy * mount_x_[s] + hx * mount_y_[s];
    dx[s] = hx * ray_x_[s] - hy * ray_y_[s];
    dy[s] = hy * ray_x_[s] + hx * ray_y_[s];
    dist[s] = range_;  // "nothing nearer than the range": reads 0
  }
  const auto walls = arena_.walls();
  for (std::size_t n = 0; n < wall_count; ++n) {
    const Wall& w = walls[seen_walls[n]];
    const double nx = w.normal.x, ny = w.normal.y, off = w.offset;
#if defined(__SSE2__)
    // The loop below in pairs of sensors (the compiler does not vectorise it
    // itself): the same operations in the same order, so the same values.
    const __m128d vnx = _mm_set1_pd(nx), vny = _mm_set1_pd(ny), voff = _mm_set1_pd(off);
    const __m128d zero = _mm_setzero_pd(), none = _mm_set1_pd(kNoHit);
    for (std::size_t s = 0; s < kSensorCount; s += 2) {
      const __m128d sd =
          _mm_sub_pd(_mm_add_pd(_mm_mul_pd(vnx, _mm_load_pd(&ox[s])), _mm_mul_pd(vny, _mm_load_pd(&oy[s]))), voff);
      const __m128d towards =
          _mm_sub_pd(zero, _mm_add_pd(_mm_mul_pd(vnx, _mm_load_pd(&dx[s])), _mm_mul_pd(vny, _mm_load_pd(&dy[s]))));
      const __m128d q = _mm_div_pd(sd, towards);
      const __m128d ahead = _mm_cmpgt_pd(towards, zero);
      const __m128d hit = _mm_or_pd(_mm_and_pd(ahead, q), _mm_andnot_pd(ahead, none));
      const __m128d t = _mm_andnot_pd(_mm_cmple_pd(sd, zero), hit);
      // min(t, dist) returns dist unless t < dist, as std::min(dist, t).
      _mm_store_pd(&dist[s], _mm_min_pd(t, _mm_load_pd(&dist[s])));
    }
#else
    for (std::size_t s = 0; s < kSensorCount; ++s) {
      const double sd = nx * ox[s] + ny * oy[s] - off;
      const double towards = -(nx * dx[s] + ny * dy[s]);
      // A mount poking a hair past a touching wall reads contact; a ray
      // parallel to or leaving the wall's line never meets it.
      const double t = sd <= 0.0 ? 0.0 : (towards > 0.0 ? sd / towards : kNoHit);
      dist[s] = std::min(dist[s], t);
    }
#endif
  }
  if (self < bodies_.size()) {
    const double r = config_.robot_radius;
    const double see2 = (reach_ + r) * (reach_ + r);
    for (std::size_t j = 0; j < bodies_.size(); ++j) {
      if (j == self) continue;
      const Vec2 d = bodies_[j].position - b.position;
      if (dot(d, d) >= see2) continue;
      for (std::size_t s = 0; s < kSensorCount; ++s) {
        dist[s] = std::min(dist[s], ray_disc_distance({ox[s], oy[s]}, {dx[s], dy[s]}, bodies_[j].position, r));
      }
    }
  }
  // max(): range * (1 / range) may round a hair below 1; nothing seen must read exactly 0.
  for (std::size_t s = 0; s < kSensorCount; ++s) out[s] = std::max(0.0, 1.0 - dist[s] * inv_range_);
}

void Simulator::add_noise(SensorReadings& r, Rng& rng) const noexcept {
  if (config_.sensor_model == SensorModel::linear) {
    const double sigma = config_.sensor_noise;
    if (sigma <= 0.0) return;
    // Multiplicative noise leaves a zero reading at zero: no draw needed,
    // which skips most draws (most sensors see nothing most of the time).
    for (double& v : r) {
      if (v > 0.0) v = std::clamp(v * (1.0 + sigma * standard_normal(rng)), 0.0, 1.0);
    }
  } else {
    const double sigma = config_.enki.noise / enki_raw0_;
    if (sigma <= 0.0) return;
    for (double& v : r) v = std::clamp(v + sigma * standard_normal(rng), 0.0, 1.0);
  }
}

void Simulator::accumulate(Body& b, double left, double right) const noexcept {
  const double speed = 0.5 * (std::abs(left) + std::abs(right));
  const double turn = 0.5 * std::abs(left - right);
  b.sum_speed += speed;
  b.sum_turn += turn;
  for (std::size_t s = 0; s < kSensorCount; ++s) b.sum_readings[s] += b.readings[s];
  if (config_.fitness == FitnessVariant::per_step) {
    const double most = *std::max_element(b.readings.begin(), b.readings.end());
    b.sum_step_fitness += speed * (1.0 - std::sqrt(turn)) * (1.0 - most);
  }
}

void Simulator::step(std::span<Controller* const> controllers, Rng& rng) noexcept {
  if (bodies_.size() == 1) {
    step_alone(*controllers[0], rng);
  } else {
    step_together<false>(controllers, rng);
  }
}

template <bool kKnown>
[[gnu::always_inline]] inline void Simulator::step_together(std::span<Controller* const> controllers,
                                                            Rng& rng) noexcept {
  // Everyone senses the same instant before anyone moves.
  const bool linear = config_.sensor_model == SensorModel::linear;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    wall_distances(b);
    // The linear model's noise leaves zeros at zero: readings of nothing in
    // reach stay all 0.
    b.blind = sense(i, b, b.readings) && linear;
    add_noise(b.readings, rng);
  }
  const bool instant = config_.motor_model == MotorModel::instant;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    WheelCommand c;
    if constexpr (kKnown) {
      // As in step_alone_as: the same values as act() and clamp_unit.
      if (kinds_[i] == Kind::neural) {
        auto& net = static_cast<NeuralController&>(*controllers[i]);
        c = b.blind ? net.activate_blind(b.readings) : net.activate(b.readings);
      } else if (kinds_[i] == Kind::braitenberg) {
        const auto& vehicle = static_cast<const BraitenbergController&>(*controllers[i]);
        c = b.blind ? vehicle.respond_blind() : vehicle.respond(b.readings);
      } else {
        c = controllers[i]->act(b.readings);
      }
    } else {
      c = controllers[i]->act(b.readings);
    }
    b.command = {clamp_unit(c.left), clamp_unit(c.right)};
    // The instant model scores the commands, as earlier releases did.
    if (instant) accumulate(b, b.command.left, b.command.right);
  }
  ++steps_;
  move(rng, true);
  // Otherwise the speeds the wheels actually had over the step.
  if (!instant) {
    for (Body& b : bodies_) accumulate(b, scored(b.actual.left), scored(b.actual.right));
  }
}

Simulator::Kind Simulator::kind_of(const Controller& controller) noexcept {
  // Exact types: a class derived from them keeps the virtual call.
  const std::type_info& type = typeid(controller);
  if (type == typeid(NeuralController)) return Kind::neural;
  if (type == typeid(BraitenbergController)) return Kind::braitenberg;
  return Kind::other;
}

void Simulator::step_alone(Controller& controller, Rng& rng) noexcept {
  // The learner without the virtual call, so that its arithmetic joins the step's.
  if (kind_of(controller) == Kind::neural) {
    step_alone_as(static_cast<NeuralController&>(controller), rng);
  } else {
    step_alone_as(controller, rng);
  }
}

template <class C>
[[gnu::always_inline]] inline void Simulator::step_alone_as(C& controller, Rng& rng) noexcept {
  // step() for one robot (scenario 1, the most frequent), the same
  // operations in the same order without the loops over other robots.
  Body& b = bodies_[0];
  if (b.position == bound_at_ && wall_bound_ >= reach_) {
    // Still at the pose the bound was made for, and no wall can be in reach:
    // the culling below reads only nearest_wall, for which the bound will do.
    b.nearest_wall = wall_bound_;
  } else {
    wall_distances(b);
  }
  bool blind = false;  // every reading 0
  if (b.nearest_wall < reach_) {
    if (rays_per_sensor_ == 1) {
      // sense() without other robots: the walls within reach, then the rays.
      std::array<std::uint8_t, Arena::kMaxWalls> seen_walls;
      const std::size_t wall_count = walls_within(b, reach_, seen_walls.data());
      read_linear(b, seen_walls.data(), wall_count, 1, b.readings);
    } else {
      sense(0, b, b.readings);
    }
    add_noise(b.readings, rng);
  } else {
    // Nothing in sight (sense() would find no wall within reach): zeros,
    // which the linear model's multiplicative noise leaves at zero without a draw.
    b.readings.fill(0.0);
    blind = config_.sensor_model == SensorModel::linear;
    if (!blind) add_noise(b.readings, rng);
  }
  if constexpr (std::is_same_v<C, NeuralController>) {
    // 2 y - 1 with y in [0, 1] is already in [-1, 1], where clamp_unit
    // changes nothing: only NaN (from NaN weights) needs it.
    const WheelCommand c = blind ? controller.activate_blind(b.readings) : controller.activate(b.readings);
    b.command = c;
    if (std::isnan(c.left) || std::isnan(c.right)) [[unlikely]]
      b.command = {clamp_unit(c.left), clamp_unit(c.right)};
  } else {
    const WheelCommand c = controller.act(b.readings);
    b.command = {clamp_unit(c.left), clamp_unit(c.right)};
  }
  const bool instant = config_.motor_model == MotorModel::instant;
  if (instant) accumulate(b, b.command.left, b.command.right);
  ++steps_;
  drive_wheels(b, rng, true);
  b.free = b.near_count == 0;
  if (b.free) {
    // A lower bound on the nearest wall's distance after the step: the robot
    // moved by |advance U| (a unit heading times it), with a margin far above
    // rounding. While it stays beyond the sensors' reach, the next steps
    // need not compute the wall distances.
    const double moved = advance_freely(b);
    wall_bound_ = b.nearest_wall - (moved * (1.0 + 1e-9) + 1e-12);
    bound_at_ = b.position;
  } else {
    substep_alone(b);
    wall_bound_ = -kNoHit;
  }
  if (!instant) accumulate(b, scored(b.actual.left), scored(b.actual.right));
}

void Simulator::drive(std::span<const WheelCommand> commands, Rng& rng) noexcept {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i].command = {clamp_unit(commands[i].left), clamp_unit(commands[i].right)};
  }
  move(rng, false);
}

void Simulator::move(Rng& rng, bool distances_known) noexcept {
  for (Body& b : bodies_) drive_wheels(b, rng, distances_known);
  const std::size_t stepped = move_free_bodies();
  if (stepped == 0) return;
  if (bodies_.size() == 1) {
    substep_alone(bodies_[0]);
  } else {
    substep_together();
  }
}

void Simulator::drive_wheels(Body& b, Rng& rng, bool distances_known) const noexcept {
  const double dt = dt_;
  const double slip = config_.slip;
  // The wheels' mean speeds over the step, fractions of v_max.
  double mean_left = b.command.left, mean_right = b.command.right;
  if (config_.motor_model != MotorModel::instant) {
    mean_left = ramp_towards(b.motor.left, b.command.left, ramp_, inv_ramp_);
    mean_right = ramp_towards(b.motor.right, b.command.right, ramp_, inv_ramp_);
  }
  double left = mean_left * config_.v_max;
  double right = mean_right * config_.v_max;
  double slip_left = 1.0, slip_right = 1.0;
  if (slip > 0.0) {
    slip_left = rng.uniform(1.0 - slip, 1.0 + slip);
    slip_right = rng.uniform(1.0 - slip, 1.0 + slip);
    left *= slip_left;
    right *= slip_right;
  }
  b.actual = {mean_left * slip_left, mean_right * slip_right};
  b.advance = 0.5 * (left + right) * dt;
  const double half_angle = (right - left) * half_turn_rate_;
  b.half_turn = turn_vector(half_angle);
  b.turn = rotate(b.half_turn, b.half_turn);
  // Newton's step towards unit length for the heading, applied with the
  // step's last rotation: rounding cannot drift the heading's length.
  b.unit_fix = 0.5 * (3.0 - dot(b.heading, b.heading));
  if (!distances_known) wall_distances(b);
  b.near_count = static_cast<std::uint8_t>(walls_within(b, near_, b.near_walls.data()));
}

std::size_t Simulator::move_free_bodies() noexcept {
  // A robot that no wall and no other robot can reach during this step moves
  // freely: its sub-steps need no collision checks, and their sum has a closed
  // form. With q the rotation by half a sub-step's turn (angle a) and n
  // sub-steps, the midpoint headings are h q^(2k-1), k = 1..n, whose sum is
  // h q^n sin(n a) / sin(a); sin(n a) / sin(a) is the Chebyshev polynomial
  // U_(n-1)(cos a). The heading ends at h q^(2n). Two robots nearer than
  // 2 r + wall_slack_ (more than both can travel towards each other) might
  // touch and take the sub-step path.
  const double apart = 2.0 * config_.robot_radius + wall_slack_;
  const std::size_t n = bodies_.size();
  std::size_t stepped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Body& b = bodies_[i];
    b.free = b.near_count == 0;
    for (std::size_t j = 0; j < n && b.free; ++j) {
      const Vec2 d = bodies_[j].position - b.position;
      b.free = j == i || dot(d, d) >= apart * apart;
    }
    if (b.free) {
      advance_freely(b);
    } else {
      ++stepped;
    }
  }
  return stepped;
}

double Simulator::advance_freely(Body& b) const noexcept {
  const double cos_a = b.half_turn.x;
  double u;
  Vec2 qn;
  if (config_.substeps == 4) {
    // The default, unrolled: the same operations as the loops below.
    const double u2 = 2.0 * cos_a * (2.0 * cos_a) - 1.0;
    u = 2.0 * cos_a * u2 - 2.0 * cos_a;
    qn = rotate(b.turn, b.turn);  // b.turn = q^2, as power() computes it
  } else {
    double u_prev = 1.0;
    u = config_.substeps == 1 ? 1.0 : 2.0 * cos_a;  // U_0, U_1
    for (int k = 2; k < config_.substeps; ++k) {
      const double next = 2.0 * cos_a * u - u_prev;
      u_prev = u;
      u = next;
    }
    qn = power(b.half_turn, config_.substeps);
  }
  const Vec2 mid = rotate(b.heading, qn);
  b.position += mid * (b.advance * u);
  b.heading = rotate(mid, qn) * b.unit_fix;
  return std::abs(b.advance * u);
}

// Sub-steps by the midpoint rule: sub-step k advances along the heading
// half-way through its turn, h q^(2k-1), each from the last by q^2.

void Simulator::substep_alone(Body& b) noexcept {
  // Alone near a wall: each sub-step is followed by a push out of the walls
  // it may touch (adjacent walls of the octagon meet at 135 degrees, so
  // pushing out of one never pushes into another).
  const double r = config_.robot_radius;
  const auto walls = arena_.walls();
  Vec2 mid = rotate(b.heading, b.half_turn);
  if (b.near_count == 1) {
    // One wall: only the distance from it decides the pushes, so follow
    // that one number (d <- max(r, d + advance along its normal)) and add
    // the pushes to the position at the end.
    const Wall& w = walls[b.near_walls[0]];
    double d = b.wall_distance[b.near_walls[0]], pushed = 0.0;
    Vec2 travel{};
    for (int k = 0; k < config_.substeps; ++k) {
      const Vec2 move = mid * b.advance;
      travel += move;
      d += dot(w.normal, move);
      if (d < r) {
        pushed += r - d;
        d = r;
      }
      if (k + 1 < config_.substeps) mid = rotate(mid, b.turn);
    }
    b.position += travel + w.normal * pushed;
  } else {
    for (int k = 0; k < config_.substeps; ++k) {
      b.position += mid * b.advance;
      push_out_of_walls(b, b.near_walls.data(), b.near_count);
      if (k + 1 < config_.substeps) mid = rotate(mid, b.turn);
    }
  }
  b.heading = rotate(mid, b.half_turn) * b.unit_fix;
}

void Simulator::substep_together() noexcept {
  for (Body& b : bodies_) b.mid = rotate(b.heading, b.half_turn);
  bool all_walls = false;
  for (int k = 0; k < config_.substeps; ++k) {
    for (Body& b : bodies_) {
      if (b.free) continue;
      b.position += b.mid * b.advance;
      if (k + 1 < config_.substeps) b.mid = rotate(b.mid, b.turn);
    }
    all_walls = resolve(all_walls);
  }
  for (Body& b : bodies_) {
    if (!b.free) b.heading = rotate(b.mid, b.half_turn) * b.unit_fix;
  }
}

void Simulator::push_out_of_walls(Body& b, const std::uint8_t* which, std::size_t count) const noexcept {
  const double r = config_.robot_radius;
  const auto walls = arena_.walls();
  for (std::size_t k = 0; k < count; ++k) {
    const Wall& w = walls[which[k]];
    const double sd = w.signed_distance(b.position);
    if (sd < r) b.position += w.normal * (r - sd);
  }
}

void Simulator::resolve_collisions() noexcept { resolve(true); }

bool Simulator::resolve(bool all_walls) noexcept {
  const std::size_t n = bodies_.size();
  if (n == 1 && !all_walls) {
    // Alone: only the walls, and only those near enough to be touched.
    push_out_of_walls(bodies_[0], bodies_[0].near_walls.data(), bodies_[0].near_count);
    return false;
  }
  for (int iteration = 0; iteration < kCollisionIterations; ++iteration) {
    const bool pushed = push_robots_apart();
    // A robot pushed by another may travel farther than its near-wall list
    // allows for: from the first push on, check every wall.
    all_walls = all_walls || pushed;
    // Adjacent walls of the octagon meet at 135 degrees: pushing out of one
    // never pushes into its neighbour, so one pass over the walls suffices.
    for (Body& b : bodies_) {
      if (all_walls) {
        push_out_of_walls(b, kAllWalls.data(), arena_.walls().size());
      } else {
        push_out_of_walls(b, b.near_walls.data(), b.near_count);
      }
    }
    if (!pushed) break;
  }
  return all_walls;
}

bool Simulator::push_robots_apart() noexcept {
  const double min_d = 2.0 * config_.robot_radius;
  // Overlaps below ~1e-10 r are rounding, not contact: do not iterate on them.
  const double min_d2 = min_d * min_d * (1.0 - 1e-10);
  const std::size_t n = bodies_.size();
  bool pushed = false;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2 d = bodies_[j].position - bodies_[i].position;
      const double d2 = dot(d, d);
      if (d2 >= min_d2) continue;
      const double dist = std::sqrt(d2);
      const Vec2 u = dist > 0.0 ? d * (1.0 / dist) : Vec2{1.0, 0.0};
      const Vec2 half = u * (0.5 * (min_d - dist));
      bodies_[i].position -= half;
      bodies_[j].position += half;
      pushed = true;
    }
  }
  return pushed;
}

void Simulator::reset_fitness() noexcept {
  for (Body& b : bodies_) {
    b.sum_speed = b.sum_turn = b.sum_step_fitness = 0.0;
    b.sum_readings.fill(0.0);
  }
  steps_ = 0;
}

FitnessTerms Simulator::fitness(std::size_t i) const noexcept {
  if (steps_ == 0) return {};
  const Body& b = bodies_[i];
  const double n = steps_;
  FitnessTerms f;
  f.speed = b.sum_speed / n;
  f.turn = b.sum_turn / n;
  f.proximity = *std::max_element(b.sum_readings.begin(), b.sum_readings.end()) / n;
  f.fitness = config_.fitness == FitnessVariant::episode ? f.speed * (1.0 - std::sqrt(f.turn)) * (1.0 - f.proximity)
                                                         : b.sum_step_fitness / n;
  return f;
}

// Everything a step calls is inlined here (flatten): a lone robot's step is
// one long chain of dependent operations, and a call between two of its
// parts adds its own latency and passes values through memory. The other
// paths keep the calls (inlined there too, the multi-robot step grew slower).
[[gnu::flatten]] void Simulator::run_alone(NeuralController& net, int steps, Rng& rng) noexcept {
  for (int t = 0; t < steps; ++t) step_alone_as(net, rng);
}

// As run_alone, for several robots.
void Simulator::run_together(std::span<Controller* const> controllers, int steps, Rng& rng) noexcept {
  for (int t = 0; t < steps; ++t) step_together<true>(controllers, rng);
}

void Simulator::run_episode(std::span<Controller* const> controllers, int steps, Rng& rng, std::span<FitnessTerms> out,
                            StepObserver* observer) {
  if (controllers.size() < bodies_.size() || out.size() < bodies_.size()) {
    throw std::invalid_argument("khepera: run_episode needs one controller and one output per robot");
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) controllers[i]->reset();
  place_randomly(rng);
  reset_fitness();
  if (observer != nullptr) observer->on_start(*this);
  if (observer == nullptr && bodies_.size() == 1 && kind_of(*controllers[0]) == Kind::neural) {
    // The most frequent episode (scenario 1, the learner, nothing watching):
    // step() without its dispatch, so that one step's state flows into the
    // next in one function.
    run_alone(static_cast<NeuralController&>(*controllers[0]), steps, rng);
  } else if (observer == nullptr && bodies_.size() > 1) {
    // Several robots, nothing watching (scenarios 2 and 3): the same, with
    // each controller's kind looked up once per episode.
    for (std::size_t i = 0; i < bodies_.size(); ++i) kinds_[i] = kind_of(*controllers[i]);
    run_together(controllers, steps, rng);
  } else {
    for (int t = 0; t < steps; ++t) {
      step(controllers, rng);
      if (observer != nullptr) observer->on_step(*this, t);
    }
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) out[i] = fitness(i);
  ++episodes_;
}

}  // namespace noisebench::khepera
