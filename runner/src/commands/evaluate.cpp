// noisebench evaluate: evaluates given points with any problem component and
// prints one value per line, at full precision (the shortest text that reads
// back as the same double). It is how a plugin author checks a problem
// against another implementation:
//
//   printf '0 0\n1 2\n' | noisebench evaluate bbob --params '{"function": 3, "dimension": 2}'
//
// A point is one line: whitespace-separated numbers, or a JSON array. Blank
// lines and lines starting with '#' are skipped. Every point is checked before
// the first evaluation; a bad one is a one-line error naming its line (exit 2).
// Without --true the problem's evaluate() is called with an Rng seeded by
// --seed (the noise of an intrinsically stochastic problem); with --true its
// noise-free evaluate_true(). All points go in one batch, in file order.
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/params.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace noisebench::cli {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Parses one number token; false when it is not a finite number.
bool parse_number(const std::string& token, double& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last && std::isfinite(out);
}

/// The coordinates of one line (`where` is "line N of FILE" for messages).
std::vector<double> parse_point(const std::string& line, const std::string& where) {
  std::vector<double> x;
  if (line.front() == '[') {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error&) {
      throw ConfigError(fmt::format("evaluate: {} must be a JSON array of numbers, got {}", where, show_value(line)));
    }
    if (!j.is_array()) {
      throw ConfigError(fmt::format("evaluate: {} must be a JSON array of numbers, got {}", where, show_value(j)));
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) {
        throw ConfigError(fmt::format("evaluate: coordinate {} on {} must be a finite number, got {}", i + 1, where,
                                      show_value(j[i])));
      }
      x.push_back(j[i].get<double>());
    }
    return x;
  }
  std::istringstream in(line);
  std::string token;
  while (in >> token) {
    double v = 0.0;
    if (!parse_number(token, v)) {
      throw ConfigError(fmt::format("evaluate: coordinate {} on {} must be a finite number, got {}", x.size() + 1,
                                    where, show_value(token)));
    }
    x.push_back(v);
  }
  return x;
}

}  // namespace

void add_evaluate_command(CLI::App& app, Globals& g) {
  struct Options {
    std::string component;
    std::string params = "{}";
    std::string points = "-";
    bool true_value = false;
    std::uint64_t seed = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("evaluate", "evaluate points with a problem component, one value per line");
  cmd->add_option("component", o->component, "problem component (see noisebench list)")->required();
  cmd->add_option("--params", o->params, "the component's parameters as a JSON object (default {})");
  cmd->add_option("--points", o->points, "file of points, one per line (numbers or a JSON array); - for stdin");
  cmd->add_flag("--true", o->true_value, "print the noise-free value (evaluate_true) instead of evaluate");
  cmd->add_option("--seed", o->seed, "seed of the problem's Rng for evaluate (default 0)");
  cmd->callback([&g, o] {
    nlohmann::json params;
    try {
      params = nlohmann::json::parse(o->params);
    } catch (const nlohmann::json::parse_error&) {
      throw ConfigError(fmt::format("evaluate: --params must be a JSON object, got {}", show_value(o->params)));
    }
    if (!params.is_object()) {
      throw ConfigError(fmt::format("evaluate: --params must be a JSON object, got {}", show_value(params)));
    }
    const auto reg = g.registry();
    auto problem = reg->make_problem(o->component, params);
    const ProblemInfo info = problem->info();
    if (o->true_value && !info.has_true_value) {
      throw ConfigError(
          fmt::format("evaluate: --true needs a problem with a noise-free value, got {} (it has none)", o->component));
    }

    std::ifstream file;
    const bool from_stdin = o->points == "-";
    if (!from_stdin) {
      file.open(o->points);
      if (!file) throw ConfigError(fmt::format("evaluate: --points must name a readable file, got {}", o->points));
    }
    std::istream& in = from_stdin ? std::cin : file;
    const std::string source = from_stdin ? "stdin" : o->points;
    std::vector<double> all;
    std::string line;
    std::size_t count = 0;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
      line = trim(line);
      if (line.empty() || line.front() == '#') continue;
      const std::string where = fmt::format("line {} of {}", number, source);
      const std::vector<double> x = parse_point(line, where);
      if (static_cast<int>(x.size()) != info.dimension) {
        throw ConfigError(fmt::format("evaluate: {} must have {} coordinates ({}'s dimension), got {}", where,
                                      info.dimension, o->component, x.size()));
      }
      all.insert(all.end(), x.begin(), x.end());
      ++count;
    }
    if (count == 0) throw ConfigError(fmt::format("evaluate: {} must hold at least one point, got none", source));

    const Eigen::Map<const Eigen::MatrixXd> batch(all.data(), info.dimension, static_cast<Eigen::Index>(count));
    Eigen::VectorXd values(static_cast<Eigen::Index>(count));
    if (o->true_value) {
      problem->evaluate_true(batch, values);
    } else {
      Rng rng(o->seed);
      problem->evaluate(batch, values, rng);
    }
    std::string out;
    for (Eigen::Index i = 0; i < values.size(); ++i) out += fmt::format("{}\n", values[i]);
    std::cout << out << std::flush;
  });
}

}  // namespace noisebench::cli
