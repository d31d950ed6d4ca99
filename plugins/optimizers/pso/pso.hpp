/// @file pso.hpp
/// The PSO family: standard and noise-resistant particle swarm optimization.
///
/// Pugh, J., Zhang, Y. & Martinoli, A. (2005). "Particle swarm optimization
/// for unsupervised robotic learning." IEEE Swarm Intelligence Symposium
/// (SIS 2005), pp. 92-99.
///
/// For particle i and dimension j, with r1, r2 ~ U[0, 1] drawn afresh per
/// particle and per dimension at every iteration:
///
///   v_ij <- w * ( v_ij + pw * r1 * (p_ij - x_ij) + nw * r2 * (p_n(i)j - x_ij) )
///   x_ij <- x_ij + v_ij
///
/// r1 and r2 come from one 64-bit draw of the algorithm stream per particle
/// and dimension (in the order i = 0..N-1, j = 0..D-1): r1 is its high 32 bits
/// and r2 its low 32 bits, each divided by 2^32, so both are uniform in [0, 1)
/// on a grid of 2^-32 (ample for a random weight). Drawing the generator once
/// instead of twice per pair halves the generator's work, which is most of
/// the cost of a move.
///
/// w multiplies the whole bracket (the paper's form, not the more common
/// w * v + c1 r1 (...) + c2 r2 (...)). p_i is particle i's personal best and
/// n(i) the neighbour (self included, see topology.hpp) whose personal best has
/// the best believed value.
///
/// Standard PSO evaluates the N positions as one batch per iteration and
/// replaces p_i when the observed value of x_i beats p_i's stored believed
/// value; believed values are never refreshed. The noise-resistant variant
/// (`reevaluate`: PSOmin with `worst`, PSOavg with `mean`) also evaluates the
/// N personal bests every iteration (a second batch) and sets each believed
/// value to the aggregate of every evaluation of that point since it became
/// the personal best. Order within an iteration: move, evaluate positions,
/// re-evaluate personal bests, compare and replace.
///
/// Departures from the paper, all documented in docs/pso.md: the boundary rule
/// for bounded problems (the paper does not state one), the velocity
/// initialisation range `v_init`, the extra topologies (global, von Neumann),
/// aggregations beyond worst and mean, and the initial iteration: reported as
/// iteration 0, as core's Observer contract asks; it evaluates the initial
/// positions, which become the personal bests, and costs N evaluations even
/// with re-evaluation. OptimizerResult::iterations counts the iterations after
/// it.
#pragma once

#include "topology.hpp"

#include <noisebench/aggregation.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/params.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace noisebench::pso {

/// How positions are kept inside the bounds of a bounded problem.
enum class Boundary {
  clamp,                ///< clamp the position, keep the velocity
  reflect,              ///< mirror the position at the wall, reverse that velocity component
  clamp_zero_velocity,  ///< clamp the position and zero that velocity component
  none,                 ///< no rule: particles fly outside the bounds and are evaluated there
};

/// When personal and neighbourhood bests are updated (`update`).
enum class Update {
  synchronous,   ///< after the whole swarm has moved and been evaluated
  asynchronous,  ///< particle by particle, as soon as each is evaluated
};

/// What a particle's neighbourhood attractor is (`neighbourhood_best`).
enum class Attractor {
  personal_best,  ///< the neighbours' personal best of best believed value
  position,       ///< the neighbours' current position of best observed value
};

/// How the random coefficients r1, r2 are drawn (`coefficients`).
enum class Coefficients {
  per_dimension,  ///< afresh for every particle and dimension
  per_particle,   ///< one pair per particle and iteration, shared by its dimensions
};

/// Parses "clamp", "reflect", "clamp_zero_velocity", "none".
Boundary parse_boundary(const std::string& s);

/// Resolved parameters of one PSO instance.
struct Settings {
  int swarm_size = 20;
  double w = 0.6;
  double pw = 2.0;
  double nw = 2.0;
  Topology topology = Topology::ring;
  int neighbours = 1;
  double v_init = 0.5;
  Boundary boundary = Boundary::clamp_zero_velocity;
  bool reevaluate = false;
  Aggregation aggregate = Aggregation::mean();
  int samples = 1;     ///< evaluations per position and iteration (pso_er's `samples`; 1 elsewhere)
  double v_max = 0.0;  ///< velocity clamp, fraction of the initialisation box's width (0: none)
  bool neighbourhood_self = true;
  Update update = Update::synchronous;
  Attractor neighbourhood_best = Attractor::personal_best;
  Coefficients coefficients = Coefficients::per_dimension;

  /// From parameters resolved against `schema()` (every field present;
  /// `samples` only in pso_er's schema, 1 when absent).
  static Settings from_json(const nlohmann::json& p);
};

/// The parameter schema shared by pso, pso_min and pso_avg (defaults: pso).
Schema schema();

/// pso_er's schema: schema() plus `samples` (default 5).
Schema er_schema();

/// Positions uniform in the initialisation box (from `init`, particle by
/// particle), velocities uniform in +-(upper - lower) v_init (from
/// `algorithm`), positions clamped into the bounds when there are any.
void initialise(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Box& init, const Box* bounds, const Settings& s,
                Rng& init_rng, Rng& algorithm);

/// Moves every particle once: the update rule with one 64-bit draw of `rng`
/// per particle and dimension, then the boundary rule (bounded problems).
/// `nbest[i]` is the column of p that particle i follows. Equivalent to the
/// general form below with g = p, no velocity limit and every particle.
void move_particles(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const std::vector<int>& nbest,
                    const Settings& s, const Box* bounds, Rng& rng) noexcept;

/// Moves particles first .. last - 1 once: particle i is pulled towards its
/// personal best p.col(i) and its neighbourhood attractor g.col(nbest[i]) (g
/// may be p, x itself or a copy of the positions); the new velocity is
/// clamped to +-vmax (per dimension; empty: no limit) before the position
/// moves; then the boundary rule (none with `boundary: none` or without
/// bounds). Draws: per dimension, one 64-bit draw per particle and dimension;
/// per particle, one per particle. Moving 0..k-1 then k..N-1 draws exactly
/// what moving 0..N-1 at once does.
void move_particles(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
                    const std::vector<int>& nbest, const Settings& s, const Box* bounds, const Eigen::VectorXd& vmax,
                    Rng& rng, Eigen::Index first, Eigen::Index last) noexcept;

/// The per-dimension velocity limit v_max (upper - lower) of the
/// initialisation box; empty when `v_max` is 0 (no limit).
Eigen::VectorXd velocity_limit(const Box& init, const Settings& s);

/// Index of the best of the first m believed values (ties: lowest index).
Eigen::Index best_index(const Eigen::VectorXd& believed, Eigen::Index m, Sense sense) noexcept;

/// Completes `result` from the first m personal bests `p` and their believed
/// values: the recommendation is the best of them, the population all m. With
/// m = 0 (nothing evaluated) the recommendation is the centre of `init` and
/// its believed value NaN. `why` becomes the result's message.
OptimizerResult finish_run(OptimizerResult result, const Eigen::MatrixXd& p, const Eigen::VectorXd& believed,
                           Eigen::Index m, const Box& init, Sense sense, const char* why);

/// One PSO instance (any member of the family).
class Pso final : public Optimizer {
 public:
  /// `name` is the component name, used in messages.
  Pso(const nlohmann::json& params, const std::string& name);

  /// Refuses a problem without bounds and without an initialisation box, or
  /// whose initialisation box is not finite and ordered.
  void check(const ProblemInfo& info) const override;

  OptimizerResult run(Objective& objective, RunContext& context) override;

  const Settings& settings() const noexcept { return s_; }

 private:
  std::string name_;
  Settings s_;
};

}  // namespace noisebench::pso
