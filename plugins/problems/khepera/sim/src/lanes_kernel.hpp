// The episode loop of LaneSimulator (lanes.hpp), written once over xsimd
// batches and compiled once per instruction set (lanes_sse2.cpp,
// lanes_avx2.cpp, lanes_avx512.cpp). Private to the simulator library.
//
// Every lane is one episode. Whatever a lane computes depends only on its own
// values: work is skipped only when no lane of the vector needs it, and where
// some lanes need it the others' values are kept by select(), never changed
// by an operation that is a no-op only up to rounding. So an episode's result
// does not depend on its neighbours, its lane or the vector width; the
// operations are IEEE single-precision additions, multiplications, divisions
// and square roots plus xsimd's exp and log, which are written from those
// lane by lane (no fused multiply-add: nothing here is compiled with FMA
// enabled); sines and cosines are this file's own, for the same reason.
#pragma once

#include <xsimd/xsimd.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace noisebench::khepera::lanes_detail {

// Lanes of the widest vector dispatched (AVX-512); batches are padded to a multiple.
inline constexpr std::size_t kMaxLanes = 16;
inline constexpr std::size_t kSensors = 8;
inline constexpr std::size_t kWeights = 22;
inline constexpr std::size_t kWalls = 8;
// Per robot and lane: speed, turn, per-step fitness, then the 8 readings.
inline constexpr std::size_t kSums = 3 + kSensors;
inline constexpr int kCollisionIterations = 16;
// Scratch bytes per robot a batch needs for the loop's state (at most).
inline constexpr std::size_t kScratchPerRobot = 96 * kMaxLanes * sizeof(float);

// The simulator's numbers in single precision (lanes.cpp fills them from SimConfig).
struct Constants {
  int substeps = 4;
  std::size_t walls = 8;
  float nx[kWalls]{}, ny[kWalls]{}, offset[kWalls]{};
  float mount_x[kSensors]{}, mount_y[kSensors]{}, ray_x[kSensors]{}, ray_y[kSensors]{};
  float braitenberg_left[kSensors]{}, braitenberg_right[kSensors]{};
  float radius = 0.028f;
  float range = 0.05f, inv_range = 20.0f;
  float reach = 0.0f;  // farthest a sensor sees from the centre
  float near = 0.0f;   // walls nearer than this may be touched during a step
  float sensor_noise = 0.1f;
  float slip = 0.1f;
  float v_max = 0.08f;
  float dt = 0.032f;
  float half_turn_rate = 0.0f;
  float ramp = 1.0f, inv_ramp = 1.0f;
  bool instant = false;   // MotorModel::instant
  bool per_step = false;  // FitnessVariant::per_step
  bool series = true;     // every half turn is below 0.25 rad: the series, not sincos
};

// One batch, as structures of arrays over `lanes` lanes (a multiple of kMaxLanes).
struct Job {
  const Constants* k = nullptr;
  std::size_t robots = 1;
  std::size_t lanes = 0;
  int steps = 0;
  float initial_output = 0.5f;             // every network's previous outputs at the start
  const float* poses = nullptr;            // [(q * robots + i) * lanes + lane], q: x, y, cos, sin
  const float* weights = nullptr;          // [(i * kWeights + w) * lanes + lane]
  const float* vehicle = nullptr;          // [i * lanes + lane]: 1 where a Braitenberg vehicle drives, else 0
  const std::uint32_t* streams = nullptr;  // [word * lanes + lane], 4 words of xoshiro128+ state
  float* sums = nullptr;                   // [(i * kSums + s) * lanes + lane]
  void* scratch = nullptr;                 // robots * kScratchPerRobot bytes for the loop
  std::size_t scratch_bytes = 0;
};

// Internal linkage: each instruction set's file compiles its own copy, and
// no copy built for one set can stand in for another's at link time.
namespace {

template <class A>
struct Kernel {
  using B = xsimd::batch<float, A>;
  using M = xsimd::batch_bool<float, A>;
  using U = xsimd::batch<std::uint32_t, A>;
  using I = xsimd::batch<std::int32_t, A>;
  static constexpr std::size_t W = B::size;

  // sin x and cos x for |x| <= pi/4 by their series, additions and
  // multiplications only (truncation below x^12 / 12!, under 2e-10).
  static void quarter_series(B x, B& s, B& c) noexcept {
    const B x2 = x * x;
    c = B(1.0f) + x2 * (B(-1.0f / 2) +
                        x2 * (B(1.0f / 24) + x2 * (B(-1.0f / 720) + x2 * (B(1.0f / 40320) + x2 * B(-1.0f / 3628800)))));
    s = x * (B(1.0f) +
             x2 * (B(-1.0f / 6) +
                   x2 * (B(1.0f / 120) + x2 * (B(-1.0f / 5040) + x2 * (B(1.0f / 362880) + x2 * B(-1.0f / 39916800))))));
  }

  // (sin, cos) of an angle of q quarter turns more than the one given.
  static void to_quadrant(I q, B& s, B& c) noexcept {
    const I k = q & I(3);
    const B kf = xsimd::to_float(k);
    const M q1 = kf == B(1.0f), q2 = kf == B(2.0f), q3 = kf == B(3.0f);
    const B sin_a = xsimd::select(q1, c, xsimd::select(q2, B(0.0f) - s, xsimd::select(q3, B(0.0f) - c, s)));
    const B cos_a = xsimd::select(q1, B(0.0f) - s, xsimd::select(q2, B(0.0f) - c, xsimd::select(q3, s, c)));
    s = sin_a;
    c = cos_a;
  }

  // sin a and cos a lane by lane for any finite a (xsimd's sincos chooses
  // its range reduction for the whole vector): a = q pi/2 + x by Cody and
  // Waite's three-part pi/2, then the series and the quadrant. Angles are
  // first limited to +-2^20, far beyond any turn of a valid configuration.
  static void sincos_lanes(B a, B& s, B& c) noexcept {
    const B limited = xsimd::min(xsimd::max(a, B(-1048576.0f)), B(1048576.0f));
    const B scaled = limited * B(0.636619772367581f);                                         // 2 / pi
    const I q = xsimd::to_int(scaled + xsimd::select(scaled >= B(0.0f), B(0.5f), B(-0.5f)));  // nearest
    const B qf = xsimd::to_float(q);
    const B x = ((limited - qf * B(1.5703125f)) - qf * B(4.837512969970703125e-4f)) - qf * B(7.54978995489188216e-8f);
    quarter_series(x, s, c);
    to_quadrant(q, s, c);
  }

  // xoshiro128+ (Blackman and Vigna), one state per lane, and the spare
  // deviate of each lane's last Box-Muller pair.
  struct Stream {
    U s0, s1, s2, s3;
    B spare = B(0.0f);
    M has_spare = M(false);

    static U bits(M m) noexcept { return xsimd::bitwise_cast<U>(xsimd::bitwise_cast(m)); }

    // The top 24 bits of the next output, as an integer. A lane's state
    // advances only where `take` is all ones.
    U next24(U take) noexcept {
      const U out = s0 + s3;
      const U t = s1 << 9;
      U n2 = s2 ^ s0;
      U n3 = s3 ^ s1;
      const U n1 = s1 ^ n2;
      const U n0 = s0 ^ n3;
      n2 ^= t;
      n3 = (n3 << 11) | (n3 >> 21);
      const U keep = ~take;
      s0 = (n0 & take) | (s0 & keep);
      s1 = (n1 & take) | (s1 & keep);
      s2 = (n2 & take) | (s2 & keep);
      s3 = (n3 & take) | (s3 & keep);
      return out >> 8;
    }

    static B to_unit(U bits24) noexcept {
      return xsimd::to_float(xsimd::bitwise_cast<I>(bits24)) * B(1.0f / 16777216.0f);
    }

    // Uniform in [0, 1).
    B uniform(U take) noexcept { return to_unit(next24(take)); }

    // Two independent standard normal deviates where `take` (Box-Muller:
    // radius sqrt(-2 ln u1), u1 in (0, 1], so |deviate| <= 5.77; angle 2 pi u2).
    // The angle's cosine and sine come from its quadrant (the top two bits
    // of u2) and series about the middle of the quadrant, additions and
    // multiplications only, so that every lane computes them the same way.
    void pair(U take, B& first, B& second) noexcept {
      const B u1 = B(1.0f) - to_unit(next24(take));
      const U m = next24(take);
      const B r = xsimd::sqrt(B(-2.0f) * xsimd::log(u1));
      const I quadrant = xsimd::bitwise_cast<I>(m >> 22);
      const B f = xsimd::to_float(xsimd::bitwise_cast<I>(m & U(0x3FFFFFu))) * B(1.0f / 4194304.0f);  // 2^22
      constexpr float kQuarter = 0.785398163397448f;                                                 // pi / 4
      B sx, cx;
      quarter_series(f * B(2.0f * kQuarter) - B(kQuarter), sx, cx);  // at x in [-pi/4, pi/4)
      // The angle within its quadrant is x + pi/4.
      constexpr float kHalfRoot2 = 0.707106781186548f;
      B sin_a = (cx + sx) * B(kHalfRoot2), cos_a = (cx - sx) * B(kHalfRoot2);
      to_quadrant(quadrant, sin_a, cos_a);
      first = r * cos_a;
      second = r * sin_a;
    }

    // A standard normal deviate where `need`: each lane's spare from its
    // last pair if it has one, else the first of a new pair (the second is
    // kept). Lanes without need draw nothing; their result is unspecified.
    B normal(M need) noexcept {
      const M use = need && has_spare;
      const M fresh = need && !has_spare;
      B n = spare;
      if (xsimd::any(fresh)) {
        B a, b;
        pair(bits(fresh), a, b);
        n = xsimd::select(fresh, a, n);
        spare = xsimd::select(fresh, b, spare);
      }
      has_spare = (has_spare && !use) || fresh;
      return n;
    }
  };

  struct Robot {
    B px, py, hx, hy;
    B ml, mr;  // motor speeds (fractions of v_max)
    B yl, yr;  // the network's previous outputs
    B read[kSensors];
    B wall[kWalls];  // signed distance of the centre from each wall's line
    B nearest;
    B advance, qx, qy, tx, ty, fix, midx, midy;
    B cl, cr;  // the step's commands
    B al, ar;  // the step's actual mean speeds after slip
    B sum_speed, sum_turn, sum_step;
    B sum_read[kSensors];
    M vehicle;  // Braitenberg lanes
  };

  static B rotx(B vx, B vy, B rx, B ry) noexcept { return rx * vx - ry * vy; }
  static B roty(B vx, B vy, B rx, B ry) noexcept { return ry * vx + rx * vy; }

  static B clamp(B v, B lo, B hi) noexcept { return xsimd::min(xsimd::max(v, lo), hi); }

  static void wall_distances(const Constants& k, Robot& b) noexcept {
    for (std::size_t w = 0; w < kWalls; ++w) b.wall[w] = B(k.nx[w]) * b.px + B(k.ny[w]) * b.py - B(k.offset[w]);
    b.nearest = xsimd::min(xsimd::min(xsimd::min(b.wall[0], b.wall[1]), xsimd::min(b.wall[2], b.wall[3])),
                           xsimd::min(xsimd::min(b.wall[4], b.wall[5]), xsimd::min(b.wall[6], b.wall[7])));
  }

  // The noise-free readings of robot i (linear model).
  static void sense(const Constants& k, std::span<Robot> bodies, std::size_t i) noexcept {
    Robot& b = bodies[i];
    const float see = k.reach + k.radius;
    M anything = b.nearest < B(k.reach);
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      if (j == i) continue;
      const B dx = bodies[j].px - b.px, dy = bodies[j].py - b.py;
      anything = anything || (dx * dx + dy * dy < B(see * see));
    }
    if (!xsimd::any(anything)) {
      for (B& r : b.read) r = B(0.0f);
      return;
    }
    B ox[kSensors], oy[kSensors], dx[kSensors], dy[kSensors], dist[kSensors];
    for (std::size_t s = 0; s < kSensors; ++s) {
      const B mx(k.mount_x[s]), my(k.mount_y[s]), rx(k.ray_x[s]), ry(k.ray_y[s]);
      ox[s] = b.px + (b.hx * mx - b.hy * my);
      oy[s] = b.py + (b.hy * mx + b.hx * my);
      dx[s] = b.hx * rx - b.hy * ry;
      dy[s] = b.hy * rx + b.hx * ry;
      dist[s] = B(k.range);
    }
    // A wall whose line is beyond the reach of every lane cannot change a
    // reading (the distance along any ray to it exceeds the range).
    const B inf(std::numeric_limits<float>::infinity());
    for (std::size_t w = 0; w < k.walls; ++w) {
      if (!xsimd::any(b.wall[w] < B(k.reach))) continue;
      const B nx(k.nx[w]), ny(k.ny[w]), off(k.offset[w]);
      for (std::size_t s = 0; s < kSensors; ++s) {
        const B sd = nx * ox[s] + ny * oy[s] - off;
        const B towards = B(0.0f) - (nx * dx[s] + ny * dy[s]);
        const B t = xsimd::select(sd <= B(0.0f), B(0.0f), xsimd::select(towards > B(0.0f), sd / towards, inf));
        dist[s] = xsimd::min(dist[s], t);
      }
    }
    const B r2(k.radius * k.radius);
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      if (j == i) continue;
      const B cx = bodies[j].px, cy = bodies[j].py;
      const B ddx = cx - b.px, ddy = cy - b.py;
      if (!xsimd::any(ddx * ddx + ddy * ddy < B(see * see))) continue;
      for (std::size_t s = 0; s < kSensors; ++s) {
        // |m + t dir|^2 = r^2 with m = origin - centre (geometry.cpp's ray_disc_distance).
        const B mx = ox[s] - cx, my = oy[s] - cy;
        const B c = mx * mx + my * my - r2;
        const B bb = mx * dx[s] + my * dy[s];
        const B disc = bb * bb - c;
        const B hit = B(0.0f) - bb - xsimd::sqrt(xsimd::max(disc, B(0.0f)));
        const B t = xsimd::select(c <= B(0.0f), B(0.0f), xsimd::select((bb < B(0.0f)) && (disc >= B(0.0f)), hit, inf));
        dist[s] = xsimd::min(dist[s], t);
      }
    }
    for (std::size_t s = 0; s < kSensors; ++s) {
      const B v = xsimd::max(B(0.0f), B(1.0f) - dist[s] * B(k.inv_range));
      b.read[s] = xsimd::select(dist[s] < B(k.range), v, B(0.0f));
    }
  }

  static void add_noise(const Constants& k, Robot& b, Stream& rng) noexcept {
    if (!(k.sensor_noise > 0.0f)) return;
    for (B& r : b.read) {
      const M need = r > B(0.0f);
      if (!xsimd::any(need)) continue;
      const B n = rng.normal(need);
      const B v = clamp(r * (B(1.0f) + B(k.sensor_noise) * n), B(0.0f), B(1.0f));
      r = xsimd::select(need, v, r);
    }
  }

  // One neuron's activation: the balanced sums of act.hpp, in single precision.
  static B activation(const float* w, std::size_t lanes, const B* s, B self, B lateral) noexcept {
    const auto at = [w, lanes](std::size_t j) { return B::load_unaligned(w + j * lanes); };
    const B s01 = at(0) * s[0] + at(1) * s[1], s23 = at(2) * s[2] + at(3) * s[3];
    const B s45 = at(4) * s[4] + at(5) * s[5], s67 = at(6) * s[6] + at(7) * s[7];
    const B rest = at(8) + (at(9) * self + at(10) * lateral);
    return ((s01 + s23) + (s45 + s67)) + rest;
  }

  static B sigmoid(B a) noexcept { return B(1.0f) / (B(1.0f) + xsimd::exp(B(0.0f) - a)); }

  // The step's commands b.cl, b.cr of robot i.
  static void act(const Constants& k, const Job& job, std::size_t first, std::size_t i, Robot& b) noexcept {
    B cl(0.0f), cr(0.0f);
    const bool any_vehicle = xsimd::any(b.vehicle);
    if (!xsimd::all(b.vehicle)) {
      const float* w = job.weights + i * kWeights * job.lanes + first;
      const B yl = sigmoid(activation(w, job.lanes, b.read, b.yl, b.yr));
      const B yr = sigmoid(activation(w + 11 * job.lanes, job.lanes, b.read, b.yr, b.yl));
      b.yl = yl;
      b.yr = yr;
      // Weights near the float limit can overflow a sum to inf - inf = NaN:
      // a NaN command stops the wheel, as the exact engine's clamp does.
      const B l = B(2.0f) * yl - B(1.0f), r = B(2.0f) * yr - B(1.0f);
      cl = xsimd::select(xsimd::isnan(l), B(0.0f), l);
      cr = xsimd::select(xsimd::isnan(r), B(0.0f), r);
    }
    if (any_vehicle) {
      B left(0.0f), right(0.0f);
      for (std::size_t j = 0; j < kSensors; ++j) {
        const B x = B(1.0f) - B(2.0f) * b.read[j];
        left = left + B(k.braitenberg_left[j]) * x;
        right = right + B(k.braitenberg_right[j]) * x;
      }
      cl = xsimd::select(b.vehicle, clamp(left, B(-1.0f), B(1.0f)), cl);
      cr = xsimd::select(b.vehicle, clamp(right, B(-1.0f), B(1.0f)), cr);
    }
    b.cl = cl;
    b.cr = cr;
  }

  static void accumulate(const Constants& k, Robot& b, B left, B right) noexcept {
    const B speed = B(0.5f) * (xsimd::abs(left) + xsimd::abs(right));
    const B turn = B(0.5f) * xsimd::abs(left - right);
    b.sum_speed = b.sum_speed + speed;
    b.sum_turn = b.sum_turn + turn;
    for (std::size_t s = 0; s < kSensors; ++s) b.sum_read[s] = b.sum_read[s] + b.read[s];
    if (k.per_step) {
      B most = b.read[0];
      for (std::size_t s = 1; s < kSensors; ++s) most = xsimd::max(most, b.read[s]);
      b.sum_step = b.sum_step + speed * (B(1.0f) - xsimd::sqrt(turn)) * (B(1.0f) - most);
    }
  }

  // The motor's mean speed over a step, ramping from `from` towards `target` (simulator.cpp's ramp_towards).
  static B ramp(const Constants& k, B& from, B target) noexcept {
    const B d = target - from;
    const B share = xsimd::abs(d) * B(k.inv_ramp);
    const M reached = share <= B(1.0f);
    const B change = xsimd::select(d > B(0.0f), B(k.ramp), B(-k.ramp));
    const B mean = xsimd::select(reached, target - B(0.5f) * d * share, from + B(0.5f) * change);
    from = xsimd::select(reached, target, from + change);
    return mean;
  }

  // The motor model and slip for the step's commands: the speeds, advance and turns.
  static void drive(const Constants& k, Robot& b, Stream& rng) noexcept {
    B mean_l = b.cl, mean_r = b.cr;
    if (!k.instant) {
      mean_l = ramp(k, b.ml, b.cl);
      mean_r = ramp(k, b.mr, b.cr);
    }
    B slip_l(1.0f), slip_r(1.0f);
    if (k.slip > 0.0f) {
      const U all(~std::uint32_t{0});
      slip_l = B(1.0f - k.slip) + B(2.0f * k.slip) * rng.uniform(all);
      slip_r = B(1.0f - k.slip) + B(2.0f * k.slip) * rng.uniform(all);
    }
    b.al = mean_l * slip_l;
    b.ar = mean_r * slip_r;
    const B left = b.al * B(k.v_max), right = b.ar * B(k.v_max);
    b.advance = B(0.5f) * (left + right) * B(k.dt);
    const B a = (right - left) * B(k.half_turn_rate);
    if (k.series) {
      // Truncation below a^8 / 8! and a^9 / 9! (< 4e-10 for |a| < 0.25): under float's rounding.
      const B a2 = a * a;
      b.qx = B(1.0f) + a2 * (B(-1.0f / 2) + a2 * (B(1.0f / 24) + a2 * B(-1.0f / 720)));
      b.qy = a * (B(1.0f) + a2 * (B(-1.0f / 6) + a2 * (B(1.0f / 120) + a2 * B(-1.0f / 5040))));
    } else {
      sincos_lanes(a, b.qy, b.qx);
    }
    b.tx = rotx(b.qx, b.qy, b.qx, b.qy);
    b.ty = roty(b.qx, b.qy, b.qx, b.qy);
    b.fix = B(0.5f) * (B(3.0f) - (b.hx * b.hx + b.hy * b.hy));
    b.midx = rotx(b.hx, b.hy, b.qx, b.qy);
    b.midy = roty(b.hx, b.hy, b.qx, b.qy);
  }

  static void push_out_of_wall(const Constants& k, Robot& b, std::size_t w, M where) noexcept {
    const B sd = B(k.nx[w]) * b.px + B(k.ny[w]) * b.py - B(k.offset[w]);
    const M in = where && (sd < B(k.radius));
    const B push = B(k.radius) - sd;
    b.px = xsimd::select(in, b.px + B(k.nx[w]) * push, b.px);
    b.py = xsimd::select(in, b.py + B(k.ny[w]) * push, b.py);
  }

  // One pass pushing overlapping pairs apart where `active`; the lanes where any pair was.
  static M push_apart(const Constants& k, std::span<Robot> bodies, M active) noexcept {
    const B min_d(2.0f * k.radius);
    // Overlaps below ~1e-6 of a diameter are rounding, not contact.
    const B min_d2(4.0f * k.radius * k.radius * (1.0f - 1e-6f));
    M pushed(false);
    for (std::size_t i = 0; i + 1 < bodies.size(); ++i) {
      for (std::size_t j = i + 1; j < bodies.size(); ++j) {
        const B dx = bodies[j].px - bodies[i].px, dy = bodies[j].py - bodies[i].py;
        const B d2 = dx * dx + dy * dy;
        const M overlap = active && (d2 < min_d2);
        if (!xsimd::any(overlap)) continue;
        const B dist = xsimd::sqrt(d2);
        const M apart = dist > B(0.0f);
        const B inv = B(1.0f) / xsimd::select(apart, dist, B(1.0f));
        const B ux = xsimd::select(apart, dx * inv, B(1.0f)), uy = xsimd::select(apart, dy * inv, B(0.0f));
        const B h = B(0.5f) * (min_d - dist);
        bodies[i].px = xsimd::select(overlap, bodies[i].px - ux * h, bodies[i].px);
        bodies[i].py = xsimd::select(overlap, bodies[i].py - uy * h, bodies[i].py);
        bodies[j].px = xsimd::select(overlap, bodies[j].px + ux * h, bodies[j].px);
        bodies[j].py = xsimd::select(overlap, bodies[j].py + uy * h, bodies[j].py);
        pushed = pushed || overlap;
      }
    }
    return pushed;
  }

  // The sub-steps of every robot by the midpoint rule, each followed by the
  // collision resolution (robots apart, then out of the walls).
  static void move(const Constants& k, std::span<Robot> bodies) noexcept {
    const std::size_t n = bodies.size();
    const M all(true);
    // The walls that some robot of some lane may touch during this step (by
    // the distances of the step's sensing and the most a robot travels); the
    // others cannot move any robot while no robot is pushed by another, and
    // pushing by a wall out of reach is a no-op lane by lane (select).
    std::array<std::uint8_t, kWalls> near{};
    std::size_t near_count = 0;
    for (std::size_t w = 0; w < k.walls; ++w) {
      M close(false);
      for (const Robot& b : bodies) close = close || (b.wall[w] < B(k.near));
      if (xsimd::any(close)) near[near_count++] = static_cast<std::uint8_t>(w);
    }
    if (n == 1) {
      Robot& b = bodies[0];
      for (int s = 0; s < k.substeps; ++s) {
        b.px = b.px + b.midx * b.advance;
        b.py = b.py + b.midy * b.advance;
        for (std::size_t q = 0; q < near_count; ++q) push_out_of_wall(k, b, near[q], all);
        if (s + 1 < k.substeps) {
          const B mx = rotx(b.midx, b.midy, b.tx, b.ty), my = roty(b.midx, b.midy, b.tx, b.ty);
          b.midx = mx;
          b.midy = my;
        }
      }
    } else {
      // A robot pushed by another may travel farther than the near walls
      // allow for: from the first push on (in any lane), every wall.
      bool all_walls = false;
      for (int s = 0; s < k.substeps; ++s) {
        for (Robot& b : bodies) {
          b.px = b.px + b.midx * b.advance;
          b.py = b.py + b.midy * b.advance;
          if (s + 1 < k.substeps) {
            const B mx = rotx(b.midx, b.midy, b.tx, b.ty), my = roty(b.midx, b.midy, b.tx, b.ty);
            b.midx = mx;
            b.midy = my;
          }
        }
        // A lane takes another pass only while its own robots were pushed apart.
        M active = all;
        for (int it = 0; it < kCollisionIterations && xsimd::any(active); ++it) {
          const M pushed = push_apart(k, bodies, active);
          all_walls = all_walls || xsimd::any(pushed);
          for (Robot& b : bodies) {
            if (all_walls) {
              for (std::size_t w = 0; w < k.walls; ++w) push_out_of_wall(k, b, w, active);
            } else {
              for (std::size_t q = 0; q < near_count; ++q) push_out_of_wall(k, b, near[q], active);
            }
          }
          active = pushed;
        }
      }
    }
    for (Robot& b : bodies) {
      const B hx = rotx(b.midx, b.midy, b.qx, b.qy), hy = roty(b.midx, b.midy, b.qx, b.qy);
      b.hx = hx * b.fix;
      b.hy = hy * b.fix;
    }
  }

  static void run(const Job& job) noexcept {
    const Constants& k = *job.k;
    const std::size_t n = job.robots, L = job.lanes;
    // The robots' state in the caller's scratch memory: no allocation per batch.
    static_assert(sizeof(Robot) + alignof(Robot) <= kScratchPerRobot, "kScratchPerRobot holds a robot");
    static_assert(std::is_trivially_destructible_v<Robot>, "the scratch memory is reused without destructors");
    void* place = job.scratch;
    std::size_t room = job.scratch_bytes;
    Robot* const first_robot = static_cast<Robot*>(std::align(alignof(Robot), n * sizeof(Robot), place, room));
    if (first_robot == nullptr) return;  // LaneSimulator sizes the scratch for kScratchPerRobot per robot
    for (std::size_t i = 0; i < n; ++i) new (first_robot + i) Robot{};
    const std::span<Robot> bodies(first_robot, n);
    for (std::size_t first = 0; first < L; first += W) {
      const auto load = [first](const float* p) { return B::load_unaligned(p + first); };
      for (std::size_t i = 0; i < n; ++i) {
        Robot& b = bodies[i];
        b.px = load(job.poses + (0 * n + i) * L);
        b.py = load(job.poses + (1 * n + i) * L);
        b.hx = load(job.poses + (2 * n + i) * L);
        b.hy = load(job.poses + (3 * n + i) * L);
        b.ml = b.mr = B(0.0f);
        b.yl = b.yr = B(job.initial_output);
        b.sum_speed = b.sum_turn = b.sum_step = B(0.0f);
        for (B& v : b.sum_read) v = B(0.0f);
        for (B& v : b.read) v = B(0.0f);
        b.vehicle = B::load_unaligned(job.vehicle + i * L + first) != B(0.0f);
      }
      Stream rng{U::load_unaligned(job.streams + 0 * L + first), U::load_unaligned(job.streams + 1 * L + first),
                 U::load_unaligned(job.streams + 2 * L + first), U::load_unaligned(job.streams + 3 * L + first)};
      for (int t = 0; t < job.steps; ++t) {
        // Everyone senses the same instant before anyone moves.
        for (Robot& b : bodies) wall_distances(k, b);
        for (std::size_t i = 0; i < n; ++i) {
          sense(k, bodies, i);
          add_noise(k, bodies[i], rng);
        }
        for (std::size_t i = 0; i < n; ++i) {
          Robot& b = bodies[i];
          act(k, job, first, i, b);
          if (k.instant) accumulate(k, b, b.cl, b.cr);
        }
        for (Robot& b : bodies) drive(k, b, rng);
        move(k, bodies);
        if (!k.instant) {
          for (Robot& b : bodies) {
            accumulate(k, b, clamp(b.al, B(-1.0f), B(1.0f)), clamp(b.ar, B(-1.0f), B(1.0f)));
          }
        }
      }
      for (std::size_t i = 0; i < n; ++i) {
        const Robot& b = bodies[i];
        float* out = job.sums + i * kSums * L + first;
        b.sum_speed.store_unaligned(out + 0 * L);
        b.sum_turn.store_unaligned(out + 1 * L);
        b.sum_step.store_unaligned(out + 2 * L);
        for (std::size_t s = 0; s < kSensors; ++s) b.sum_read[s].store_unaligned(out + (3 + s) * L);
      }
    }
  }
};

}  // namespace

// Defined in lanes_sse2.cpp, lanes_avx2.cpp and lanes_avx512.cpp.
void run_sse2(const Job& job) noexcept;
void run_avx2(const Job& job) noexcept;
void run_avx512(const Job& job) noexcept;
// The lanes of each, and whether this build has AVX2 and AVX-512 code at all.
std::size_t width_sse2() noexcept;
std::size_t width_avx2() noexcept;
std::size_t width_avx512() noexcept;
bool built_avx2() noexcept;
bool built_avx512() noexcept;

}  // namespace noisebench::khepera::lanes_detail
