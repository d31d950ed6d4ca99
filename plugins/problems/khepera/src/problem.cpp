#include <noisebench/khepera/problem.hpp>

#include <noisebench/error.hpp>
#include <noisebench/suggest.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace noisebench::khepera {

using nlohmann::json;

namespace {

constexpr const char* kSubject = "khepera";

const char* to_string(SensorModel m) noexcept { return m == SensorModel::linear ? "linear" : "enki"; }
const char* to_string(FitnessVariant v) noexcept { return v == FitnessVariant::episode ? "episode" : "per_step"; }
const char* to_string(MotorModel m) noexcept { return m == MotorModel::acceleration ? "acceleration" : "instant"; }

[[noreturn]] void reject(const std::string& field, const std::string& rule, const json& value) {
  throw ParameterError(std::string(kSubject) + ": " + field + " must " + rule + ", got " + show_value(value));
}

std::size_t episode_robots(const KheperaSettings& s) noexcept {
  return s.scenario == 1 ? 1 : s.scenario == 2 ? 2 : s.robots;
}

/// Adds every pair of robots within comm_range of each other to a graph.
class ContactObserver final : public StepObserver {
 public:
  ContactObserver(const Khepera& problem, NeighbourhoodGraph& contacts, bool every_step)
      : problem_(problem), contacts_(contacts), every_step_(every_step) {}
  void on_start(const Simulator& /*sim*/) override {
    if (every_step_) problem_.add_contacts(contacts_);
  }
  void on_step(const Simulator& /*sim*/, int /*step*/) override {
    if (every_step_) problem_.add_contacts(contacts_);
  }

 private:
  const Khepera& problem_;
  NeighbourhoodGraph& contacts_;
  bool every_step_;
};

}  // namespace

Schema khepera_schema() {
  Schema s;
  s.add(Param::any("scenario", 1,
                   "1: one robot alone; 2: learner and a moving obstacle robot; 3: R learners share the arena; "
                   "\"swarm\": scenario 3 that also publishes who came within comm_range of whom"));
  s.add(
      Param::integer("robots", 2, "robots (candidates) per episode in scenarios 3 and swarm, R >= 2; ignored otherwise")
          .at_least(1));
  s.add(Param::number("comm_range", 0.2, "swarm: two robots are neighbours within this centre distance, m").above(0.0));
  s.add(Param::choice("comm_at", "episode", {"episode", "end"},
                      "swarm: contacts counted at every pose of the episode, or at its last pose only"));
  s.add(Param::number("comm_loss", 0.0, "swarm: probability that a contact between two robots is lost")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::integer("steps", 240, "control steps per evaluation (paper: 240, about 30 s)").at_least(1));
  s.add(Param::number("arena_size", 1.0, "side of the square arena, m").above(0.0));
  s.add(Param::number("arena_corner", 0.1, "legs of the right-isosceles corner blocks, m (0: square)").at_least(0.0));
  s.add(Param::number("robot_radius", 0.028, "robot disc radius, m (Webots Khepera I)").above(0.0));
  s.add(Param::number("wheel_base", 0.052, "distance between the wheels, m").above(0.0));
  s.add(Param::number("v_max", 0.08, "maximum wheel speed, m/s").above(0.0));
  s.add(Param::number("control_period", 0.128, "seconds per control step (paper: 128 ms)").above(0.0));
  s.add(Param::integer("substeps", 4, "integration sub-steps per control step").at_least(1));
  s.add(Param::number("slip", 0.1, "wheel slip: speed factor uniform in [1 - slip, 1 + slip] each step")
            .at_least(0.0)
            .below(1.0));
  s.add(Param::choice("motor_model", "acceleration", {"acceleration", "instant"},
                      "acceleration: wheel speeds ramp towards the command at wheel_acceleration and the fitness "
                      "scores the actual speeds; instant: wheels follow each command at once and the commands are "
                      "scored (earlier releases)"));
  s.add(Param::number("wheel_acceleration", 0.08,
                      "acceleration model: most change of a wheel's speed, m/s^2 (Webots: full speed from rest in 1 s)")
            .above(0.0));
  s.add(Param::choice("sensor_model", "linear", {"linear", "enki"},
                      "proximity response: linear (1 ray, 5 cm) or enki (3 rays, rational falloff)"));
  s.add(Param::number("sensor_range", 0.05, "linear model: range, m (paper: 5 cm)").above(0.0));
  s.add(Param::number("sensor_noise", 0.1, "linear model: reading x (1 + sensor_noise N(0,1))").at_least(0.0));
  s.add(Param::number("enki_range", 0.10, "enki model: range, m").above(0.0));
  s.add(Param::number("enki_ray_angle", 15.0, "enki model: side rays at +-angle, degrees").at_least(0.0).below(90.0));
  s.add(Param::number("enki_m", 1200.0, "enki model: m of m (c - x0^2) / (x^2 - 2 x0 x + c), x in cm").above(0.0));
  s.add(Param::number("enki_x0", -0.9, "enki model: x0 of the falloff, cm"));
  s.add(Param::number("enki_c", 7.0, "enki model: c of the falloff, > enki_x0^2").above(0.0));
  s.add(Param::number("enki_noise", 20.0, "enki model: Gaussian noise, raw units").at_least(0.0));
  s.add(Param::number("wall_clearance", 0.005, "least gap between a start pose's disc and a wall, m").at_least(0.0));
  s.add(Param::number("init_half_width", 20.0, "initialisation box [-w, w]^22 (paper: 20)").above(0.0));
  s.add(Param::number("initial_output", 0.5, "neurons' previous output at the start of an episode")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::choice("fitness", "episode", {"episode", "per_step"},
                      "episode: F from episode means (paper); per_step: F every step, averaged"));
  s.add(Param::choice("engine", "exact", {"exact", "lanes"},
                      "exact: the double-precision simulator, one episode at a time, one stream per batch; lanes: "
                      "single precision, several episodes per SIMD vector, one stream per episode (docs/khepera.md, "
                      "\"Engines\")"));
  s.add(Param::any("obstacle_controller", "braitenberg",
                   "scenario 2 obstacle and scenario 3 filler: \"braitenberg\" or 22 controller weights"));
  return s;
}

KheperaSettings KheperaSettings::from_json(const json& given) {
  const json p = khepera_schema().resolve(given, kSubject, "", "");
  KheperaSettings k;
  const json& scenario = p.at("scenario");
  if (scenario.is_string() && scenario.get<std::string>() == "swarm") {
    k.scenario = 3;
    k.swarm = true;
  } else if (scenario.is_number_integer() && scenario.get<long long>() >= 1 && scenario.get<long long>() <= 3) {
    k.scenario = scenario.get<int>();
  } else {
    std::string hint;
    if (scenario.is_string()) hint = did_you_mean(scenario.get<std::string>(), {"swarm"});
    throw ParameterError(std::string(kSubject) + ": scenario must be 1, 2, 3 or \"swarm\", got " +
                         show_value(scenario) + hint);
  }
  k.comm_range = p.at("comm_range").get<double>();
  k.comm_at = p.at("comm_at").get<std::string>() == "end" ? CommAt::end : CommAt::episode;
  k.comm_loss = p.at("comm_loss").get<double>();
  k.robots = p.at("robots").get<std::size_t>();
  k.steps = p.at("steps").get<int>();
  SimConfig& c = k.sim;
  c.arena_size = p.at("arena_size").get<double>();
  c.arena_corner = p.at("arena_corner").get<double>();
  c.robot_radius = p.at("robot_radius").get<double>();
  c.wheel_base = p.at("wheel_base").get<double>();
  c.v_max = p.at("v_max").get<double>();
  c.control_period = p.at("control_period").get<double>();
  c.substeps = p.at("substeps").get<int>();
  c.slip = p.at("slip").get<double>();
  c.motor_model = p.at("motor_model").get<std::string>() == "instant" ? MotorModel::instant : MotorModel::acceleration;
  c.wheel_acceleration = p.at("wheel_acceleration").get<double>();
  c.sensor_model = p.at("sensor_model").get<std::string>() == "enki" ? SensorModel::enki : SensorModel::linear;
  c.sensor_range = p.at("sensor_range").get<double>();
  c.sensor_noise = p.at("sensor_noise").get<double>();
  c.enki.range = p.at("enki_range").get<double>();
  c.enki.ray_angle_deg = p.at("enki_ray_angle").get<double>();
  c.enki.m = p.at("enki_m").get<double>();
  c.enki.x0 = p.at("enki_x0").get<double>();
  c.enki.c = p.at("enki_c").get<double>();
  c.enki.noise = p.at("enki_noise").get<double>();
  c.wall_clearance = p.at("wall_clearance").get<double>();
  c.fitness = p.at("fitness").get<std::string>() == "per_step" ? FitnessVariant::per_step : FitnessVariant::episode;
  k.init_half_width = p.at("init_half_width").get<double>();
  k.initial_output = p.at("initial_output").get<double>();
  k.lanes = p.at("engine").get<std::string>() == "lanes";

  const json& obstacle = p.at("obstacle_controller");
  const std::string obstacle_rule = "be \"braitenberg\" or a list of 22 finite numbers";
  if (obstacle.is_string()) {
    if (obstacle.get<std::string>() != "braitenberg") reject("obstacle_controller", obstacle_rule, obstacle);
    k.obstacle_braitenberg = true;
  } else if (obstacle.is_array()) {
    if (obstacle.size() != NeuralController::kWeightCount) reject("obstacle_controller", obstacle_rule, obstacle);
    for (std::size_t i = 0; i < obstacle.size(); ++i) {
      if (!obstacle[i].is_number() || !std::isfinite(obstacle[i].get<double>())) {
        reject("obstacle_controller", obstacle_rule, obstacle);
      }
      k.obstacle_weights[i] = obstacle[i].get<double>();
    }
    k.obstacle_braitenberg = false;
  } else {
    reject("obstacle_controller", obstacle_rule, obstacle);
  }

  // Rules across parameters.
  if (k.scenario == 3 && k.robots < 2) {
    reject("robots", k.swarm ? "be >= 2 in scenario swarm" : "be >= 2 in scenario 3", p.at("robots"));
  }
  if (k.lanes && k.swarm) reject("engine", "be \"exact\" in scenario swarm (contacts need Simulator)", p.at("engine"));
  if (k.lanes) {
    const std::string why = LaneSimulator::unsupported(c);
    if (!why.empty()) throw ParameterError(std::string(kSubject) + ": " + why);
  }
  try {
    Simulator::validate(c);
    const std::size_t per_episode = episode_robots(k);
    const std::size_t most = Simulator::max_robots(c);
    if (per_episode > most) {
      reject(k.scenario == 3 ? "robots" : "scenario",
             "fit in the arena (at most " + std::to_string(most) + " robots for this arena_size and robot_radius)",
             k.scenario == 3 ? p.at("robots") : p.at("scenario"));
    }
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(kSubject) + ": " + e.what());
  }
  return k;
}

Khepera::Khepera(const json& params)
    : settings_(KheperaSettings::from_json(params)), sim_(settings_.sim, episode_robots(settings_)) {
  const std::size_t n = sim_.robot_count();
  // One obstacle or filler controller per slot: a network filler has a
  // recurrent state of its own in each robot it drives.
  for (std::size_t i = 0; i < n; ++i) {
    if (settings_.obstacle_braitenberg) {
      obstacles_.push_back(std::make_unique<BraitenbergController>());
    } else {
      auto fixed = std::make_unique<NeuralController>(settings_.initial_output);
      fixed->set_weights(settings_.obstacle_weights.data());
      obstacles_.push_back(std::move(fixed));
    }
  }
  learners_.assign(n, NeuralController(settings_.initial_output));
  drivers_.assign(n, nullptr);
  terms_.assign(n, FitnessTerms{});
  for (std::size_t i = 0; i < n; ++i) drivers_[i] = &learners_[i];
  if (settings_.scenario == 2) drivers_[1] = obstacles_[1].get();
  if (settings_.lanes) {
    try {
      lanes_ = std::make_unique<LaneSimulator>(settings_.sim, n);
    } catch (const std::invalid_argument& e) {
      // NOISEBENCH_LANES_ISA (the configuration is checked before).
      throw ConfigError(std::string(kSubject) + ": " + e.what());
    }
  }
}

ProblemInfo Khepera::info() const {
  ProblemInfo info;
  info.dimension = kDimension;
  info.sense = Sense::maximize;
  info.init_box = Box::uniform(kDimension, -settings_.init_half_width, settings_.init_half_width);
  info.has_true_value = false;
  info.stochastic = true;
  return info;
}

void Khepera::load(std::size_t slot, const double* weights) noexcept {
  learners_[slot].set_weights(weights);
  drivers_[slot] = &learners_[slot];
}

void Khepera::use_filler(std::size_t slot) noexcept { drivers_[slot] = obstacles_[slot].get(); }

void Khepera::evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) {
  if (x.rows() != kDimension) {
    throw EvaluationError("candidates must have 22 rows, got " + std::to_string(x.rows()));
  }
  if (out.size() != x.cols()) {
    throw EvaluationError("expected " + std::to_string(x.cols()) + " output values, got " + std::to_string(out.size()));
  }
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    // NaN weights would make NaN wheel speeds; this is an optimizer bug to report, not a fitness.
    if (!x.col(c).allFinite()) {
      throw EvaluationError("candidate " + std::to_string(c) + " has a non-finite weight");
    }
  }
  if (lanes_) {
    evaluate_lanes(x, out, rng);
    return;
  }
  const auto count = static_cast<std::size_t>(x.cols());
  if (settings_.swarm) graph_.reset(count);
  // Scenarios 1 and 2 score one candidate (slot 0) per episode; scenario 3
  // scores R. Ref guarantees unit inner stride: a column is 22 contiguous doubles.
  const std::size_t per = settings_.scenario == 3 ? sim_.robot_count() : 1;
  for (std::size_t first = 0; first < count; first += per) {
    for (std::size_t k = 0; k < per; ++k) {
      const std::size_t c = first + k;
      if (c < count) {
        load(k, x.col(static_cast<Eigen::Index>(c)).data());
      } else {
        use_filler(k);
      }
    }
    if (!settings_.swarm) {
      sim_.run_episode(drivers_, settings_.steps, rng, terms_);
    } else {
      contacts_.reset(per);
      ContactObserver contacts(*this, contacts_, settings_.comm_at == CommAt::episode);
      sim_.run_episode(drivers_, settings_.steps, rng, terms_, &contacts);
      if (settings_.comm_at == CommAt::end) add_contacts(contacts_);
      add_episode_edges(first, count, rng);
    }
    for (std::size_t k = 0; k < per && first + k < count; ++k) {
      out[static_cast<Eigen::Index>(first + k)] = terms_[k].fitness;
    }
  }
}

void Khepera::evaluate_lanes(const CandidatesRef& x, ValuesRef out, Rng& rng) {
  // The episodes evaluate() would run, all at once: candidate first + k in
  // slot k (scenario 3), the obstacle or fillers elsewhere; each episode's
  // seed is the batch stream's next draw, in episode order.
  const auto count = static_cast<std::size_t>(x.cols());
  const std::size_t n = lanes_->robot_count();
  const std::size_t per = settings_.scenario == 3 ? n : 1;
  const std::size_t episodes = (count + per - 1) / per;
  const LaneDriver filler = settings_.obstacle_braitenberg ? LaneDriver::braitenberg()
                                                           : LaneDriver::network(settings_.obstacle_weights.data());
  lane_drivers_.assign(episodes * n, filler);
  lane_seeds_.resize(episodes);
  lane_terms_.resize(episodes * n);
  for (std::size_t e = 0; e < episodes; ++e) {
    for (std::size_t k = 0; k < per; ++k) {
      const std::size_t c = e * per + k;
      if (c < count) lane_drivers_[e * n + k] = LaneDriver::network(x.col(static_cast<Eigen::Index>(c)).data());
    }
    lane_seeds_[e] = rng.next_u64();
  }
  lanes_->run(lane_drivers_, lane_seeds_, settings_.steps, settings_.initial_output, lane_terms_);
  for (std::size_t e = 0; e < episodes; ++e) {
    for (std::size_t k = 0; k < per && e * per + k < count; ++k) {
      out[static_cast<Eigen::Index>(e * per + k)] = lane_terms_[e * n + k].fitness;
    }
  }
}

void Khepera::add_episode_edges(std::size_t first, std::size_t count, Rng& rng) {
  const std::size_t per = sim_.robot_count();
  // Contacts between scored robots (fillers carry no candidate), each lost
  // with probability comm_loss: one draw per contact, in slot order, and
  // none at all when the loss is 0 or 1, so those settings leave the
  // episodes' random numbers exactly as in scenario 3.
  const double loss = settings_.comm_loss;
  for (std::size_t a = 0; a < per && first + a < count; ++a) {
    for (int b : contacts_.neighbours(a)) {
      const auto bs = static_cast<std::size_t>(b);
      if (bs <= a || first + bs >= count) continue;
      const bool lost = loss >= 1.0 || (loss > 0.0 && rng.bernoulli(loss));
      if (!lost) graph_.connect(first + a, first + bs);
    }
  }
  // The robot in slot a also drove columns a, a + R, ... of this batch: it
  // knows those particles (no communication involved).
  for (std::size_t a = 0; a < per && first + a < count; ++a) {
    for (std::size_t earlier = a; earlier < first + a; earlier += per) graph_.connect(earlier, first + a);
  }
}

bool Khepera::neighbourhood(NeighbourhoodGraph& out) const {
  if (!settings_.swarm) return false;
  out = graph_;
  return true;
}

NeighbourhoodGraph Khepera::contacts_now() const {
  NeighbourhoodGraph g(sim_.robot_count());
  add_contacts(g);
  return g;
}

void Khepera::add_contacts(NeighbourhoodGraph& g) const {
  const std::size_t n = std::min(sim_.robot_count(), g.size());
  const double r2 = settings_.comm_range * settings_.comm_range;
  for (std::size_t a = 0; a < n; ++a) {
    const Vec2 pa = sim_.pose(a).position;
    for (std::size_t b = a + 1; b < n; ++b) {
      const Vec2 pb = sim_.pose(b).position;
      const double dx = pa.x - pb.x;
      const double dy = pa.y - pb.y;
      if (dx * dx + dy * dy <= r2) g.connect(a, b);
    }
  }
}

namespace {

/// Collects one episode's poses, readings and commands.
class Recorder final : public StepObserver {
 public:
  explicit Recorder(std::size_t robots) : robots_(robots) {}

  void on_start(const Simulator& sim) override { add_poses(sim); }
  void on_step(const Simulator& sim, int /*step*/) override {
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      const SensorReadings& r = sim.readings(i);
      robots_[i].sensors.push_back(json(std::vector<double>(r.begin(), r.end())));
      const WheelCommand c = sim.command(i);
      const double v = sim.config().v_max;
      robots_[i].wheels.push_back(json::array({c.left * v, c.right * v}));
      const WheelCommand a = sim.wheel_speed(i);
      robots_[i].wheel_speeds.push_back(json::array({a.left * v, a.right * v}));
    }
    add_poses(sim);
  }

  json robot(std::size_t i) const {
    const Track& t = robots_[i];
    return {{"x", t.x},
            {"y", t.y},
            {"heading", t.heading},
            {"sensors", t.sensors},
            {"wheels", t.wheels},
            {"wheel_speeds", t.wheel_speeds}};
  }

 private:
  struct Track {
    std::vector<double> x, y, heading;
    json sensors = json::array(), wheels = json::array(), wheel_speeds = json::array();
  };
  void add_poses(const Simulator& sim) {
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      const Pose p = sim.pose(i);
      robots_[i].x.push_back(p.position.x);
      robots_[i].y.push_back(p.position.y);
      robots_[i].heading.push_back(p.heading);
    }
  }
  std::vector<Track> robots_;
};

}  // namespace

json Khepera::trajectory(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng) {
  if (x.size() != kDimension) {
    throw EvaluationError("a candidate must have 22 weights, got " + std::to_string(x.size()));
  }
  if (!x.allFinite()) throw EvaluationError("the candidate has a non-finite weight");
  const std::size_t n = sim_.robot_count();
  // The episode evaluate() would run for a batch of one: the candidate in
  // slot 0, the obstacle (scenario 2) or fillers (scenario 3) elsewhere.
  const Eigen::VectorXd w = x;
  load(0, w.data());
  for (std::size_t k = 1; k < n; ++k) use_filler(k);
  Recorder recorder(n);
  sim_.run_episode(drivers_, settings_.steps, rng, terms_, &recorder);

  const SimConfig& c = settings_.sim;
  json walls = json::array();
  for (const Wall& wall : sim_.arena().walls()) walls.push_back({wall.a.x, wall.a.y, wall.b.x, wall.b.y});
  json layout = json::array();
  for (const SensorMount& m : kSensorLayout) {
    layout.push_back({{"x", m.position.x}, {"y", m.position.y}, {"heading_deg", m.heading_deg}});
  }
  json robots = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json r = recorder.robot(i);
    r["index"] = i;
    r["role"] = i == 0 ? "candidate" : settings_.scenario == 2 ? "obstacle" : "filler";
    r["scored"] = i == 0;
    if (i == 0) r["weights"] = std::vector<double>(w.data(), w.data() + w.size());
    r["fitness"] = {{"fitness", terms_[i].fitness},
                    {"speed", terms_[i].speed},
                    {"turn", terms_[i].turn},
                    {"proximity", terms_[i].proximity}};
    robots.push_back(std::move(r));
  }
  return {{"format", "noisebench-khepera-trajectory"},
          {"version", 1},
          {"scenario", settings_.swarm ? json("swarm") : json(settings_.scenario)},
          {"steps", settings_.steps},
          {"control_period", c.control_period},
          {"v_max", c.v_max},
          {"robot_radius", c.robot_radius},
          {"wheel_base", c.wheel_base},
          {"motor_model", to_string(c.motor_model)},
          {"wheel_acceleration", c.wheel_acceleration},
          {"sensor_model", to_string(c.sensor_model)},
          {"sensor_range", c.sensor_model == SensorModel::linear ? c.sensor_range : c.enki.range},
          {"fitness_variant", to_string(c.fitness)},
          {"arena", {{"size", c.arena_size}, {"corner", c.arena_corner}, {"walls", walls}}},
          {"sensor_layout", layout},
          {"robots", robots}};
}

void Khepera::record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) {
  const json t = trajectory(x, rng);
  std::ofstream file(path);
  if (!file) throw EvaluationError("cannot write the trajectory to " + path);
  file << t.dump() << '\n';
  if (!file) throw EvaluationError("cannot write the trajectory to " + path);
}

}  // namespace noisebench::khepera
