/// @file previous/simulator.hpp
/// The Khepera simulator as it was before the motor model (wheels that follow
/// every command at once), kept verbatim apart from its namespace so that
/// the tests can check MotorModel::instant against it bit for bit and
/// bench_khepera can time the current simulator against it in one program.
/// Not part of the plugin.
#pragma once

#include <noisebench/khepera/controller.hpp>
#include <noisebench/khepera/geometry.hpp>
#include <noisebench/rng.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace noisebench::khepera::previous {

/// How a proximity reading is computed from the distance to the obstacle.
enum class SensorModel {
  linear,  ///< 1 ray, 1 - d / range, noise x (1 + sigma N(0,1)) (docs/khepera.md default)
  enki,    ///< 3 rays, rational falloff of Enki's Khepera, additive noise
};

/// Which fitness formula of docs/khepera.md ("Fitness").
enum class FitnessVariant {
  episode,   ///< F = V (1 - sqrt(dV)) (1 - i) from episode means (the paper's)
  per_step,  ///< F_t from each step's terms, averaged over steps (Floreano & Mondada)
};

/// A sensor's mounting in the robot frame (x forward, y left).
struct SensorMount {
  Vec2 position;       ///< metres
  double heading_deg;  ///< counter-clockwise from forward
};

/// Webots' Khepera I sensor layout (docs/khepera.md table, W): six at the front,
/// two at the back.
inline constexpr std::array<SensorMount, kSensorCount> kSensorLayout{{
    {{0.012, 0.0245}, 85.0},
    {{0.021, 0.0185}, 45.0},
    {{0.027, 0.0075}, 0.0},
    {{0.027, -0.0075}, 0.0},
    {{0.021, -0.0185}, -45.0},
    {{0.012, -0.0245}, -85.0},
    {{-0.026, -0.009}, 180.0},
    {{-0.026, 0.009}, 180.0},
}};

/// The Enki-like sensor option (docs/khepera.md, "Proximity sensors"). Distances in
/// the response are in centimetres: raw(x) = m (c - x0^2) / (x^2 - 2 x0 x + c);
/// the reading is raw(x) / raw(0) with Gaussian noise of `noise` raw units.
struct EnkiSensor {
  double range = 0.10;        ///< metres
  double ray_angle_deg = 15;  ///< side rays at -angle and +angle
  double m = 1200;
  double x0 = -0.9;
  double c = 7;
  double noise = 20;  ///< standard deviation, raw units
};

/// Every number of the simulator, with docs/khepera.md's defaults.
struct SimConfig {
  double arena_size = 1.0;        ///< side of the square, m
  double arena_corner = 0.1;      ///< legs of the corner blocks, m
  double robot_radius = 0.028;    ///< m (Webots)
  double wheel_base = 0.052;      ///< distance between the wheels, m
  double v_max = 0.08;            ///< maximum wheel speed, m/s
  double control_period = 0.128;  ///< s per control step (paper)
  int substeps = 4;               ///< integration sub-steps per control step
  double slip = 0.1;              ///< wheel speed factor uniform in [1 - slip, 1 + slip]
  SensorModel sensor_model = SensorModel::linear;
  double sensor_range = 0.05;     ///< m, linear model
  double sensor_noise = 0.1;      ///< relative standard deviation, linear model
  EnkiSensor enki;                ///< enki model
  double wall_clearance = 0.005;  ///< least gap between a new pose's disc and a wall, m
  FitnessVariant fitness = FitnessVariant::episode;
};

/// Where a robot is: centre (m) and heading (radians, counter-clockwise from +x).
struct Pose {
  Vec2 position;
  double heading = 0.0;
};

/// One robot's score over an episode and the terms it is made of.
struct FitnessTerms {
  double fitness = 0.0;    ///< F, in [0, 1]
  double speed = 0.0;      ///< V: mean (|v_l| + |v_r|) / (2 v_max)
  double turn = 0.0;       ///< dV: mean |v_l - v_r| / (2 v_max)
  double proximity = 0.0;  ///< i: largest per-sensor mean reading
};

class Simulator;

/// Watches an episode (trajectory recording). Not called on the hot path
/// unless given to run_episode.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// After the robots are placed, before the first step.
  virtual void on_start(const Simulator& sim) = 0;
  /// After step `step` (0-based): readings() and command() are those the
  /// step used, the poses those it ended with.
  virtual void on_step(const Simulator& sim, int step) = 0;
};

/// The arena and its robots.
class Simulator {
 public:
  /// Most sub-step passes of collision resolution.
  static constexpr int kCollisionIterations = 16;
  /// Largest share of the placement area the robot discs may cover, so that
  /// random placement by rejection stays cheap.
  static constexpr double kMaxPacking = 0.25;

  /// Checks `config` and sizes everything for `robots` robots (all at the
  /// arena centre, heading +x, until placed). Throws std::invalid_argument
  /// "<field> must <rule>, got <value>" for a bad number or too many robots.
  Simulator(const SimConfig& config, std::size_t robots);

  /// Throws std::invalid_argument for the first bad field of `config`.
  static void validate(const SimConfig& config);
  /// How many robots fit (see kMaxPacking); at least 1 for a valid config.
  static std::size_t max_robots(const SimConfig& config);

  const SimConfig& config() const noexcept { return config_; }
  const Arena& arena() const noexcept { return arena_; }
  std::size_t robot_count() const noexcept { return bodies_.size(); }
  /// Resizes (allocates; not for the hot path). Throws like the constructor.
  void set_robot_count(std::size_t robots);

  Pose pose(std::size_t i) const noexcept;
  void set_pose(std::size_t i, const Pose& pose) noexcept;

  /// New uniformly random poses for every robot (docs/khepera.md, "Evaluation
  /// protocol"): centre uniform over the arena keeping `wall_clearance` between
  /// disc and walls and no overlap with robots placed before, heading uniform
  /// in [0, 2 pi). Throws std::runtime_error if a robot cannot be placed.
  void place_randomly(Rng& rng);

  /// Noise-free readings of robot `i` for the current poses.
  void read_sensors(std::size_t i, SensorReadings& out) const noexcept;
  /// The (noisy) readings robot `i` acted on in the last step.
  const SensorReadings& readings(std::size_t i) const noexcept { return bodies_[i].readings; }
  /// The command robot `i` gave in the last step (fractions of v_max, before slip).
  WheelCommand command(std::size_t i) const noexcept { return bodies_[i].command; }

  /// One control step: every robot senses (with noise), its controller acts,
  /// the fitness terms accumulate, then `drive`. `controllers[i]` drives
  /// robot i; the span must hold robot_count() non-null pointers.
  void step(std::span<Controller* const> controllers, Rng& rng) noexcept;

  /// Moves every robot for one control step with the given commands
  /// (fractions of v_max, clamped to [-1, 1]), slip and collisions included.
  void drive(std::span<const WheelCommand> commands, Rng& rng) noexcept;

  /// Pushes robots apart and out of the walls (done after every sub-step).
  void resolve_collisions() noexcept;

  /// Clears the fitness accumulators.
  void reset_fitness() noexcept;
  /// Robot `i`'s fitness over the steps since reset_fitness (zeros if none).
  FitnessTerms fitness(std::size_t i) const noexcept;

  /// One evaluation: resets the controllers, places the robots randomly,
  /// runs `steps` steps and writes each robot's fitness to `out`
  /// (`out.size() >= robot_count()`). Increments episodes().
  void run_episode(std::span<Controller* const> controllers, int steps, Rng& rng, std::span<FitnessTerms> out,
                   StepObserver* observer = nullptr);

  /// Episodes run so far by this simulator.
  std::uint64_t episodes() const noexcept { return episodes_; }

 private:
  struct Body {
    Vec2 position;
    Vec2 heading{1.0, 0.0};  // unit vector (cos, sin): no trigonometry per sub-step
    SensorReadings readings{};
    WheelCommand command;
    Vec2 half_turn{1.0, 0.0};  // rotation by half a sub-step's turn
    Vec2 turn{1.0, 0.0};       // by a whole sub-step's turn
    Vec2 mid{1.0, 0.0};        // heading at the current sub-step's midpoint
    double unit_fix = 1.0;     // restores the heading's unit length
    double advance = 0.0;      // distance per sub-step
    // Walls this robot may touch during the current control step.
    std::array<std::uint8_t, Arena::kMaxWalls> near_walls{};
    std::uint8_t near_count = 0;
    bool free = false;  // out of every other body's and wall's reach this step
    // Signed distance of the centre from each wall's line, at the last sensing.
    std::array<double, Arena::kMaxWalls> wall_distance{};
    // Fitness accumulators.
    double sum_speed = 0.0, sum_turn = 0.0, sum_step_fitness = 0.0;
    SensorReadings sum_readings{};
  };

  double response(double distance) const noexcept;
  void add_noise(SensorReadings& r, Rng& rng) const noexcept;
  void accumulate(Body& b) const noexcept;
  void read_linear(const Body& b, const std::uint8_t* seen_walls, std::size_t wall_count, std::size_t self,
                   SensorReadings& out) const noexcept;
  void wall_distances(Body& b) const noexcept;
  // Writes the indices of the walls nearer than `limit` (by wall_distance) to
  // `out`, in increasing order; returns their number.
  std::size_t walls_within(const Body& b, double limit, std::uint8_t* out) const noexcept;
  void sense(std::size_t i, const Body& b, SensorReadings& out) const noexcept;
  // One control step with each body's command; distances_known: wall_distance
  // is up to date for the current poses.
  void move(Rng& rng, bool distances_known) noexcept;
  bool resolve(bool all_walls) noexcept;

  SimConfig config_;
  Arena arena_;
  std::vector<Body> bodies_;
  // Ray directions in the robot frame, rays_per_sensor_ per sensor.
  std::array<Vec2, 3 * kSensorCount> ray_dirs_{};
  // The same for the linear model's single rays, and the mounts, as arrays.
  std::array<double, kSensorCount> mount_x_{}, mount_y_{}, ray_x_{}, ray_y_{};
  // The walls' lines as arrays over all Arena::kMaxWalls slots.
  std::array<double, Arena::kMaxWalls> wall_nx_{}, wall_ny_{}, wall_offset_{};
  int rays_per_sensor_ = 1;
  double range_ = 0.05;  // of the selected model
  double inv_range_ = 20.0;
  double reach_ = 0.0;       // farthest a sensor can see from the robot centre
  double wall_slack_ = 0.0;  // more than a robot can travel in a control step
  double enki_raw0_ = 1.0;   // raw(0) of the enki model
  int steps_ = 0;            // since reset_fitness
  std::uint64_t episodes_ = 0;
};

}  // namespace noisebench::khepera::previous
