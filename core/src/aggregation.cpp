#include <noisebench/aggregation.hpp>
#include <noisebench/params.hpp>
#include <noisebench/suggest.hpp>

#include <fmt/format.h>

namespace noisebench {

namespace {

std::string exponent_text(double s) {
  if (std::isinf(s)) return s > 0 ? "inf" : "-inf";
  return fmt::format("{}", s);
}

[[noreturn]] void bad_spec(const nlohmann::json& spec) {
  throw ParameterError("aggregate must be one of worst, best, mean, median or {\"power\": s}, got " + show_value(spec));
}

}  // namespace

Aggregation Aggregation::parse(const nlohmann::json& spec) {
  if (spec.is_string()) {
    const auto s = spec.get<std::string>();
    if (s == "worst") return worst();
    if (s == "best") return best();
    if (s == "mean") return mean();
    if (s == "median") return median();
    throw ParameterError("aggregate must be one of worst, best, mean, median or {\"power\": s}, got " +
                         show_value(spec) + did_you_mean_hint(s));
  }
  if (spec.is_object() && spec.size() == 1 && spec.contains("power")) {
    const auto& s = spec.at("power");
    if (s.is_number()) {
      const double v = s.get<double>();
      if (std::isnan(v)) bad_spec(spec);
      return power(v);
    }
    if (s.is_string()) {
      const auto t = s.get<std::string>();
      if (t == "inf" || t == "+inf") return power(std::numeric_limits<double>::infinity());
      if (t == "-inf") return power(-std::numeric_limits<double>::infinity());
    }
    throw ParameterError("aggregate power exponent must be a number, \"inf\" or \"-inf\", got " + show_value(s));
  }
  bad_spec(spec);
}

std::string Aggregation::did_you_mean_hint(const std::string& s) {
  return did_you_mean(s, {"worst", "best", "mean", "median"});
}

std::string Aggregation::name() const {
  switch (kind_) {
    case Kind::worst:
      return "worst";
    case Kind::best:
      return "best";
    case Kind::mean:
      return "mean";
    case Kind::median:
      return "median";
    case Kind::power:
      return "power(" + exponent_text(exponent_) + ")";
  }
  return "unknown";
}

nlohmann::json Aggregation::to_json() const {
  if (kind_ != Kind::power) return name();
  if (std::isinf(exponent_)) return nlohmann::json{{"power", exponent_text(exponent_)}};
  return nlohmann::json{{"power", exponent_}};
}

double Aggregation::combine(const ConstValuesRef& values, Sense sense) const {
  Accumulator acc(*this);
  acc.reserve(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) acc.add(values[i]);
  return acc.value(sense);
}

double Accumulator::value(Sense sense) const noexcept {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(count_);
  switch (agg_.kind()) {
    case Aggregation::Kind::worst:
      return sense == Sense::minimize ? max_ : min_;
    case Aggregation::Kind::best:
      return sense == Sense::minimize ? min_ : max_;
    case Aggregation::Kind::mean:
      return sum_ / n;
    case Aggregation::Kind::median: {
      const std::size_t mid = values_.size() / 2;
      const double upper = values_[mid];
      if (values_.size() % 2 == 1) return upper;
      return 0.5 * (values_[mid - 1] + upper);
    }
    case Aggregation::Kind::power: {
      const double s = agg_.exponent();
      if (s == -std::numeric_limits<double>::infinity()) return min_;
      if (s == std::numeric_limits<double>::infinity()) return max_;
      if (s == 0.0) return std::exp(power_sum_ / n);
      return std::pow(power_sum_ / n, 1.0 / s);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void Accumulator::throw_not_positive(double v) const {
  throw ParameterError("aggregate " + agg_.name() + ": the power mean is defined for positive values only, got " +
                       fmt::format("{}", v) + " (use worst, best, mean or median for values that can be <= 0)");
}

}  // namespace noisebench
