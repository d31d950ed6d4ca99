// Tests of the Khepera motor model: the acceleration ramp, the instant model
// against the simulator of earlier releases (bit for bit), and the check that
// degenerate behaviours score far below a real obstacle avoider.
#include <noisebench/khepera/controller.hpp>
#include <noisebench/khepera/previous/simulator.hpp>
#include <noisebench/khepera/problem.hpp>
#include <noisebench/khepera/simulator.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace nk = noisebench::khepera;
namespace prev = noisebench::khepera::previous;

namespace {

nk::SimConfig without_slip() {
  nk::SimConfig c;
  c.slip = 0.0;
  c.sensor_noise = 0.0;
  return c;
}

// Full forward, then full backward, every other step (the optimum of the
// task with instant wheels: it never moves, never turns, never sees a wall).
class Alternating final : public nk::Controller {
 public:
  void reset() noexcept override { forward_ = true; }
  nk::WheelCommand act(const nk::SensorReadings&) noexcept override {
    const double v = forward_ ? 1.0 : -1.0;
    forward_ = !forward_;
    return {v, v};
  }

 private:
  bool forward_ = true;
};

// Mean fitness of `episodes` episodes of one robot from the stream `seed`.
template <class Sim>
double mean_fitness(Sim& sim, nk::Controller& c, int episodes, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  nk::Controller* drivers[] = {&c};
  double sum = 0.0;
  for (int e = 0; e < episodes; ++e) {
    if constexpr (std::is_same_v<Sim, nk::Simulator>) {
      std::array<nk::FitnessTerms, 1> f;
      sim.run_episode(drivers, 240, rng, f);
      sum += f[0].fitness;
    } else {
      std::array<prev::FitnessTerms, 1> f;
      sim.run_episode(drivers, 240, rng, f);
      sum += f[0].fitness;
    }
  }
  return sum / episodes;
}

}  // namespace

// ---------------------------------------------------------------- the ramp

TEST(KheperaMotors, StepCommandReachesTargetAfterDocumentedTime) {
  // From -v_max to +v_max at wheel_acceleration a takes 2 v_max / a: 2 s with
  // the defaults (0.08 m/s, 0.08 m/s^2), and 1 s with a = 0.16 m/s^2. At
  // every step boundary the motor speed is exactly on the continuous ramp
  // -v_max + a t (never ahead of it), and it is held once the target is reached.
  for (const double a : {0.08, 0.16}) {
    nk::SimConfig c = without_slip();
    c.wheel_acceleration = a;
    nk::Simulator sim(c, 1);
    noisebench::Rng rng(1);
    sim.set_pose(0, {{0.5, 0.5}, 0.0});
    sim.set_motor_speed(0, {-1.0, -1.0});
    const double T = c.control_period, v = c.v_max;
    const double reach_time = 2.0 * v / a;
    const std::array<nk::WheelCommand, 1> forward{{{1.0, 1.0}}};
    int first_at_target = -1;
    double travelled = 0.0;  // along +x, from the ramp's integral
    for (int k = 1; k <= 40; ++k) {
      sim.drive(forward, rng);
      const double t = k * T;
      const double on_ramp = std::min(-1.0 + a * t / v, 1.0);
      const nk::WheelCommand m = sim.motor_speed(0);
      SCOPED_TRACE(testing::Message() << "a " << a << ", step " << k);
      EXPECT_NEAR(m.left, on_ramp, 1e-12);
      EXPECT_EQ(m.left, m.right);
      EXPECT_LE(m.left, on_ramp + 1e-12) << "faster than the acceleration allows";
      if (m.left == 1.0 && first_at_target < 0) first_at_target = k;
      // The step's mean speed is the mean of the ramp over the step.
      const double t0 = (k - 1) * T;
      const double reached = std::clamp(reach_time, t0, t);
      const double start = std::min(-1.0 + a * t0 / v, 1.0);
      const double mean = ((reached - t0) * 0.5 * (start + std::min(-1.0 + a * reached / v, 1.0)) + (t - reached)) / T;
      EXPECT_NEAR(sim.wheel_speed(0).left, mean, 1e-12);
      travelled += mean * v * T;
      EXPECT_NEAR(sim.pose(0).position.x, 0.5 + travelled, 1e-12);
    }
    // Reached within the first step that ends at or after 2 v_max / a, not before.
    EXPECT_EQ(first_at_target, static_cast<int>(std::ceil(reach_time / T - 1e-9)));
    EXPECT_LT(std::min(-1.0 + a * (first_at_target - 1) * T / v, 1.0), 1.0);
  }
}

TEST(KheperaMotors, WheelsStartAtRestAndRampBothWays) {
  nk::Simulator sim(without_slip(), 1);
  noisebench::Rng rng(2);
  sim.place_randomly(rng);
  EXPECT_EQ(sim.motor_speed(0).left, 0.0);
  EXPECT_EQ(sim.motor_speed(0).right, 0.0);
  sim.set_pose(0, {{0.5, 0.5}, 0.0});
  // One step towards (+1, -1): each wheel changes by a T / v_max = 0.128.
  const std::array<nk::WheelCommand, 1> spin{{{1.0, -1.0}}};
  sim.drive(spin, rng);
  EXPECT_NEAR(sim.motor_speed(0).left, 0.128, 1e-15);
  EXPECT_NEAR(sim.motor_speed(0).right, -0.128, 1e-15);
  EXPECT_NEAR(sim.wheel_speed(0).left, 0.064, 1e-15);
  // A small change is reached within the step: from 0.128 to 0.2 (0.072 of
  // 0.128) the mean is 0.2 - 0.5 * 0.072 * 0.072 / 0.128.
  const std::array<nk::WheelCommand, 1> slower{{{0.2, -0.2}}};
  sim.drive(slower, rng);
  EXPECT_NEAR(sim.motor_speed(0).left, 0.2, 1e-15);
  EXPECT_NEAR(sim.wheel_speed(0).left, 0.2 - 0.5 * 0.072 * 0.072 / 0.128, 1e-15);
  EXPECT_NEAR(sim.wheel_speed(0).right, -(0.2 - 0.5 * 0.072 * 0.072 / 0.128), 1e-15);
}

TEST(KheperaMotors, FitnessScoresTheActualSpeeds) {
  // Alternating full forward and backward: the wheels only reach 0.128 of
  // v_max and back, so V is 0.064 (the mean of the ramps), not 1.
  nk::Simulator sim(without_slip(), 1);
  Alternating jitter;
  nk::Controller* drivers[] = {&jitter};
  noisebench::Rng rng(3);
  std::array<nk::FitnessTerms, 1> f;
  sim.run_episode(drivers, 240, rng, f);
  EXPECT_NEAR(f[0].speed, 0.064, 1e-12);
  EXPECT_NEAR(f[0].turn, 0.0, 1e-15);
  // The instant model scores the commands, as earlier releases did: V = 1.
  nk::SimConfig c = without_slip();
  c.motor_model = nk::MotorModel::instant;
  nk::Simulator old(c, 1);
  old.run_episode(drivers, 240, rng, f);
  EXPECT_EQ(f[0].speed, 1.0);
}

TEST(KheperaMotors, RejectsBadAcceleration) {
  nk::SimConfig c;
  c.wheel_acceleration = 0.0;
  try {
    nk::Simulator::validate(c);
    FAIL() << "accepted wheel_acceleration 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "wheel_acceleration must be > 0, got 0");
  }
  c.wheel_acceleration = std::nan("");
  EXPECT_THROW(nk::Simulator::validate(c), std::invalid_argument);
}

// ---------------------------------------------------------------- the instant model is the old simulator

namespace {

prev::SimConfig previous_config(const nk::SimConfig& c) {
  prev::SimConfig p;
  p.arena_size = c.arena_size;
  p.arena_corner = c.arena_corner;
  p.robot_radius = c.robot_radius;
  p.wheel_base = c.wheel_base;
  p.v_max = c.v_max;
  p.control_period = c.control_period;
  p.substeps = c.substeps;
  p.slip = c.slip;
  p.sensor_model = c.sensor_model == nk::SensorModel::linear ? prev::SensorModel::linear : prev::SensorModel::enki;
  p.sensor_range = c.sensor_range;
  p.sensor_noise = c.sensor_noise;
  p.enki = {c.enki.range, c.enki.ray_angle_deg, c.enki.m, c.enki.x0, c.enki.c, c.enki.noise};
  p.wall_clearance = c.wall_clearance;
  p.fitness = c.fitness == nk::FitnessVariant::episode ? prev::FitnessVariant::episode : prev::FitnessVariant::per_step;
  return p;
}

}  // namespace

TEST(KheperaMotors, InstantModelIsBitIdenticalToEarlierReleases) {
  // Random networks from the initialisation box, the Braitenberg vehicle and
  // constant drivers, alone and with other robots, both sensor models and
  // fitness variants: every fitness term and every pose equal to the last bit.
  struct Case {
    std::size_t robots;
    nk::SensorModel sensors;
    nk::FitnessVariant fitness;
  };
  const std::vector<Case> cases{{1, nk::SensorModel::linear, nk::FitnessVariant::episode},
                                {2, nk::SensorModel::linear, nk::FitnessVariant::episode},
                                {3, nk::SensorModel::linear, nk::FitnessVariant::per_step},
                                {1, nk::SensorModel::enki, nk::FitnessVariant::episode},
                                {2, nk::SensorModel::enki, nk::FitnessVariant::per_step}};
  for (const Case& cs : cases) {
    nk::SimConfig c;
    c.motor_model = nk::MotorModel::instant;
    c.sensor_model = cs.sensors;
    c.fitness = cs.fitness;
    nk::Simulator now(c, cs.robots);
    prev::Simulator before(previous_config(c), cs.robots);
    noisebench::Rng weights(10 + cs.robots);
    std::vector<nk::NeuralController> nets(cs.robots);
    nk::BraitenbergController braitenberg;
    nk::ConstantController straight(1.0, 1.0);
    std::vector<nk::Controller*> drivers(cs.robots);
    noisebench::Rng ra(42), rb(42);
    std::vector<nk::FitnessTerms> fa(cs.robots);
    std::vector<prev::FitnessTerms> fb(cs.robots);
    for (int episode = 0; episode < 60; ++episode) {
      for (std::size_t i = 0; i < cs.robots; ++i) {
        std::array<double, 22> w;
        for (double& x : w) x = weights.uniform(-20.0, 20.0);
        nets[i].set_weights(w.data());
        drivers[i] = &nets[i];
      }
      if (episode % 6 == 0) drivers[0] = &braitenberg;
      if (episode % 6 == 1) drivers[0] = &straight;
      // The same controllers drive both simulators; run_episode resets them.
      now.run_episode(drivers, 240, ra, fa);
      before.run_episode(drivers, 240, rb, fb);
      for (std::size_t i = 0; i < cs.robots; ++i) {
        SCOPED_TRACE(testing::Message() << cs.robots << " robots, episode " << episode << ", robot " << i);
        ASSERT_EQ(fa[i].fitness, fb[i].fitness);
        ASSERT_EQ(fa[i].speed, fb[i].speed);
        ASSERT_EQ(fa[i].turn, fb[i].turn);
        ASSERT_EQ(fa[i].proximity, fb[i].proximity);
        ASSERT_EQ(now.pose(i).position.x, before.pose(i).position.x);
        ASSERT_EQ(now.pose(i).position.y, before.pose(i).position.y);
        ASSERT_EQ(now.pose(i).heading, before.pose(i).heading);
      }
    }
    // The streams were used identically.
    EXPECT_EQ(ra.next_u64(), rb.next_u64());
  }
}

TEST(KheperaMotors, InstantProblemMatchesThePreviousSimulator) {
  // The `khepera` problem with motor_model "instant" gives, in each scenario,
  // the values the simulator of earlier releases gives for the same episodes.
  noisebench::Rng draw(5);
  Eigen::MatrixXd x(22, 6);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < 22; ++i) x(i, j) = draw.uniform(-20.0, 20.0);
  }
  for (int scenario : {1, 2, 3}) {
    nk::Khepera problem({{"scenario", scenario}, {"motor_model", "instant"}});
    noisebench::Rng ra(8);
    Eigen::VectorXd got(x.cols());
    problem.evaluate(x, got, ra);

    const std::size_t robots = scenario == 1 ? 1 : 2;
    prev::Simulator before(previous_config(problem.settings().sim), robots);
    std::vector<nk::NeuralController> nets(2);
    nk::BraitenbergController obstacle;
    noisebench::Rng rb(8);
    std::vector<prev::FitnessTerms> f(robots);
    const Eigen::Index per = scenario == 3 ? 2 : 1;
    for (Eigen::Index first = 0; first < x.cols(); first += per) {
      std::vector<nk::Controller*> drivers;
      for (Eigen::Index k = 0; k < per; ++k) {
        nets[k].set_weights(x.col(first + k).data());
        drivers.push_back(&nets[k]);
      }
      if (scenario == 2) drivers.push_back(&obstacle);
      before.run_episode(drivers, 240, rb, f);
      for (Eigen::Index k = 0; k < per; ++k) {
        EXPECT_EQ(got[first + k], f[k].fitness) << "scenario " << scenario << ", candidate " << first + k;
      }
    }
  }
}

// ---------------------------------------------------------------- degenerate behaviours

// Any change to the task must keep these four behaviours far below a real
// obstacle avoider: each must score less than kDegenerateFraction of the
// Braitenberg vehicle's mean (200 episodes each, fixed seeds). docs/khepera.md
// prints the figures.
TEST(KheperaDegenerate, FourDegenerateBehavioursScoreFarBelowBraitenberg) {
  constexpr double kDegenerateFraction = 0.5;
  constexpr int kEpisodes = 200;
  nk::Simulator sim(nk::SimConfig{}, 1);
  nk::BraitenbergController braitenberg;
  Alternating alternating;
  nk::ConstantController spin(1.0, -1.0), straight(1.0, 1.0), still(0.0, 0.0);
  const double f_braitenberg = mean_fitness(sim, braitenberg, kEpisodes, 100);
  struct Named {
    const char* name;
    nk::Controller* controller;
  };
  const Named degenerate[] = {
      {"alternating", &alternating}, {"spin", &spin}, {"straight", &straight}, {"still", &still}};
  std::printf("  mean fitness over %d episodes: braitenberg %.4f", kEpisodes, f_braitenberg);
  RecordProperty("braitenberg", std::to_string(f_braitenberg));
  std::uint64_t seed = 101;
  for (const Named& d : degenerate) {
    const double f = mean_fitness(sim, *d.controller, kEpisodes, seed++);
    std::printf(", %s %.4f", d.name, f);
    RecordProperty(d.name, std::to_string(f));
    EXPECT_LT(f, kDegenerateFraction * f_braitenberg)
        << d.name << " scores " << f << " against Braitenberg's " << f_braitenberg;
  }
  std::printf("\n");
  EXPECT_GT(f_braitenberg, 0.3);
}

TEST(KheperaDegenerate, TheCheckCatchesTheInstantWheelsOptimum) {
  // With the wheels of earlier releases, alternating full forward and
  // backward scores (nearly) the maximum 1, above the Braitenberg vehicle:
  // the very failure the check is there to catch.
  nk::SimConfig c;
  c.motor_model = nk::MotorModel::instant;
  nk::Simulator sim(c, 1);
  nk::BraitenbergController braitenberg;
  Alternating alternating;
  const double f_braitenberg = mean_fitness(sim, braitenberg, 100, 100);
  const double f_alternating = mean_fitness(sim, alternating, 100, 101);
  std::printf("  instant wheels, 100 episodes: braitenberg %.4f, alternating %.4f\n", f_braitenberg, f_alternating);
  EXPECT_GT(f_alternating, 0.9);
  EXPECT_GT(f_alternating, f_braitenberg);
}
