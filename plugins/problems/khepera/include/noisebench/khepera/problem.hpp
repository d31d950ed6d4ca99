/// @file problem.hpp
/// The `khepera` problem: learning obstacle avoidance for a Khepera robot.
///
/// A noisebench Problem on top of the simulator (simulator.hpp). A candidate
/// is the 22 weights of the learner's neural controller (order in
/// controller.hpp, NeuralController); its value is the obstacle-avoidance
/// fitness F = V (1 - sqrt(dV)) (1 - i) of one simulated episode, to be
/// maximised, in [0, 1]. Every evaluation draws new random start poses, sensor
/// noise and wheel slip from the Rng it is handed, so the problem is
/// intrinsically stochastic and has no noise-free value (docs/khepera.md; Pugh,
/// Zhang & Martinoli, SIS 2005, section on unsupervised robotic learning).
/// It is unbounded (the paper does not bound the weights) with the
/// initialisation box [-20, 20]^22.
///
/// Scenarios (parameter `scenario`):
///  1. each candidate drives one robot alone in the arena;
///  2. each candidate drives a learner next to a second robot driven by a
///     fixed controller (`obstacle_controller`: the Braitenberg vehicle, or
///     22 weights of a NeuralController), a moving obstacle; only the learner
///     is scored;
///  3. the batch is cut into consecutive groups of R = `robots` candidates,
///     each group simulated as one episode with R robots sharing the arena,
///     each robot scored on its own (the paper's "two robots learning
///     together", generalised). When the batch size is not a multiple of R the
///     last episode's spare robots drive the `obstacle_controller` (fillers)
///     and are not scored, so every candidate meets R - 1 other robots.
///  "swarm": scenario 3 (the same episodes of R = `robots` learners, a larger
///     `arena_size` allowed) that also publishes, with each batch's values, the
///     neighbourhood graph of the batch's columns (neighbourhood.hpp): columns
///     a and b are neighbours when their robots came within `comm_range` of
///     each other (centre to centre) during their shared episode
///     (`comm_at` "episode") or at its end (`comm_at` "end"), each such contact
///     lost with probability `comm_loss`; and when the same robot drove both
///     (column c is driven by robot c mod R, so a batch larger than R gives a
///     robot several particles, which it knows). docs/swarm-learning.md.
///
/// Evaluate is allocation-free: the simulator and controllers are sized when
/// the problem is built, the lanes engine's batch buffers by the largest
/// batch so far. One problem object is used by one thread at a time.
///
/// Example:
///   Khepera problem({{"scenario", 3}, {"robots", 2}});
///   Eigen::MatrixXd x = Eigen::MatrixXd::Random(22, 60) * 20;
///   Eigen::VectorXd f(60);
///   problem.evaluate(x, f, rng);   // 30 episodes of two robots
#pragma once

#include <noisebench/khepera/controller.hpp>
#include <noisebench/khepera/lanes.hpp>
#include <noisebench/khepera/simulator.hpp>
#include <noisebench/neighbourhood.hpp>
#include <noisebench/params.hpp>
#include <noisebench/problem.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace noisebench::khepera {

/// The `khepera` component's parameter schema: every number of docs/khepera.md
/// with its default (see docs/khepera.md for the list).
Schema khepera_schema();

/// The problem's settings after validation.
/// When two robots of a swarm episode count as in contact (`comm_at`).
enum class CommAt {
  episode,  ///< within comm_range at any pose of the episode (start and after each step)
  end,      ///< within comm_range at the episode's last pose
};

struct KheperaSettings {
  int scenario = 1;         ///< 1, 2, 3 (also 3 for "swarm")
  bool swarm = false;       ///< scenario "swarm": scenario 3 plus the contact graph
  double comm_range = 0.2;  ///< swarm: contact distance between robot centres, m
  CommAt comm_at = CommAt::episode;
  double comm_loss = 0.0;  ///< swarm: probability that a contact is lost
  std::size_t robots = 2;  ///< per episode in scenario 3
  int steps = 240;
  SimConfig sim;
  double init_half_width = 20.0;
  double initial_output = 0.5;  ///< neurons' previous output at the start of an episode
  /// Evaluations on the lanes engine (lanes.hpp: single precision, several
  /// episodes per vector, one stream per episode) instead of Simulator.
  bool lanes = false;
  /// Obstacle (scenario 2) and filler (scenario 3) controller: Braitenberg,
  /// or a NeuralController with `obstacle_weights`.
  bool obstacle_braitenberg = true;
  std::array<double, NeuralController::kWeightCount> obstacle_weights{};

  /// Resolves `params` against khepera_schema() (defaults filled in) and
  /// checks the rules across parameters. Throws ParameterError
  /// "khepera: <field> must <rule>, got <value>".
  static KheperaSettings from_json(const nlohmann::json& params);
};

/// The Khepera obstacle-avoidance problem (22-D, maximise, stochastic).
class Khepera final : public Problem {
 public:
  /// Dimension of a candidate.
  static constexpr int kDimension = static_cast<int>(NeuralController::kWeightCount);

  /// Builds the problem from parameters (resolved or not; missing ones take
  /// their defaults). Throws ParameterError for bad parameters.
  explicit Khepera(const nlohmann::json& params);

  ProblemInfo info() const override;

  /// One episode per candidate (scenarios 1, 2) or per R candidates
  /// (scenario 3); `out[c]` is candidate c's fitness. Throws EvaluationError
  /// when `x` does not have 22 rows, `out` has the wrong size or a weight is
  /// not finite.
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) override;

  /// Simulates the episode that evaluating `x` alone (a batch of one) would,
  /// and writes its trajectory to `path` as JSON (format: trajectory()).
  /// Throws EvaluationError when the file cannot be written.
  void record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) override;

  /// Scenario "swarm": the contact graph of the latest evaluate() batch (see
  /// the file comment) and true; other scenarios: false.
  bool neighbourhood(NeighbourhoodGraph& out) const override;

  /// The contacts at the simulator's current poses, by robot slot: a and b
  /// are connected when their centres are at most `comm_range` apart (any
  /// scenario; tests place robots by hand through simulator()).
  NeighbourhoodGraph contacts_now() const;
  /// Adds the contacts at the current poses to `g` (sized to the robots);
  /// allocation-free once g's lists have grown.
  void add_contacts(NeighbourhoodGraph& g) const;

  /// Scenario "swarm": the contacts of the latest episode by robot slot,
  /// before `comm_loss` (empty in the other scenarios).
  const NeighbourhoodGraph& last_contacts() const noexcept { return contacts_; }

  /// The simulator (tests place robots by hand through it).
  Simulator& simulator() noexcept { return sim_; }

  /// The trajectory of one evaluation of `x` as JSON:
  ///   { "format": "noisebench-khepera-trajectory", "version": 1,
  ///     "scenario", "steps", "control_period", "v_max", "robot_radius",
  ///     "wheel_base", "motor_model", "wheel_acceleration", "sensor_model", "sensor_range", "fitness_variant",
  ///     "arena": {"size", "corner", "walls": [[ax, ay, bx, by], ...]},
  ///     "sensor_layout": [{"x", "y", "heading_deg"}, ...],      (robot frame, 8)
  ///     "robots": [ { "index", "role": "candidate" | "obstacle" | "filler",
  ///                   "scored", "weights": [22] (candidate only),
  ///                   "fitness": {"fitness", "speed", "turn", "proximity"},
  ///                   "x": [steps + 1], "y": [steps + 1], "heading": [steps + 1],
  ///                   "sensors": [steps][8], "wheels": [steps][2],
  ///                   "wheel_speeds": [steps][2] } ] }
  /// Positions in m; headings in radians; entry 0 of x/y/heading is the start
  /// pose and entry t + 1 the pose after step t; sensors[t] are the noisy
  /// readings step t acted on; wheels[t] the commanded (left, right) speeds
  /// in m/s, before slip; wheel_speeds[t] the speeds the wheels moved the
  /// robot at during step t (mean over the step after the motor model, times
  /// the slip), m/s.
  nlohmann::json trajectory(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng);

  /// Episodes simulated so far (scenario 3: one per group of R candidates).
  std::uint64_t episodes() const noexcept { return sim_.episodes() + (lanes_ ? lanes_->episodes() : 0); }
  /// Robots in one episode: 1, 2, or R.
  std::size_t robots_per_episode() const noexcept { return sim_.robot_count(); }
  const KheperaSettings& settings() const noexcept { return settings_; }

 private:
  void load(std::size_t slot, const double* weights) noexcept;
  void use_filler(std::size_t slot) noexcept;
  void add_episode_edges(std::size_t first, std::size_t count, Rng& rng);

  KheperaSettings settings_;
  Simulator sim_;
  std::vector<std::unique_ptr<Controller>> obstacles_;  // per slot: scenario 2 obstacle / scenario 3 filler
  std::vector<NeuralController> learners_;              // one per robot slot
  std::vector<Controller*> drivers_;                    // what drives each robot this episode
  std::vector<FitnessTerms> terms_;
  // engine "lanes": the engine and one batch's drivers, seeds and results.
  std::unique_ptr<LaneSimulator> lanes_;
  std::vector<LaneDriver> lane_drivers_;
  std::vector<std::uint64_t> lane_seeds_;
  std::vector<FitnessTerms> lane_terms_;
  void evaluate_lanes(const CandidatesRef& x, ValuesRef out, Rng& rng);
  NeighbourhoodGraph contacts_;  // swarm: this episode's contacts, by slot
  NeighbourhoodGraph graph_;     // swarm: the latest batch's graph, by column
};

}  // namespace noisebench::khepera
