#include <noisebench/khepera/simulator.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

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

// (cos a, sin a). The angles turned per sub-step are tiny (at most
// 2 v_max dt / wheel_base ~ 0.1 rad with the defaults), where the Taylor
// series below is exact to double precision and several times cheaper than
// the library calls; larger angles (unusual parameters) take the library.
inline Vec2 turn_vector(double a) noexcept {
  if (std::abs(a) >= 0.1) return {std::cos(a), std::sin(a)};
  const double a2 = a * a;
  // Horner form with reciprocal constants (a division by 12.0 is not turned
  // into a multiplication without -ffast-math). Truncation errors below
  // a^12 / 12! and a^11 / 11!: < 1e-19 for |a| < 0.1.
  constexpr double k2 = 1.0 / 2, k12 = 1.0 / 12, k30 = 1.0 / 30, k56 = 1.0 / 56, k90 = 1.0 / 90;
  constexpr double k6 = 1.0 / 6, k20 = 1.0 / 20, k42 = 1.0 / 42, k72 = 1.0 / 72;
  const double c = 1.0 - a2 * k2 * (1.0 - a2 * k12 * (1.0 - a2 * k30 * (1.0 - a2 * k56 * (1.0 - a2 * k90))));
  const double s = a * (1.0 - a2 * k6 * (1.0 - a2 * k20 * (1.0 - a2 * k42 * (1.0 - a2 * k72))));
  return {c, s};
}

// A command component clamped to [-1, 1]; NaN (a broken custom controller)
// stops the wheel rather than poisoning the poses.
inline double clamp_unit(double x) noexcept {
  if (std::isnan(x)) return 0.0;
  return std::clamp(x, -1.0, 1.0);
}

const SimConfig& checked(const SimConfig& config) {
  Simulator::validate(config);
  return config;
}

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
    fail("robot_radius", "leave room for a robot (2 (robot_radius + wall_clearance) < arena_size)",
         c.robot_radius);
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
  // A robot travels at most v_max (1 + slip) control_period in a step and is
  // pushed back by walls by no more than that: twice it, plus a margin.
  wall_slack_ = 2.0 * config_.v_max * (1.0 + config_.slip) * config_.control_period + 1e-3;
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
  }
}

double Simulator::response(double distance) const noexcept {
  if (!(distance < range_)) return 0.0;
  if (config_.sensor_model == SensorModel::linear) return 1.0 - distance * inv_range_;
  // raw(x) / raw(0) with x in cm simplifies to c / (x^2 - 2 x0 x + c).
  const double x = 100.0 * distance;
  const EnkiSensor& e = config_.enki;
  return e.c / (x * x - 2.0 * e.x0 * x + e.c);
}

void Simulator::read_sensors(std::size_t i, SensorReadings& out) const noexcept {
  const Body& b = bodies_[i];
  const double r = config_.robot_radius;
  const auto walls = arena_.walls();

  // Only walls whose line is nearer than reach_ to the centre, and robots
  // nearer than reach_ + r, can be seen by any sensor. Most steps of a good
  // controller see nothing at all: then no ray is cast.
  std::array<std::uint8_t, Arena::kMaxWalls> seen_walls;
  std::size_t wall_count = 0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].signed_distance(b.position) < reach_) seen_walls[wall_count++] = static_cast<std::uint8_t>(w);
  }
  const double see2 = (reach_ + r) * (reach_ + r);
  bool robot_near = false;
  for (std::size_t j = 0; j < bodies_.size() && !robot_near; ++j) {
    const Vec2 d = bodies_[j].position - b.position;
    robot_near = j != i && dot(d, d) < see2;
  }
  if (wall_count == 0 && !robot_near) {
    out.fill(0.0);
    return;
  }

  if (rays_per_sensor_ == 1) {
    read_linear(b, seen_walls.data(), wall_count, robot_near ? i : bodies_.size(), out);
    return;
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
    for (std::size_t s = 0; s < kSensorCount; ++s) {
      const double sd = nx * ox[s] + ny * oy[s] - off;
      const double towards = -(nx * dx[s] + ny * dy[s]);
      // A mount poking a hair past a touching wall reads contact; a ray
      // parallel to or leaving the wall's line never meets it.
      const double t = sd <= 0.0 ? 0.0 : (towards > 0.0 ? sd / towards : kNoHit);
      dist[s] = std::min(dist[s], t);
    }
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
      if (v > 0.0) v = std::clamp(v * (1.0 + sigma * rng.normal()), 0.0, 1.0);
    }
  } else {
    const double sigma = config_.enki.noise / enki_raw0_;
    if (sigma <= 0.0) return;
    for (double& v : r) v = std::clamp(v + sigma * rng.normal(), 0.0, 1.0);
  }
}

void Simulator::accumulate(Body& b) const noexcept {
  const double speed = 0.5 * (std::abs(b.command.left) + std::abs(b.command.right));
  const double turn = 0.5 * std::abs(b.command.left - b.command.right);
  b.sum_speed += speed;
  b.sum_turn += turn;
  double most = 0.0;
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    b.sum_readings[s] += b.readings[s];
    most = std::max(most, b.readings[s]);
  }
  if (config_.fitness == FitnessVariant::per_step) b.sum_step_fitness += speed * (1.0 - std::sqrt(turn)) * (1.0 - most);
}

void Simulator::step(std::span<Controller* const> controllers, Rng& rng) noexcept {
  // Everyone senses the same instant before anyone moves.
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    read_sensors(i, bodies_[i].readings);
    add_noise(bodies_[i].readings, rng);
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    const WheelCommand c = controllers[i]->act(b.readings);
    b.command = {clamp_unit(c.left), clamp_unit(c.right)};
    accumulate(b);
  }
  ++steps_;
  move(rng);
}

void Simulator::drive(std::span<const WheelCommand> commands, Rng& rng) noexcept {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i].command = {clamp_unit(commands[i].left), clamp_unit(commands[i].right)};
  }
  move(rng);
}

void Simulator::move(Rng& rng) noexcept {
  const double dt = config_.control_period / config_.substeps;
  const double slip = config_.slip;
  for (Body& b : bodies_) {
    double left = b.command.left * config_.v_max;
    double right = b.command.right * config_.v_max;
    if (slip > 0.0) {
      left *= rng.uniform(1.0 - slip, 1.0 + slip);
      right *= rng.uniform(1.0 - slip, 1.0 + slip);
    }
    const double omega = (right - left) / config_.wheel_base;
    b.advance = 0.5 * (left + right) * dt;
    b.half_turn = turn_vector(0.5 * omega * dt);
  }
  const double near = config_.robot_radius + wall_slack_;
  for (Body& b : bodies_) {
    b.near_count = 0;
    const auto walls = arena_.walls();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].signed_distance(b.position) < near) b.near_walls[b.near_count++] = static_cast<std::uint8_t>(w);
    }
  }
  bool all_walls = false;
  for (int k = 0; k < config_.substeps; ++k) {
    for (Body& b : bodies_) {
      // Midpoint rule: advance along the heading half-way through the turn.
      const Vec2 mid = rotate(b.heading, b.half_turn);
      b.position += mid * b.advance;
      b.heading = rotate(mid, b.half_turn);
    }
    all_walls = resolve(all_walls);
  }
  // One Newton step back to unit length stops rounding drift of the heading.
  for (Body& b : bodies_) b.heading = b.heading * (0.5 * (3.0 - dot(b.heading, b.heading)));
}

void Simulator::resolve_collisions() noexcept { resolve(true); }

bool Simulator::resolve(bool all_walls) noexcept {
  const double r = config_.robot_radius;
  const double min_d = 2.0 * r;
  // Overlaps below ~1e-10 r are rounding, not contact: do not iterate on them.
  const double min_d2 = min_d * min_d * (1.0 - 1e-10);
  const std::size_t n = bodies_.size();
  const auto walls = arena_.walls();
  if (n == 1 && !all_walls) {
    // Alone: only the walls, and only those near enough to be touched.
    Body& b = bodies_[0];
    for (std::size_t k = 0; k < b.near_count; ++k) {
      const Wall& w = walls[b.near_walls[k]];
      const double sd = w.signed_distance(b.position);
      if (sd < r) b.position += w.normal * (r - sd);
    }
    return false;
  }
  for (int iteration = 0; iteration < kCollisionIterations; ++iteration) {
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
    // A robot pushed by another may travel farther than its near-wall list
    // allows for: from the first push on, check every wall.
    all_walls = all_walls || pushed;
    // Adjacent walls of the octagon meet at 135 degrees: pushing out of one
    // never pushes into its neighbour, so one pass over the walls suffices.
    for (Body& b : bodies_) {
      const std::size_t count = all_walls ? walls.size() : b.near_count;
      for (std::size_t k = 0; k < count; ++k) {
        const Wall& w = walls[all_walls ? k : b.near_walls[k]];
        const double sd = w.signed_distance(b.position);
        if (sd < r) b.position += w.normal * (r - sd);
      }
    }
    if (!pushed) break;
  }
  return all_walls;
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
  f.fitness = config_.fitness == FitnessVariant::episode
                  ? f.speed * (1.0 - std::sqrt(f.turn)) * (1.0 - f.proximity)
                  : b.sum_step_fitness / n;
  return f;
}

void Simulator::run_episode(std::span<Controller* const> controllers, int steps, Rng& rng,
                            std::span<FitnessTerms> out, StepObserver* observer) {
  if (controllers.size() < bodies_.size() || out.size() < bodies_.size()) {
    throw std::invalid_argument("khepera: run_episode needs one controller and one output per robot");
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) controllers[i]->reset();
  place_randomly(rng);
  reset_fitness();
  if (observer != nullptr) observer->on_start(*this);
  for (int t = 0; t < steps; ++t) {
    step(controllers, rng);
    if (observer != nullptr) observer->on_step(*this, t);
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) out[i] = fitness(i);
  ++episodes_;
}

}  // namespace noisebench::khepera
