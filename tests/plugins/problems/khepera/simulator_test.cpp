// Tests of the Khepera simulator library: geometry, sensors, kinematics,
// collisions and the fitness of reference controllers.
#include <noisebench/khepera/controller.hpp>
#include <noisebench/khepera/geometry.hpp>
#include <noisebench/khepera/simulator.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

namespace nk = noisebench::khepera;
using nk::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

// A configuration without randomness: no slip, no sensor noise; and wheels
// that follow each command at once, so that the kinematics tests below see
// the commanded speeds (motor_test.cpp tests the motor model).
nk::SimConfig quiet() {
  nk::SimConfig c;
  c.motor_model = nk::MotorModel::instant;
  c.slip = 0.0;
  c.sensor_noise = 0.0;
  c.enki.noise = 0.0;
  return c;
}

// Drives with uniformly random wheel speeds, from its own stream.
class RandomDriver final : public nk::Controller {
 public:
  explicit RandomDriver(std::uint64_t seed) : rng_(seed) {}
  nk::WheelCommand act(const nk::SensorReadings&) noexcept override {
    return {rng_.uniform(-1.0, 1.0), rng_.uniform(-1.0, 1.0)};
  }

 private:
  noisebench::Rng rng_;
};

double mean_fitness(nk::Simulator& sim, nk::Controller& c, int episodes, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  nk::Controller* drivers[] = {&c};
  std::array<nk::FitnessTerms, 1> f;
  double sum = 0.0;
  for (int e = 0; e < episodes; ++e) {
    sim.run_episode(drivers, 240, rng, f);
    sum += f[0].fitness;
  }
  return sum / episodes;
}

}  // namespace

// ---------------------------------------------------------------- geometry

TEST(KheperaGeometry, RaySegmentHandComputed) {
  EXPECT_DOUBLE_EQ(nk::ray_segment_distance({0.5, 0.5}, {0, -1}, {0, 0}, {1, 0}), 0.5);
  const double s = 1.0 / std::sqrt(2.0);
  // Diagonal ray onto the anti-diagonal segment: hits (0.5, 0.5).
  EXPECT_NEAR(nk::ray_segment_distance({0, 0}, {s, s}, {1, 0}, {0, 1}), std::sqrt(0.5), 1e-15);
  // Oblique: from (0.2, 0.3) at -45 degrees onto y = 0: 0.3 sqrt(2).
  EXPECT_NEAR(nk::ray_segment_distance({0.2, 0.3}, {s, -s}, {0, 0}, {1, 0}), 0.3 * std::sqrt(2.0), 1e-15);
  // Origin on the segment.
  EXPECT_DOUBLE_EQ(nk::ray_segment_distance({0.3, 0.0}, {0, -1}, {0, 0}, {1, 0}), 0.0);
  // Misses: pointing away, past the end, parallel.
  EXPECT_EQ(nk::ray_segment_distance({0.5, 0.5}, {0, 1}, {0, 0}, {1, 0}), nk::kNoHit);
  EXPECT_EQ(nk::ray_segment_distance({1.5, 0.5}, {0, -1}, {0, 0}, {1, 0}), nk::kNoHit);
  EXPECT_EQ(nk::ray_segment_distance({0.0, 0.5}, {1, 0}, {0, 0}, {1, 0}), nk::kNoHit);
}

TEST(KheperaGeometry, RayDiscHandComputed) {
  EXPECT_NEAR(nk::ray_disc_distance({0, 0}, {1, 0}, {0.1, 0}, 0.03), 0.07, 1e-15);
  // Off-centre: chord half-width sqrt(0.05^2 - 0.03^2) = 0.04.
  EXPECT_NEAR(nk::ray_disc_distance({0, 0}, {1, 0}, {0.1, 0.03}, 0.05), 0.06, 1e-15);
  // Inside the disc.
  EXPECT_EQ(nk::ray_disc_distance({0.1, 0.01}, {1, 0}, {0.1, 0}, 0.03), 0.0);
  // Passing beside it, and behind the origin.
  EXPECT_EQ(nk::ray_disc_distance({0, 0}, {1, 0}, {0.1, 0.05}, 0.049), nk::kNoHit);
  EXPECT_EQ(nk::ray_disc_distance({0, 0}, {-1, 0}, {0.1, 0}, 0.03), nk::kNoHit);
}

TEST(KheperaGeometry, ArenaIsTheCutSquare) {
  const nk::Arena arena(1.0, 0.1);
  ASSERT_EQ(arena.walls().size(), 8u);
  // Centre: 0.5 from the sides; the diagonals are (0.5 + 0.5 - 0.1) / sqrt 2 away.
  EXPECT_NEAR(arena.clearance({0.5, 0.5}), 0.5, 1e-15);
  EXPECT_LT(arena.clearance({0.02, 0.02}), 0.0);  // inside a corner block
  EXPECT_GT(arena.clearance({0.1, 0.1}), 0.0);
  for (const nk::Wall& w : arena.walls()) EXPECT_NEAR(std::hypot(w.normal.x, w.normal.y), 1.0, 1e-15);
  // Area of the octagon: 1 - 4 * 0.1^2 / 2.
  EXPECT_NEAR(arena.inner_area(0.0), 0.98, 1e-12);
  EXPECT_EQ(nk::Arena(1.0, 0.0).walls().size(), 4u);
  EXPECT_THROW(nk::Arena(1.0, 0.5), std::invalid_argument);
}

// Each sensor, aimed straight at the bottom wall from 0, 2.5, 5 and 6 cm,
// reads 1, 0.5, 0 and 0 (linear model, no noise).
TEST(KheperaSensors, EachSensorReadsAWallAtKnownDistances) {
  nk::Simulator sim(quiet(), 1);
  const std::array<double, 4> distance{0.0, 0.025, 0.05, 0.06};
  const std::array<double, 4> expected{1.0, 0.5, 0.0, 0.0};
  for (std::size_t s = 0; s < nk::kSensorCount; ++s) {
    const nk::SensorMount& m = nk::kSensorLayout[s];
    // Heading that points sensor s along -y, towards the wall y = 0.
    const double heading = -kPi / 2 - m.heading_deg * kPi / 180.0;
    const Vec2 h{std::cos(heading), std::sin(heading)};
    const Vec2 mount = nk::rotate(m.position, h);
    for (std::size_t k = 0; k < distance.size(); ++k) {
      sim.set_pose(0, {{0.5 - mount.x, distance[k] - mount.y}, heading});
      nk::SensorReadings r;
      sim.read_sensors(0, r);
      EXPECT_NEAR(r[s], expected[k], 1e-9) << "sensor " << s << " at " << distance[k] << " m";
    }
  }
}

TEST(KheperaSensors, SeesAnotherRobotAndNothingInTheOpen) {
  nk::Simulator sim(quiet(), 2);
  // Robot 0 at the centre facing +x; sensor 2's ray runs along y = 0.5075.
  sim.set_pose(0, {{0.5, 0.5}, 0.0});
  const Vec2 mount = nk::kSensorLayout[2].position;
  const double r = sim.config().robot_radius;
  // Put robot 1's nearest point on that ray 2.5 cm ahead of the mount.
  sim.set_pose(1, {{0.5 + mount.x + 0.025 + r, 0.5 + mount.y}, kPi});
  nk::SensorReadings seen;
  sim.read_sensors(0, seen);
  EXPECT_NEAR(seen[2], 0.5, 1e-9);
  EXPECT_EQ(seen[6], 0.0);  // the back sensors see nothing
  // Alone at the centre nothing is within 5 cm.
  sim.set_pose(1, {{0.2, 0.8}, 0.0});
  sim.read_sensors(0, seen);
  for (double v : seen) EXPECT_EQ(v, 0.0);
}

TEST(KheperaSensors, EnkiModelFallsOffWithDistance) {
  nk::SimConfig c = quiet();
  c.sensor_model = nk::SensorModel::enki;
  nk::Simulator sim(c, 1);
  std::vector<double> readings;
  for (double d : {0.0, 0.02, 0.05, 0.09, 0.11}) {
    // Sensor 2 faces -y from d above the wall.
    const double heading = -kPi / 2;
    const Vec2 mount = nk::rotate(nk::kSensorLayout[2].position, {std::cos(heading), std::sin(heading)});
    sim.set_pose(0, {{0.5 - mount.x, d - mount.y}, heading});
    nk::SensorReadings r;
    sim.read_sensors(0, r);
    readings.push_back(r[2]);
  }
  EXPECT_NEAR(readings[0], 1.0, 1e-9);
  // Central ray at 2 cm: c / (x^2 - 2 x0 x + c) with x = 2 (side rays are longer).
  EXPECT_NEAR(readings[1], 7.0 / (4.0 + 3.6 + 7.0), 1e-9);
  EXPECT_GT(readings[2], readings[3]);
  EXPECT_GT(readings[3], 0.0);
  EXPECT_EQ(readings[4], 0.0);  // beyond 10 cm
}

TEST(KheperaSensors, NoiseIsGaussianAroundTheReading) {
  // Sensor 2 faces the wall y = 0 at 2.5 cm (noise-free reading 0.5); the
  // robot stands still, so every step reads the same distance afresh.
  nk::SimConfig c = quiet();
  c.sensor_noise = 0.1;
  nk::Simulator sim(c, 1);
  const nk::SensorMount& m = nk::kSensorLayout[2];
  const double heading = -kPi / 2;
  const Vec2 mount = nk::rotate(m.position, {std::cos(heading), std::sin(heading)});
  sim.set_pose(0, {{0.5 - mount.x, 0.025 - mount.y}, heading});
  nk::ConstantController still(0.0, 0.0);
  nk::Controller* drivers[] = {&still};
  noisebench::Rng rng(77);
  constexpr int kSteps = 20000;
  const double sd = 0.1 * 0.5;
  double sum = 0.0, sum2 = 0.0;
  int within1 = 0, within2 = 0;
  for (int t = 0; t < kSteps; ++t) {
    sim.step(drivers, rng);
    const nk::SensorReadings& r = sim.readings(0);
    const double z = (r[2] - 0.5) / sd;
    sum += r[2];
    sum2 += r[2] * r[2];
    within1 += std::abs(z) < 1.0;
    within2 += std::abs(z) < 2.0;
    ASSERT_EQ(r[6], 0.0) << "a sensor that sees nothing reads exactly 0 (step " << t << ")";
  }
  const double mean = sum / kSteps;
  const double sample_sd = std::sqrt(sum2 / kSteps - mean * mean);
  EXPECT_NEAR(mean, 0.5, 4 * sd / std::sqrt(kSteps));
  EXPECT_NEAR(sample_sd, sd, 0.03 * sd);
  EXPECT_NEAR(within1 / double(kSteps), 0.6827, 0.012);
  EXPECT_NEAR(within2 / double(kSteps), 0.9545, 0.006);
  EXPECT_EQ(sim.pose(0).position.y, 0.025 - mount.y);  // it did not move
}

// ---------------------------------------------------------------- kinematics

TEST(KheperaKinematics, EqualSpeedsDriveStraight) {
  nk::Simulator sim(quiet(), 1);
  noisebench::Rng rng(1);
  const double heading = 0.3;
  sim.set_pose(0, {{0.4, 0.4}, heading});
  const std::array<nk::WheelCommand, 1> half{{{0.5, 0.5}}};
  const double per_step = 0.5 * 0.08 * 0.128;  // 5.12 mm
  for (int t = 1; t <= 10; ++t) {
    sim.drive(half, rng);
    const nk::Pose p = sim.pose(0);
    EXPECT_NEAR(p.position.x, 0.4 + t * per_step * std::cos(heading), 1e-13);
    EXPECT_NEAR(p.position.y, 0.4 + t * per_step * std::sin(heading), 1e-13);
    EXPECT_NEAR(p.heading, heading, 1e-13);
  }
}

TEST(KheperaKinematics, OppositeSpeedsTurnInPlace) {
  nk::Simulator sim(quiet(), 1);
  noisebench::Rng rng(1);
  sim.set_pose(0, {{0.5, 0.5}, 0.0});
  // Right wheel forward: counter-clockwise at 2 v / wheel_base.
  const std::array<nk::WheelCommand, 1> turn{{{-0.5, 0.5}}};
  const double per_step = 2.0 * 0.5 * 0.08 / 0.052 * 0.128;
  double expected = 0.0;
  for (int t = 1; t <= 10; ++t) {
    sim.drive(turn, rng);
    expected += per_step;
    const nk::Pose p = sim.pose(0);
    EXPECT_NEAR(p.position.x, 0.5, 1e-15);
    EXPECT_NEAR(p.position.y, 0.5, 1e-15);
    EXPECT_NEAR(std::remainder(p.heading - expected, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(KheperaKinematics, SlipStaysWithinItsSpread) {
  nk::SimConfig c = quiet();
  c.slip = 0.1;
  nk::Simulator sim(c, 1);
  noisebench::Rng rng(3);
  const std::array<nk::WheelCommand, 1> full{{{1.0, 1.0}}};
  const double nominal = 0.08 * 0.128;
  double min_d = 1.0, max_d = 0.0;
  for (int t = 0; t < 200; ++t) {
    sim.set_pose(0, {{0.3, 0.5}, 0.0});
    sim.drive(full, rng);
    const nk::Pose p = sim.pose(0);
    const double d = std::hypot(p.position.x - 0.3, p.position.y - 0.5);
    min_d = std::min(min_d, d);
    max_d = std::max(max_d, d);
  }
  EXPECT_GE(min_d, 0.9 * nominal * (1 - 1e-9));
  EXPECT_LE(max_d, 1.1 * nominal * (1 + 1e-9));
  EXPECT_LT(min_d, 0.95 * nominal);  // the spread is used
  EXPECT_GT(max_d, 1.05 * nominal);
}

namespace {

// One control step of one robot written out plainly from docs/khepera.md (no
// slip): `substeps` sub-steps, each advancing along the heading at the
// sub-step's midpoint, then pushing the disc out of every wall it overlaps.
// Returns the pose and how many walls pushed it during the step.
struct ReferenceStep {
  nk::Pose pose;
  int walls_pushing = 0;
};

ReferenceStep reference_step(const nk::SimConfig& c, const nk::Arena& arena, nk::Pose p, nk::WheelCommand cmd) {
  const double dt = c.control_period / c.substeps;
  const double left = cmd.left * c.v_max, right = cmd.right * c.v_max;
  const double omega = (right - left) / c.wheel_base, speed = 0.5 * (left + right);
  std::array<bool, nk::Arena::kMaxWalls> pushed{};
  for (int k = 0; k < c.substeps; ++k) {
    const double mid = p.heading + omega * dt * (k + 0.5);
    p.position.x += speed * dt * std::cos(mid);
    p.position.y += speed * dt * std::sin(mid);
    const auto walls = arena.walls();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const double sd = walls[w].signed_distance(p.position);
      if (sd < c.robot_radius) {
        p.position += walls[w].normal * (c.robot_radius - sd);
        pushed[w] = true;
      }
    }
  }
  p.heading += omega * c.control_period;
  ReferenceStep out{p, 0};
  for (bool b : pushed) out.walls_pushing += b;
  return out;
}

}  // namespace

TEST(KheperaKinematics, StepsFollowTheSubStepMidpointRule) {
  // Random forward-biased commands from random poses: free arcs, sliding
  // along one wall, and corners where two walls push. Each step is compared
  // with the plain reference from the same pose, for several sub-step counts
  // and for turns large enough (v_max 0.5 m/s) to leave the small-angle path.
  // With the acceleration motor model the reference is given the wheels'
  // mean speeds over the step (what the motor model hands the integration).
  struct Case {
    int substeps;
    double v_max;
    nk::MotorModel motors = nk::MotorModel::instant;
  };
  for (const Case cs : {Case{4, 0.08}, Case{1, 0.08}, Case{2, 0.08}, Case{3, 0.08}, Case{7, 0.08}, Case{4, 0.5},
                        Case{4, 0.08, nk::MotorModel::acceleration}}) {
    nk::SimConfig c = quiet();
    c.substeps = cs.substeps;
    c.v_max = cs.v_max;
    c.motor_model = cs.motors;
    nk::Simulator sim(c, 1);
    noisebench::Rng rng(5), drive(6);
    std::array<int, 3> by_walls{};  // steps pushed by 0, 1, 2+ walls
    double worst_position = 0.0, worst_heading = 0.0;
    for (int t = 0; t < 6000; ++t) {
      if (t % 300 == 0) sim.place_randomly(rng);
      const std::array<nk::WheelCommand, 1> cmd{{{drive.uniform(-0.3, 1.0), drive.uniform(-0.3, 1.0)}}};
      const nk::Pose before = sim.pose(0);
      sim.drive(cmd, rng);
      const ReferenceStep ref = reference_step(c, sim.arena(), before, sim.wheel_speed(0));
      const nk::Pose after = sim.pose(0);
      worst_position = std::max({worst_position, std::abs(after.position.x - ref.pose.position.x),
                                 std::abs(after.position.y - ref.pose.position.y)});
      worst_heading = std::max(worst_heading, std::abs(std::remainder(after.heading - ref.pose.heading, 2 * kPi)));
      ++by_walls[std::min(ref.walls_pushing, 2)];
    }
    SCOPED_TRACE(testing::Message() << "substeps " << cs.substeps << ", v_max " << cs.v_max << ", motors "
                                    << static_cast<int>(cs.motors));
    EXPECT_LT(worst_position, 1e-13);
    EXPECT_LT(worst_heading, 1e-13);
    // Every kind of step was exercised.
    EXPECT_GT(by_walls[0], 1000);
    EXPECT_GT(by_walls[1], 200);
    EXPECT_GT(by_walls[2], 5);
  }
}

// ---------------------------------------------------------------- collisions

TEST(KheperaCollisions, RandomDrivingKeepsRobotsApartAndInside) {
  // New random commands every step. With instant wheels the robots jitter
  // and overlaps stay below a micrometre; with the acceleration model the
  // ramped wheels keep pushing robots into each other in jams against the
  // walls, and the 16 collision passes leave up to about 0.1 mm (measured
  // 1.0e-4 m).
  struct Case {
    nk::MotorModel motors;
    double overlap;
  };
  for (const Case cs : {Case{nk::MotorModel::instant, 1e-6}, Case{nk::MotorModel::acceleration, 2e-4}}) {
    nk::SimConfig c;  // slip on
    c.motor_model = cs.motors;
    nk::Simulator sim(c, 6);
    noisebench::Rng rng(11), drive(12);
    sim.place_randomly(rng);
    const double r = c.robot_radius;
    std::array<nk::WheelCommand, 6> commands;
    double worst_overlap = 0.0, worst_wall = 0.0;
    for (int step = 0; step < 10000; ++step) {
      for (auto& cmd : commands) cmd = {drive.uniform(-1.0, 1.0), drive.uniform(-1.0, 1.0)};
      sim.drive(commands, rng);
      for (std::size_t i = 0; i < 6; ++i) {
        const Vec2 pi = sim.pose(i).position;
        worst_wall = std::max(worst_wall, r - sim.arena().clearance(pi));
        for (std::size_t j = i + 1; j < 6; ++j) {
          const Vec2 pj = sim.pose(j).position;
          worst_overlap = std::max(worst_overlap, 2 * r - std::hypot(pi.x - pj.x, pi.y - pj.y));
        }
      }
    }
    SCOPED_TRACE(testing::Message() << "motors " << static_cast<int>(cs.motors));
    EXPECT_LE(worst_wall, 1e-12) << "a robot left the arena";
    EXPECT_LE(worst_overlap, cs.overlap) << "two robots overlap";
  }
}

TEST(KheperaCollisions, CrowdedArenaStaysConsistent) {
  // Many robots driving straight into each other and the walls: jams in the
  // corners, where the 16 collision passes leave small overlaps (measured
  // below 0.4 mm); walls always win.
  nk::Simulator sim(nk::SimConfig{}, 40);
  noisebench::Rng rng(5);
  sim.place_randomly(rng);
  std::vector<nk::ConstantController> straight(40, nk::ConstantController(1.0, 1.0));
  std::vector<nk::Controller*> drivers;
  for (auto& s : straight) drivers.push_back(&s);
  for (int step = 0; step < 500; ++step) sim.step(drivers, rng);
  const double r = sim.config().robot_radius;
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_GE(sim.arena().clearance(sim.pose(i).position), r - 1e-12);
    for (std::size_t j = i + 1; j < 40; ++j) {
      const Vec2 d = sim.pose(i).position - sim.pose(j).position;
      EXPECT_GE(nk::norm(d), 2 * r - 1e-3);
    }
  }
}

TEST(KheperaCollisions, RandomPlacementRespectsClearance) {
  nk::Simulator sim(nk::SimConfig{}, 10);
  noisebench::Rng rng(8);
  const double r = sim.config().robot_radius;
  for (int e = 0; e < 200; ++e) {
    sim.place_randomly(rng);
    for (std::size_t i = 0; i < 10; ++i) {
      EXPECT_GE(sim.arena().clearance(sim.pose(i).position), r + 0.005);
      for (std::size_t j = i + 1; j < 10; ++j) {
        EXPECT_GE(nk::norm(sim.pose(i).position - sim.pose(j).position), 2 * r);
      }
    }
  }
}

// ---------------------------------------------------------------- controllers and fitness

TEST(KheperaController, BothNeuronsFollowTheScalarFormulaExactly) {
  // act() computes the two neurons side by side; each must be bit for bit
  // the scalar formula, summed as controller.cpp documents (pairs of sensor
  // terms, then pairs of pairs, then bias plus self and lateral feedback).
  std::array<double, 22> w{};
  for (std::size_t k = 0; k < w.size(); ++k) w[k] = std::sin(1.7 * static_cast<double>(k) + 0.3) * 3.0;
  nk::NeuralController net;
  net.set_weights(w.data());
  const auto activation = [](const double* v, const nk::SensorReadings& s, double self, double lateral) {
    const double s01 = v[0] * s[0] + v[1] * s[1], s23 = v[2] * s[2] + v[3] * s[3];
    const double s45 = v[4] * s[4] + v[5] * s[5], s67 = v[6] * s[6] + v[7] * s[7];
    return ((s01 + s23) + (s45 + s67)) + (v[8] + (v[9] * self + v[10] * lateral));
  };
  double yl = 0.5, yr = 0.5;
  for (int t = 0; t < 50; ++t) {
    nk::SensorReadings s{};
    for (std::size_t j = 0; j < s.size(); ++j) s[j] = 0.5 + 0.5 * std::sin(0.9 * t + 1.3 * static_cast<double>(j));
    const double al = activation(w.data(), s, yl, yr), ar = activation(w.data() + 11, s, yr, yl);
    yl = al >= 37.0 ? 1.0 : 1.0 / (1.0 + std::exp(-al));
    yr = ar >= 37.0 ? 1.0 : 1.0 / (1.0 + std::exp(-ar));
    const nk::WheelCommand c = net.act(s);
    ASSERT_EQ(c.left, 2.0 * yl - 1.0) << "step " << t;
    ASSERT_EQ(c.right, 2.0 * yr - 1.0) << "step " << t;
  }
}

TEST(KheperaController, WeightOrderDrivesTheDocumentedWheels) {
  nk::NeuralController net;
  std::array<double, 22> w{};
  w[8] = 20.0;    // left bias
  w[19] = -20.0;  // right bias
  net.set_weights(w.data());
  nk::SensorReadings nothing{};
  nk::WheelCommand c = net.act(nothing);
  EXPECT_NEAR(c.left, 1.0, 1e-8);
  EXPECT_NEAR(c.right, -1.0, 1e-8);
  // Sensor 2 feeds the right neuron through index 11 + 2.
  w = {};
  w[13] = 40.0;
  w[19] = -20.0;
  net.set_weights(w.data());
  nk::SensorReadings front{};
  front[2] = 1.0;
  c = net.act(front);
  EXPECT_NEAR(c.left, 0.0, 1e-12);  // a_L = 0: y = 0.5
  EXPECT_NEAR(c.right, 1.0, 1e-8);
  // Recurrent weight of the left neuron (index 9) sees y_L(t-1) = 0.5 after a reset.
  w = {};
  w[9] = 2.0;
  net.set_weights(w.data());
  net.reset();
  c = net.act(nothing);
  EXPECT_NEAR(c.left, 2.0 / (1.0 + std::exp(-1.0)) - 1.0, 1e-12);
  EXPECT_NEAR(c.right, 0.0, 1e-12);
}

TEST(KheperaController, BraitenbergDefaults) {
  nk::BraitenbergController b;
  nk::SensorReadings nothing{};
  const nk::WheelCommand free = b.act(nothing);
  EXPECT_EQ(free.left, 1.0);
  EXPECT_EQ(free.right, 1.0);
  nk::SensorReadings front_left{};
  front_left[1] = 1.0;
  front_left[2] = 1.0;
  const nk::WheelCommand away = b.act(front_left);
  EXPECT_GT(away.left, away.right);  // turns right, away from the obstacle
}

TEST(KheperaFitness, SpinningInPlaceScoresAboutZero) {
  // Exactly 0 when the wheels' speeds are exactly opposite and full (dV = 1):
  // the instant model, which scores the commands.
  nk::SimConfig instant;
  instant.motor_model = nk::MotorModel::instant;
  nk::Simulator old(instant, 1);
  nk::ConstantController spin(1.0, -1.0);
  EXPECT_NEAR(mean_fitness(old, spin, 20, 1), 0.0, 1e-12);
  // With the motor model the wheels ramp up for 1 s and slip scatters their
  // speeds around full, so dV = V a little below 1: F = V (1 - sqrt V), small.
  nk::Simulator sim(nk::SimConfig{}, 1);
  const double f = mean_fitness(sim, spin, 20, 1);
  EXPECT_GT(f, 0.0);
  EXPECT_LT(f, 0.05);
}

TEST(KheperaFitness, ReferenceControllersRankAsExpected) {
  nk::Simulator sim(nk::SimConfig{}, 1);
  nk::BraitenbergController braitenberg;
  nk::ConstantController straight(1.0, 1.0);
  const double f_braitenberg = mean_fitness(sim, braitenberg, 200, 2);
  const double f_straight = mean_fitness(sim, straight, 200, 3);

  noisebench::Rng weights_rng(4);
  nk::NeuralController net;
  std::array<double, 22> w;
  double f_random = 0.0;
  const int nets = 300;
  for (int k = 0; k < nets; ++k) {
    for (double& x : w) x = weights_rng.uniform(-20.0, 20.0);
    net.set_weights(w.data());
    f_random += mean_fitness(sim, net, 1, 100 + k);
  }
  f_random /= nets;

  RecordProperty("braitenberg", std::to_string(f_braitenberg));
  RecordProperty("straight", std::to_string(f_straight));
  RecordProperty("random", std::to_string(f_random));
  std::printf("  mean fitness: braitenberg %.4f, straight %.4f, random nets %.4f\n", f_braitenberg, f_straight,
              f_random);
  // The motor model costs the Braitenberg vehicle some of its instant-wheels
  // score (0.71): its wheels need up to 2 s to reverse when it turns away.
  EXPECT_GT(f_braitenberg, 0.4);
  EXPECT_GT(f_braitenberg, 2.0 * f_random);
  EXPECT_LT(f_straight, 0.6 * f_braitenberg);
}

TEST(KheperaFitness, PerStepVariantIsBoundedAndAboutZeroForSpin) {
  nk::SimConfig c;
  c.fitness = nk::FitnessVariant::per_step;
  nk::Simulator sim(c, 1);
  nk::ConstantController spin(1.0, -1.0);
  EXPECT_LT(mean_fitness(sim, spin, 5, 1), 0.05);
  nk::BraitenbergController b;
  const double f = mean_fitness(sim, b, 50, 2);
  EXPECT_GT(f, 0.5);
  EXPECT_LE(f, 1.0);
}

TEST(KheperaEpisodes, SameSeedSameFitnessAndCounted) {
  nk::Simulator a(nk::SimConfig{}, 2), b(nk::SimConfig{}, 2);
  RandomDriver da(1), db(1);
  nk::BraitenbergController ba, bb;
  nk::Controller* drivers_a[] = {&da, &ba};
  nk::Controller* drivers_b[] = {&db, &bb};
  noisebench::Rng ra(9), rb(9);
  std::array<nk::FitnessTerms, 2> fa, fb;
  for (int e = 0; e < 5; ++e) {
    a.run_episode(drivers_a, 240, ra, fa);
    b.run_episode(drivers_b, 240, rb, fb);
    EXPECT_EQ(fa[0].fitness, fb[0].fitness);
    EXPECT_EQ(fa[1].fitness, fb[1].fitness);
  }
  EXPECT_EQ(a.episodes(), 5u);
}

// Episodes with nothing watching take a fast path: the learner (and the
// Braitenberg vehicle) are called without the virtual call, and on a step
// with nothing in sight the network leaves out its sensor terms and the
// vehicle returns its open-field command. Here the same episodes also run
// through the general step: with an observer, and with every controller
// behind a plain Controller that forwards act(). Every fitness term and every
// final pose must agree to the last bit, alone and with other robots (a
// Braitenberg vehicle, another learner, a constant driver), for both sensor
// and motor models, and for weights that are zero, infinite or NaN in the
// sensor terms and elsewhere.
TEST(KheperaEpisodes, FastPathMatchesTheGeneralStep) {
  class Forward final : public nk::Controller {
   public:
    explicit Forward(nk::Controller& inner) : inner_(inner) {}
    void reset() noexcept override { inner_.reset(); }
    nk::WheelCommand act(const nk::SensorReadings& r) noexcept override { return inner_.act(r); }

   private:
    nk::Controller& inner_;
  };
  class Watch final : public nk::StepObserver {
   public:
    void on_start(const nk::Simulator&) override {}
    void on_step(const nk::Simulator&, int) override { ++steps; }
    int steps = 0;
  };
  const auto same = [](const nk::FitnessTerms& a, const nk::FitnessTerms& b) {
    return std::memcmp(&a.fitness, &b.fitness, sizeof(double)) == 0 &&
           std::memcmp(&a.speed, &b.speed, sizeof(double)) == 0 && std::memcmp(&a.turn, &b.turn, sizeof(double)) == 0 &&
           std::memcmp(&a.proximity, &b.proximity, sizeof(double)) == 0;
  };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  constexpr int kEpisodes = 60;
  for (const std::size_t robots : {1U, 2U, 3U}) {
    for (const auto sensors : {nk::SensorModel::linear, nk::SensorModel::enki}) {
      for (const auto motors : {nk::MotorModel::acceleration, nk::MotorModel::instant}) {
        nk::SimConfig c;
        c.sensor_model = sensors;
        c.motor_model = motors;
        nk::Simulator fast(c, robots), watched(c, robots), forwarded(c, robots);
        noisebench::Rng weights(31), ra(5), rb(5), rc(5);
        std::vector<nk::NeuralController> nets(robots);
        nk::BraitenbergController vehicle;
        // One that turns in the open (the default drives straight at full speed).
        nk::BraitenbergController skewed({0.3, -0.2, 0.1, 0.05, 0.1, -0.1, 0.2, 0.15},
                                         {-0.1, 0.2, -0.3, 0.1, 0.05, 0.1, -0.2, 0.05});
        nk::ConstantController constant(0.7, -0.3);
        Watch watch;
        std::vector<nk::FitnessTerms> fa(robots), fb(robots), fc(robots);
        for (int episode = 0; episode < kEpisodes; ++episode) {
          std::vector<nk::Controller*> direct, indirect;
          std::vector<std::unique_ptr<Forward>> forwards;
          for (std::size_t i = 0; i < robots; ++i) {
            std::array<double, nk::NeuralController::kWeightCount> w;
            for (double& x : w) x = weights.uniform(-20.0, 20.0);
            // Special weights: zero bias and feedback (the neurons' inputs
            // are then +-0 in the open), infinite or NaN ones.
            if (episode % 8 == 1) w[8] = w[9] = w[10] = w[19] = w[20] = w[21] = 0.0;
            if (episode % 8 == 2) w[19] = -0.0;
            if (episode % 8 == 3) w[8] = inf;
            if (episode % 8 == 4) w[20] = nan;
            if (episode % 8 == 5) w[3] = -inf;
            if (episode % 8 == 6) w[14] = nan;
            nets[i].set_weights(w.data());
            nk::Controller* driver = &nets[i];
            if (i == 1 && episode % 3 == 0) driver = episode % 2 == 0 ? &vehicle : &skewed;
            if (i == 1 && episode % 3 == 1) driver = &constant;
            direct.push_back(driver);
            forwards.push_back(std::make_unique<Forward>(*driver));
            indirect.push_back(forwards.back().get());
          }
          SCOPED_TRACE(testing::Message() << robots << " robots, episode " << episode);
          fast.run_episode(direct, 240, ra, fa);
          watched.run_episode(direct, 240, rb, fb, &watch);
          forwarded.run_episode(indirect, 240, rc, fc);
          for (std::size_t i = 0; i < robots; ++i) {
            EXPECT_TRUE(same(fa[i], fb[i])) << "robot " << i;
            EXPECT_TRUE(same(fa[i], fc[i])) << "robot " << i;
            EXPECT_EQ(fast.pose(i).position, watched.pose(i).position);
            EXPECT_EQ(fast.pose(i).position, forwarded.pose(i).position);
            EXPECT_EQ(fast.pose(i).heading, watched.pose(i).heading);
            EXPECT_EQ(fast.pose(i).heading, forwarded.pose(i).heading);
          }
        }
        // The streams are in step too: the next draws agree.
        const std::uint64_t next = ra.next_u64();
        EXPECT_EQ(next, rb.next_u64());
        EXPECT_EQ(next, rc.next_u64());
        EXPECT_EQ(watch.steps, kEpisodes * 240);
      }
    }
  }
}

TEST(KheperaConfig, RejectsBadNumbers) {
  nk::SimConfig c;
  c.robot_radius = -1.0;
  EXPECT_THROW(nk::Simulator::validate(c), std::invalid_argument);
  c = {};
  c.slip = 1.0;
  EXPECT_THROW(nk::Simulator::validate(c), std::invalid_argument);
  c = {};
  c.robot_radius = 0.5;
  try {
    nk::Simulator::validate(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "robot_radius must leave room for a robot (2 (robot_radius + wall_clearance) < arena_size), got 0.5");
  }
  EXPECT_THROW(nk::Simulator(nk::SimConfig{}, 10000), std::invalid_argument);
  EXPECT_GE(nk::Simulator::max_robots(nk::SimConfig{}), 50u);
}
