/// @file controller.hpp
/// Robot controllers: what turns eight sensor readings into two wheel speeds.
///
/// The simulator (simulator.hpp) calls each robot's Controller once per
/// control step (128 ms) with the robot's eight normalised proximity readings
/// and applies the wheel speeds it returns, as fractions of v_max in [-1, 1].
/// Three controllers come with the simulator:
///
/// - NeuralController: the learner of docs/khepera.md and of Pugh, Zhang &
///   Martinoli (SIS 2005, after Floreano & Mondada): two sigmoid neurons, one
///   per wheel, each with 8 sensor weights, a bias, a recurrent (self) weight
///   and a lateral weight from the other neuron's previous output - 22 weights.
/// - BraitenbergController: the fixed obstacle avoider of scenario 2 (Webots'
///   Khepera example weights), also the filler of scenario 3.
/// - ConstantController: the same wheel speeds every step (tests, sanity
///   figures: spinning in place, driving straight).
///
/// Anything else (a hand-written policy, a controller under test) derives from
/// Controller; the simulator never looks inside.
///
/// Example:
///   NeuralController learner;
///   learner.set_weights(weights.data());   // 22 doubles, order below
#pragma once

#include <array>
#include <cstddef>

namespace noisebench::khepera {

/// Number of proximity sensors of a Khepera I.
inline constexpr std::size_t kSensorCount = 8;

/// One step's readings, in [0, 1], indexed as the sensor table of docs/khepera.md.
using SensorReadings = std::array<double, kSensorCount>;

/// Wheel speeds as fractions of v_max, each in [-1, 1].
struct WheelCommand {
  double left = 0.0;
  double right = 0.0;
};

/// A robot's policy. One instance drives one robot; the simulator calls
/// `reset` at the start of every episode and `act` once per control step.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Forgets any state from a previous episode.
  virtual void reset() noexcept {}
  /// The wheel command for this step's readings. Must not allocate.
  virtual WheelCommand act(const SensorReadings& readings) noexcept = 0;

 protected:
  Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
};

/// The 22-weight recurrent network of docs/khepera.md ("Controller").
///
///   a_L = sum_j wL_j s_j + bL + rL y_L(t-1) + lL y_R(t-1)
///   a_R = sum_j wR_j s_j + bR + rR y_R(t-1) + lR y_L(t-1)
///   y = 1 / (1 + exp(-a)),   wheel = 2 y - 1   (times v_max in the simulator)
///
/// Order of the 22 weights (the candidate vector of the `khepera` problem):
///
///   index  0..7   wL_0 .. wL_7   left neuron, sensor weights (sensor j)
///   index  8      bL             left neuron, bias
///   index  9      rL             left neuron, recurrent (its own previous output)
///   index 10      lL             left neuron, lateral (right neuron's previous output)
///   index 11..18  wR_0 .. wR_7   right neuron, sensor weights
///   index 19      bR             right neuron, bias
///   index 20      rR             right neuron, recurrent
///   index 21      lR             right neuron, lateral (left neuron's previous output)
///
/// i.e. neuron n (0 left, 1 right) owns indices 11 n .. 11 n + 10.
/// The previous outputs start at `initial_output` (0.5, our choice)
/// at every reset.
class NeuralController final : public Controller {
 public:
  /// Number of weights.
  static constexpr std::size_t kWeightCount = 22;
  /// Weights per neuron, and offsets within a neuron's block.
  static constexpr std::size_t kPerNeuron = 11;
  static constexpr std::size_t kBias = 8;
  static constexpr std::size_t kSelf = 9;
  static constexpr std::size_t kLateral = 10;

  /// All weights zero (both wheels stopped: y = 0.5).
  explicit NeuralController(double initial_output = 0.5) noexcept : initial_output_(initial_output) { reset(); }

  /// Copies 22 weights from `weights` (order above).
  void set_weights(const double* weights) noexcept;
  const std::array<double, kWeightCount>& weights() const noexcept { return weights_; }

  void reset() noexcept override { y_left_ = y_right_ = initial_output_; }
  WheelCommand act(const SensorReadings& readings) noexcept override;

 private:
  friend class Simulator;
  // act() as a plain call, for the simulator's step loops (sim/src/act.hpp);
  // activate_blind() when every reading is 0.
  template <bool kBlind>
  inline WheelCommand activate_as(const SensorReadings& readings) noexcept;
  inline WheelCommand activate(const SensorReadings& readings) noexcept;
  inline WheelCommand activate_blind(const SensorReadings& zeros) noexcept;

  std::array<double, kWeightCount> weights_{};
  // The same weights as (left, right) pairs, weight by weight: act() computes
  // both neurons' sums at once, one pair per operation.
  alignas(16) std::array<double, kWeightCount> pairs_{};
  double initial_output_;
  double y_left_ = 0.5, y_right_ = 0.5;
  bool sensors_finite_ = true;  // all 16 sensor weights finite (activate_blind)
};

/// A Braitenberg vehicle (docs/khepera.md, scenario 2):
///   wheel = clamp(sum_j W_j (1 - 2 s_j), -1, 1)
/// so that an unseen obstacle (s_j = 0) adds W_j and a touching one
/// subtracts it. Stateless.
class BraitenbergController final : public Controller {
 public:
  /// (left, right) weight per sensor 0..7: Webots' Khepera example
  /// controller, as docs/khepera.md gives it. With nothing in sight both sums are
  /// 3, so the robot drives straight at full speed.
  static constexpr std::array<double, kSensorCount> kDefaultLeft{-2, -3, -7, 7, 5, 4, -0.5, -0.5};
  static constexpr std::array<double, kSensorCount> kDefaultRight{4, 5, 7, -6, -4, -2, -0.5, -0.5};

  BraitenbergController() noexcept : BraitenbergController(kDefaultLeft, kDefaultRight) {}
  BraitenbergController(const std::array<double, kSensorCount>& left,
                        const std::array<double, kSensorCount>& right) noexcept;

  WheelCommand act(const SensorReadings& readings) noexcept override;

 private:
  friend class Simulator;
  // act() as a plain call (sim/src/act.hpp); respond_blind() when every reading is 0.
  inline WheelCommand respond(const SensorReadings& readings) const noexcept;
  WheelCommand respond_blind() const noexcept { return open_; }

  std::array<double, kSensorCount> left_;
  std::array<double, kSensorCount> right_;
  WheelCommand open_;  // the command with nothing in sight, respond() of all zeros
};

/// The same command every step, whatever the readings.
class ConstantController final : public Controller {
 public:
  constexpr ConstantController(double left, double right) noexcept : command_{left, right} {}
  WheelCommand act(const SensorReadings& /*readings*/) noexcept override { return command_; }

 private:
  WheelCommand command_;
};

}  // namespace noisebench::khepera
