// Targets, ERT with restart-simulated bootstrap ranges, runtime ECDFs (anytime.hpp).
#include <noisebench/error.hpp>
#include <noisebench/params.hpp>
#include <noisebench/reports/anytime.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

using nlohmann::json;

namespace noisebench::reports {

namespace {

[[noreturn]] void bad(const std::string& subject, const std::string& field, const std::string& rule, const json& v) {
  throw ConfigError(fmt::format("{}: {} must {}, got {}", subject, field, rule, v.dump()));
}

/// Uniform index in [0, n) from a 64-bit generator (Lemire's multiply-shift;
/// the bias for n << 2^64 is negligible and, unlike std::uniform_int_distribution,
/// the result is the same with every standard library).
__extension__ typedef unsigned __int128 Wide;
std::size_t draw(std::mt19937_64& g, std::size_t n) {
  return static_cast<std::size_t>((static_cast<Wide>(g()) * n) >> 64);
}

}  // namespace

void validate_anytime_options(const AnytimeOptions& o, const std::string& subject) {
  if (o.per_decade < 1 || o.per_decade > 100) bad(subject, "targets per decade", "be in [1, 100]", o.per_decade);
  if (!std::isfinite(o.from_exponent) || !std::isfinite(o.to_exponent) || o.from_exponent < o.to_exponent) {
    bad(subject, "target range", "go from a larger to a smaller delta-f exponent (e.g. 2 to -8)",
        json::array({o.from_exponent, o.to_exponent}));
  }
  if ((o.from_exponent - o.to_exponent) * o.per_decade > 2000) {
    bad(subject, "target range", "give at most 2000 targets", json::array({o.from_exponent, o.to_exponent}));
  }
  for (double t : o.absolute) {
    if (!std::isfinite(t)) bad(subject, "targets", "be finite numbers", t);
  }
  for (auto b : o.budgets) {
    if (b < 1) bad(subject, "budgets", "be positive evaluation counts", b);
  }
  if (o.bootstrap_samples < 10) bad(subject, "bootstrap samples", "be at least 10", o.bootstrap_samples);
}

namespace {

/// The matrix's form of a refusal: "m.json: report.budgets must hold
/// positive integers, got 0 (at /report/budgets/0)".
[[noreturn]] void bad_at(const std::string& file, const std::string& pointer, const std::string& rule, const json& v) {
  // The field is the pointer without array indices: report.budgets.
  std::string field;
  std::size_t start = 1;
  while (start <= pointer.size()) {
    const std::size_t end = std::min(pointer.find('/', start), pointer.size());
    const std::string token = pointer.substr(start, end - start);
    if (token.find_first_not_of("0123456789") != std::string::npos) field += (field.empty() ? "" : ".") + token;
    start = end + 1;
  }
  throw ConfigError(fmt::format("{}: {} must {}, got {} (at {})", file, field, rule, show_value(v), pointer));
}

double number_at(const json& v, const std::string& file, const std::string& pointer) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad_at(file, pointer, "be a finite number", v);
  return v.get<double>();
}

}  // namespace

AnytimeOptions parse_anytime_options(const json& report, const std::string& file, AnytimeOptions o) {
  if (report.is_null()) return o;
  if (!report.is_object()) bad_at(file, "/report", "be an object", report);
  for (const auto& [k, v] : report.items()) {
    if (k != "targets" && k != "budgets") {
      throw ConfigError(fmt::format("{}: unknown field '{}' at /report (allowed: targets, budgets)", file, k));
    }
  }
  if (report.contains("targets")) {
    const json& t = report.at("targets");
    if (!t.is_object()) bad_at(file, "/report/targets", "be an object", t);
    for (const auto& [k, v] : t.items()) {
      if (k != "per_decade" && k != "from" && k != "to" && k != "values") {
        throw ConfigError(
            fmt::format("{}: unknown field '{}' at /report/targets (allowed: per_decade, from, to, values)", file, k));
      }
    }
    if (t.contains("values") && (t.contains("per_decade") || t.contains("from") || t.contains("to"))) {
      bad_at(file, "/report/targets", "give either values or the grid's per_decade, from and to, not both", t);
    }
    if (t.contains("per_decade")) {
      const json& v = t.at("per_decade");
      if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() > 100) {
        bad_at(file, "/report/targets/per_decade", "be an integer in [1, 100]", v);
      }
      o.per_decade = v.get<int>();
    }
    if (t.contains("from")) o.from_exponent = number_at(t.at("from"), file, "/report/targets/from");
    if (t.contains("to")) o.to_exponent = number_at(t.at("to"), file, "/report/targets/to");
    if (o.from_exponent < o.to_exponent) {
      const bool to_given = t.contains("to");
      bad_at(
          file, to_given ? "/report/targets/to" : "/report/targets/from",
          to_given
              ? fmt::format("be <= from ({}): the grid runs from the larger to the smaller exponent", o.from_exponent)
              : fmt::format("be >= to ({}): the grid runs from the larger to the smaller exponent", o.to_exponent),
          to_given ? t.at("to") : t.at("from"));
    }
    if (t.contains("values")) {
      const json& v = t.at("values");
      if (!v.is_array() || v.empty()) bad_at(file, "/report/targets/values", "be a non-empty array of numbers", v);
      o.absolute.clear();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string at = fmt::format("/report/targets/values/{}", i);
        const double x = number_at(v[i], file, at);
        if (std::find(o.absolute.begin(), o.absolute.end(), x) != o.absolute.end()) {
          bad_at(file, at, "hold each target once", v[i]);
        }
        o.absolute.push_back(x);
      }
    }
  }
  if (report.contains("budgets")) {
    const json& b = report.at("budgets");
    if (!b.is_array() || b.empty()) bad_at(file, "/report/budgets", "be a non-empty array of evaluation counts", b);
    o.budgets.clear();
    for (std::size_t i = 0; i < b.size(); ++i) {
      const json& x = b[i];
      const std::string at = fmt::format("/report/budgets/{}", i);
      if (!x.is_number_integer() || x.get<std::int64_t>() < 1) bad_at(file, at, "hold positive integers", x);
      if (std::find(o.budgets.begin(), o.budgets.end(), x.get<std::int64_t>()) != o.budgets.end()) {
        bad_at(file, at, "hold each budget once", x);
      }
      o.budgets.push_back(x.get<std::int64_t>());
    }
  }
  validate_anytime_options(o, file + ": report");
  return o;
}

std::vector<double> delta_grid(const AnytimeOptions& o) {
  std::vector<double> out;
  // Integer steps so that 10^-8 is exactly the last target, as in COCO.
  const long steps = std::lround((o.from_exponent - o.to_exponent) * o.per_decade);
  for (long k = 0; k <= steps; ++k)
    out.push_back(std::pow(10.0, o.from_exponent - static_cast<double>(k) / o.per_decade));
  return out;
}

RunCurve make_curve(const std::vector<TracePoint>& trace, std::int64_t total, Sense sense, bool ok, bool use_believed) {
  RunCurve c;
  c.total = total;
  c.ok = ok;
  if (!ok) return c;
  for (const auto& p : trace) {
    const double y = use_believed ? p.believed : p.true_value;
    if (!std::isfinite(y)) continue;
    if (!c.best.empty() && !better(sense, y, c.best.back())) continue;
    // A recommendation reported before any evaluation (the start mean of a
    // CMA-ES, say) counts from the first evaluation: a runtime is at least 1.
    const std::int64_t at = std::max<std::int64_t>(p.evaluations, 1);
    if (!c.evaluations.empty() && at <= c.evaluations.back()) {
      c.best.back() = y;  // an improvement at the same count replaces the row
    } else {
      c.evaluations.push_back(at);
      c.best.push_back(y);
    }
  }
  if (!c.evaluations.empty()) c.total = std::max(c.total, c.evaluations.back());
  return c;
}

std::optional<std::int64_t> hitting_time(const RunCurve& c, double target, Sense sense) {
  // best is monotone: binary search for the first point at least as good as target.
  const auto reached = [&](double y) { return sense == Sense::minimize ? y <= target : y >= target; };
  if (c.best.empty() || !reached(c.best.back())) return std::nullopt;
  std::size_t lo = 0, hi = c.best.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (reached(c.best[mid]))
      hi = mid;
    else
      lo = mid + 1;
  }
  return c.evaluations[lo];
}

double value_at(const RunCurve& c, std::int64_t budget) {
  const auto it = std::upper_bound(c.evaluations.begin(), c.evaluations.end(), budget);
  if (it == c.evaluations.begin()) return NAN;
  return c.best[static_cast<std::size_t>(it - c.evaluations.begin()) - 1];
}

ErtEstimate estimate_ert(const std::vector<RunCurve>& runs, double target, Sense sense, std::uint64_t seed,
                         int samples) {
  ErtEstimate e;
  e.target = target;
  e.runs = static_cast<int>(runs.size());
  if (runs.empty()) {
    e.ert = e.lo = e.hi = NAN;
    return e;
  }
  std::vector<double> hit, miss;  // hitting times of successful runs, costs of unsuccessful ones
  double spent = 0;
  for (const auto& r : runs) {
    const auto t = hitting_time(r, target, sense);
    if (t) {
      hit.push_back(static_cast<double>(*t));
      spent += static_cast<double>(*t);
    } else {
      miss.push_back(static_cast<double>(r.total));
      spent += static_cast<double>(r.total);
    }
  }
  e.successes = static_cast<int>(hit.size());
  if (hit.empty()) return e;
  e.ert = spent / static_cast<double>(hit.size());
  if (miss.empty() && std::all_of(hit.begin(), hit.end(), [&](double h) { return h == hit.front(); })) {
    e.lo = e.hi = hit.front();  // every draw gives the same runtime
    return e;
  }
  std::mt19937_64 g(seed);
  std::vector<double> simulated(static_cast<std::size_t>(samples));
  const std::size_t n = runs.size();
  for (auto& s : simulated) {
    double cost = 0;
    for (;;) {
      const std::size_t k = draw(g, n);
      if (k < hit.size()) {
        cost += hit[k];
        break;
      }
      cost += miss[k - hit.size()];
    }
    s = cost;
  }
  std::sort(simulated.begin(), simulated.end());
  const auto q = [&](double p) {
    const double pos = p * static_cast<double>(simulated.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, simulated.size() - 1);
    return simulated[i] + (pos - static_cast<double>(i)) * (simulated[j] - simulated[i]);
  };
  e.lo = q(0.1);
  e.hi = q(0.9);
  return e;
}

std::vector<EcdfPoint> ecdf(std::vector<double> runtimes, const std::vector<double>& grid) {
  std::sort(runtimes.begin(), runtimes.end());
  std::vector<EcdfPoint> out;
  if (runtimes.empty()) return out;
  for (double x : grid) {
    const auto n = std::upper_bound(runtimes.begin(), runtimes.end(), x) - runtimes.begin();
    out.push_back({x, static_cast<double>(n) / static_cast<double>(runtimes.size())});
  }
  return out;
}

std::vector<double> log_grid(double lo, double hi, int points) {
  std::vector<double> out;
  if (!(lo > 0) || !(hi >= lo) || points < 2) return {lo};
  const double a = std::log10(lo), b = std::log10(hi);
  for (int k = 0; k < points; ++k) out.push_back(std::pow(10.0, a + (b - a) * k / (points - 1)));
  out.back() = hi;
  return out;
}

std::string bbob_group(const CellInfo& c) {
  if (c.problem_plugin != "bbob" && c.problem_plugin != "bbob_noisy") return "";
  if (!c.problem_params.is_object() || !c.problem_params.contains("function")) return "";
  const json& f = c.problem_params.at("function");
  if (!f.is_number_integer()) return "";
  const int id = f.get<int>();
  if (c.problem_plugin == "bbob") {
    if (id >= 1 && id <= 5) return "separable";
    if (id >= 6 && id <= 9) return "moderate";
    if (id >= 10 && id <= 14) return "ill-conditioned";
    if (id >= 15 && id <= 19) return "multimodal";
    if (id >= 20 && id <= 24) return "weakly structured";
    return "";
  }
  if (id >= 101 && id <= 106) return "moderate noise";
  if (id >= 107 && id <= 121) return "severe noise";
  if (id >= 122 && id <= 130) return "severe noise multimodal";
  return "";
}

}  // namespace noisebench::reports
