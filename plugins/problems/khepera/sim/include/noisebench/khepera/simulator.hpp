/// @file simulator.hpp
/// A light 2-D kinematic simulator of Khepera I robots in a small arena.
///
/// This is the simulator behind the `khepera` problem (khepera/problem.hpp)
/// and its benchmark; it knows nothing about optimizers or plugins and can be
/// used on its own. docs/khepera.md specifies it in full. It follows the
/// set-up of Pugh, Zhang & Martinoli, "Particle swarm optimization for
/// unsupervised robotic learning" (IEEE Swarm Intelligence Symposium 2005),
/// who used Webots; we replace Webots by a kinematic model:
///
/// - Differential drive, one command per control step (128 ms). Each wheel's
///   speed follows its command through the motor model: by default it moves
///   towards the command at no more than `wheel_acceleration` (Webots'
///   DifferentialWheels default: full speed from rest in 1 s), so a wheel
///   needs 2 v_max / wheel_acceleration = 2 s to reverse; `MotorModel::instant`
///   keeps the wheels of earlier releases, which follow every command at once.
///   The wheel's mean speed over the step is multiplied by a factor uniform in
///   [1 - slip, 1 + slip] drawn once per control step (the paper's "10% slip
///   noise") and integrated in 4 sub-steps with the heading at each
///   sub-step's midpoint.
/// - Kinematic collisions: after each sub-step, overlapping robot pairs are
///   pushed apart along the line of centres, each by half the overlap, then
///   every robot is pushed out of any wall along the wall's normal; repeated
///   (at most kCollisionIterations times) while a pair still overlaps. Walls
///   come last, so robots never leave the arena; robots slide, never bounce.
/// - Eight infra-red proximity sensors at Webots' positions (kSensorLayout),
///   one ray each, linear response 1 at contact to 0 at 5 cm, multiplicative
///   noise (1 + 0.1 N(0,1)) clamped to [0, 1]; or, as an option, an
///   Enki-like model (three rays, rational falloff, additive noise).
/// - The fitness terms V and dV come from the speeds the wheels actually had
///   over each step (after the motor model and slip), not from the commands.
///
/// Departures from the paper (which used Webots): no body dynamics beyond the
/// wheels' acceleration limit; collisions are resolved geometrically; sensor
/// rays are ideal lines; the noise forms are our choice (docs/khepera.md says
/// where each number comes from).
///
/// One step is allocation-free: every buffer is sized by the constructor (or
/// `set_robot_count`). A Simulator is not thread-safe; use one per thread.
///
/// Example:
///   Simulator sim(SimConfig{}, 1);
///   NeuralController learner;
///   learner.set_weights(w);                       // 22 weights
///   Controller* drivers[] = {&learner};
///   FitnessTerms f[1];
///   sim.run_episode(drivers, 240, rng, f);        // f[0].fitness in [0, 1]
#pragma once

#include <noisebench/khepera/controller.hpp>
#include <noisebench/khepera/geometry.hpp>
#include <noisebench/rng.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace noisebench::khepera {

/// How a proximity reading is computed from the distance to the obstacle.
enum class SensorModel {
  linear,  ///< 1 ray, 1 - d / range, noise x (1 + sigma N(0,1)) (the default)
  enki,    ///< 3 rays, rational falloff of Enki's Khepera, additive noise
};

/// Which fitness formula (docs/khepera.md, "Fitness").
enum class FitnessVariant {
  episode,   ///< F = V (1 - sqrt(dV)) (1 - i) from episode means (the paper's)
  per_step,  ///< F_t from each step's terms, averaged over steps (Floreano & Mondada)
};

/// A sensor's mounting in the robot frame (x forward, y left).
struct SensorMount {
  Vec2 position;       ///< metres
  double heading_deg;  ///< counter-clockwise from forward
};

/// Webots' Khepera I sensor layout (docs/khepera.md, "Sensors"): six at the
/// front, two at the back.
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

/// The Enki-like sensor option (docs/khepera.md, "Sensors"). Distances in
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

/// How a wheel's speed follows its command (docs/khepera.md, "Motors").
enum class MotorModel {
  /// The speed moves towards the command at no more than wheel_acceleration
  /// (a linear ramp, exact in continuous time); the step's mean speed drives
  /// the robot and is scored. The default.
  acceleration,
  /// The wheels of earlier releases: the speed is the command, at once, and
  /// the fitness scores the commands (before slip). Bit-identical to them.
  instant,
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
  MotorModel motor_model = MotorModel::acceleration;
  double wheel_acceleration = 0.08;  ///< m/s^2, acceleration model (Webots: v_max per second)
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
/// v_l, v_r are the wheels' actual speeds over each step (MotorModel::instant:
/// the commands), each magnitude capped at v_max.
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
  /// protocol"), wheels at rest: centre uniform over the arena keeping `wall_clearance` between
  /// disc and walls and no overlap with robots placed before, heading uniform
  /// in [0, 2 pi). Throws std::runtime_error if a robot cannot be placed.
  void place_randomly(Rng& rng);

  /// Noise-free readings of robot `i` for the current poses.
  void read_sensors(std::size_t i, SensorReadings& out) const noexcept;
  /// The (noisy) readings robot `i` acted on in the last step.
  const SensorReadings& readings(std::size_t i) const noexcept { return bodies_[i].readings; }
  /// The command robot `i` gave in the last step (fractions of v_max, before slip).
  WheelCommand command(std::size_t i) const noexcept { return bodies_[i].command; }
  /// The speeds robot `i`'s wheels moved it at in the last step: their mean
  /// over the step after the motor model, times the slip factors (fractions
  /// of v_max; may exceed 1 in magnitude by the slip).
  WheelCommand wheel_speed(std::size_t i) const noexcept { return bodies_[i].actual; }
  /// The motors' speeds at the end of the last step (fractions of v_max,
  /// before slip): where the next step's ramps start. 0 after placement.
  WheelCommand motor_speed(std::size_t i) const noexcept { return bodies_[i].motor; }
  /// Sets robot `i`'s motor speeds (fractions of v_max, clamped to [-1, 1]).
  void set_motor_speed(std::size_t i, WheelCommand speed) noexcept;

  /// One control step: every robot senses (with noise), its controller acts,
  /// the fitness terms accumulate, then `drive`. `controllers[i]` drives
  /// robot i; the span must hold robot_count() non-null pointers.
  void step(std::span<Controller* const> controllers, Rng& rng) noexcept;

  /// Moves every robot for one control step with the given commands
  /// (fractions of v_max, clamped to [-1, 1]), motor model, slip and
  /// collisions included.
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
    WheelCommand motor;        // motor speeds at the end of the last step (acceleration model)
    WheelCommand actual;       // mean speeds over the last step, after slip
    Vec2 half_turn{1.0, 0.0};  // rotation by half a sub-step's turn
    Vec2 turn{1.0, 0.0};       // by a whole sub-step's turn
    Vec2 mid{1.0, 0.0};        // heading at the current sub-step's midpoint
    double unit_fix = 1.0;     // restores the heading's unit length
    double advance = 0.0;      // distance per sub-step
    // Walls this robot may touch during the current control step.
    std::array<std::uint8_t, Arena::kMaxWalls> near_walls{};
    std::uint8_t near_count = 0;
    bool free = false;   // out of every other body's and wall's reach this step
    bool blind = false;  // this step's readings are all 0 and noise left them so
    // Signed distance of the centre from each wall's line, at the last sensing.
    std::array<double, Arena::kMaxWalls> wall_distance{};
    double nearest_wall = 0.0;  // their minimum
    // Fitness accumulators.
    double sum_speed = 0.0, sum_turn = 0.0, sum_step_fitness = 0.0;
    SensorReadings sum_readings{};
  };

  double response(double distance) const noexcept;
  void add_noise(SensorReadings& r, Rng& rng) const noexcept;
  // Adds one step's terms, from the wheel speeds (left, right) in fractions of v_max.
  void accumulate(Body& b, double left, double right) const noexcept;
  void read_linear(const Body& b, const std::uint8_t* seen_walls, std::size_t wall_count, std::size_t self,
                   SensorReadings& out) const noexcept;
  void wall_distances(Body& b) const noexcept;
  // Writes the indices of the walls nearer than `limit` (by wall_distance) to
  // `out`, in increasing order; returns their number.
  std::size_t walls_within(const Body& b, double limit, std::uint8_t* out) const noexcept;
  // Returns true when nothing is in reach (`out` all 0, no ray cast).
  bool sense(std::size_t i, const Body& b, SensorReadings& out) const noexcept;
  // One control step with each body's command; distances_known: wall_distance
  // is up to date for the current poses. The phases below, in this order.
  void move(Rng& rng, bool distances_known) noexcept;
  // step() for a lone robot; step_alone_as with C = NeuralController calls
  // the network without the virtual call (sim/src/neural.hpp).
  void step_alone(Controller& controller, Rng& rng) noexcept;
  template <class C>
  void step_alone_as(C& controller, Rng& rng) noexcept;
  // `steps` steps of step_alone_as, in one function.
  void run_alone(NeuralController& net, int steps, Rng& rng) noexcept;
  // step() for several robots; kKnown: the controllers' kinds_ are set, and
  // the learner and the Braitenberg vehicle are called without the virtual call.
  template <bool kKnown>
  void step_together(std::span<Controller* const> controllers, Rng& rng) noexcept;
  // `steps` steps of step_together<true>, in one function.
  void run_together(std::span<Controller* const> controllers, int steps, Rng& rng) noexcept;
  // The motor model and slip: the body's speeds, advance and turn for this
  // step, and the walls it may touch.
  void drive_wheels(Body& b, Rng& rng, bool distances_known) const noexcept;
  // Moves every body out of reach of walls and robots in one closed-form
  // step (advance_freely); returns how many are not (they take the sub-step path).
  std::size_t move_free_bodies() noexcept;
  // Returns the distance moved (to rounding).
  double advance_freely(Body& b) const noexcept;
  // The sub-steps of a lone robot near walls, and of robots that may touch.
  void substep_alone(Body& b) noexcept;
  void substep_together() noexcept;
  // Collision resolution after a sub-step; all_walls: check every wall, not
  // only each body's near ones. Returns whether all walls must be checked
  // from now on.
  bool resolve(bool all_walls) noexcept;
  // One pass of pushing overlapping robot pairs apart; true if any was.
  bool push_robots_apart() noexcept;
  // Pushes `b` out of the walls listed in `which` (indices into the arena's walls).
  void push_out_of_walls(Body& b, const std::uint8_t* which, std::size_t count) const noexcept;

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
  double ramp_ = 1.0;        // most change of a motor speed in a step, fraction of v_max
  double inv_ramp_ = 1.0;
  double dt_ = 0.032;            // sub-step, s
  double half_turn_rate_ = 0.0;  // half a sub-step's turn per m/s of wheel speed difference
  double near_ = 0.0;            // robot_radius + wall_slack_: walls a step may touch
  // step_alone: a lower bound on the lone robot's nearest wall distance,
  // valid while its position is still bound_at_.
  double wall_bound_ = -kNoHit;
  Vec2 bound_at_{-kNoHit, -kNoHit};
  int steps_ = 0;  // since reset_fitness
  std::uint64_t episodes_ = 0;
  // Per robot, the dynamic type of its controller in this episode (run_together).
  enum class Kind : std::uint8_t { neural, braitenberg, other };
  static Kind kind_of(const Controller& controller) noexcept;
  std::vector<Kind> kinds_;
};

}  // namespace noisebench::khepera
