// The bbob and bbob_noisy components; see problems.hpp.
#include "problems.hpp"

#include "coco_noise.hpp"

#include <noisebench/error.hpp>

#include <fmt/format.h>

#include <stdexcept>

namespace noisebench::bbob {

namespace {

int int_param(const nlohmann::json& p, const char* name) { return p.at(name).get<int>(); }

/// Builds the function or rethrows check()'s message as a one-line ParameterError.
Function make(const char* component, int function, int instance, int dimension, bool noisy) {
  if (auto err = check(function, instance, dimension, noisy); !err.empty())
    throw ParameterError(fmt::format("{}: {}", component, err));
  return Function(function, instance, dimension);
}

ProblemInfo info_of(const Function& f) {
  ProblemInfo info;
  info.dimension = f.dimension();
  info.sense = Sense::minimize;
  info.init_box = Box{Eigen::VectorXd::Constant(f.dimension(), -5.0), Eigen::VectorXd::Constant(f.dimension(), 5.0)};
  info.optimum = f.f_opt();
  info.has_true_value = true;
  return info;
}

// The host names the component in front of the message.
void check_batch(const Function& f, const CandidatesRef& x, const ValuesRef& out) {
  if (x.rows() != f.dimension() || out.size() != x.cols())
    throw EvaluationError(fmt::format("a batch must have {} rows and one value per column, got {} x {} and {} values",
                                      f.dimension(), x.rows(), x.cols(), out.size()));
}

/// sum max(0, |x_i| - 5)^2 (bbob-noisy's f_pen).
double penalty(const double* x, int n) {
  double p = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = std::abs(x[i]) - 5.0;
    if (t > 0.0) p += t * t;
  }
  return p;
}

}  // namespace

Schema schema(bool noisy) {
  Schema s;
  Param function =
      noisy ? Param::integer("function", 101, "bbob-noisy function id, 101-130; docs/bbob.md lists them")
                  .at_least(101)
                  .at_most(130)
            : Param::integer("function", 1, "bbob function id, 1-24; docs/bbob.md lists them").at_least(1).at_most(24);
  s.add(function);
  s.add(Param::integer("instance", 1,
                       "COCO instance number (x_opt, f_opt and rotations from seed function + 10000 instance)")
            .at_least(1)
            .at_most(kMaxInstance));
  s.add(Param::integer("dimension", 10, "number of variables (COCO's standard: 2, 3, 5, 10, 20, 40)")
            .at_least(2)
            .at_most(kMaxDimension));
  if (noisy) {
    s.add(Param::choice("rule", "coco", {"coco", "2009"},
                        "coco: COCO's C code (every value perturbed, + 1.01e-8); 2009: the 2009 document "
                        "(values within 1e-8 of f_opt noise-free)"));
  }
  return s;
}

NoiseFamily noise_family(int id) noexcept {
  switch ((id - 101) % 3) {
    case 0:
      return NoiseFamily::gaussian;
    case 1:
      return NoiseFamily::uniform;
    default:
      return NoiseFamily::cauchy;
  }
}

BbobProblem::BbobProblem(const nlohmann::json& p)
    : BbobProblem(int_param(p, "function"), int_param(p, "instance"), int_param(p, "dimension")) {}

BbobProblem::BbobProblem(int function, int instance, int dimension)
    : f_(make("bbob", function, instance, dimension, false)) {}

ProblemInfo BbobProblem::info() const { return info_of(f_); }

void BbobProblem::evaluate(const CandidatesRef& x, ValuesRef out, Rng& /*rng*/) { evaluate_true(x, out); }

void BbobProblem::evaluate_true(const CandidatesRef& x, ValuesRef out) {
  check_batch(f_, x, out);
  for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = f_.value(x.col(j).data());
}

BbobNoisyProblem::BbobNoisyProblem(const nlohmann::json& p)
    : BbobNoisyProblem(int_param(p, "function"), int_param(p, "instance"), int_param(p, "dimension"),
                       p.value("rule", std::string("coco")) == "2009") {}

BbobNoisyProblem::BbobNoisyProblem(int function, int instance, int dimension, bool rule_2009)
    : f_(make("bbob_noisy", function, instance, dimension, true)),
      family_(noise_family(function)),
      rule_2009_(rule_2009) {
  const bool hard = severe(function);
  switch (family_) {
    case NoiseFamily::gaussian:
      a_ = hard ? 1.0 : 0.01;  // beta
      break;
    case NoiseFamily::uniform:
      a_ = coco_noise::uniform_alpha(hard, dimension);  // alpha
      b_ = hard ? 1.0 : 0.01;                           // beta
      break;
    case NoiseFamily::cauchy:
      a_ = hard ? 1.0 : 0.01;  // alpha
      b_ = hard ? 0.2 : 0.05;  // p
      break;
  }
}

ProblemInfo BbobNoisyProblem::info() const {
  ProblemInfo info = info_of(f_);
  info.stochastic = true;
  return info;
}

double BbobNoisyProblem::observe(double f_true, const double* x, Rng& rng) const {
  const double f_opt = f_.f_opt();
  const double g = f_true - f_opt;
  const double pen = 100.0 * penalty(x, f_.dimension());
  if (rule_2009_ && !(g >= coco_noise::kThreshold)) return f_true + pen;
  double noisy = 0.0;
  switch (family_) {
    case NoiseFamily::gaussian:
      noisy = coco_noise::gaussian(g, a_, rng);
      break;
    case NoiseFamily::uniform:
      noisy = coco_noise::uniform(g, a_, b_, rng);
      break;
    case NoiseFamily::cauchy:
      noisy = coco_noise::cauchy(g, a_, b_, rng);
      break;
  }
  return noisy + coco_noise::kOffset + f_opt + pen;
}

void BbobNoisyProblem::evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) {
  check_batch(f_, x, out);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const double* xj = x.col(j).data();
    out[j] = observe(f_.value(xj), xj, rng);
  }
}

void BbobNoisyProblem::evaluate_true(const CandidatesRef& x, ValuesRef out) {
  check_batch(f_, x, out);
  for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = f_.value(x.col(j).data());
}

}  // namespace noisebench::bbob
