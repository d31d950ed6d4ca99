// noisebench evaluate: evaluates given points with any problem component and
// prints one value per line, at full precision (the shortest text that reads
// back as the same double). It is how a plugin author checks a problem
// against another implementation:
//
//   printf '0 0\n1 2\n' | noisebench evaluate bbob --params '{"function": 3, "dimension": 2}'
//
// A point is one line: whitespace-separated numbers, or a JSON array. Blank
// lines and lines starting with '#' are skipped. Every point is checked before
// the first evaluation; a bad one is a one-line error naming its line (exit 2),
// as is a problem that throws on them.
// Without --true the problem's evaluate() is called with an Rng seeded by
// --seed (the noise of an intrinsically stochastic problem); with --true its
// noise-free evaluate_true(). All points go in one batch, in file order.
#include "commands/evaluate.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/params.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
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

/// --params: a JSON object.
nlohmann::json parse_params(const std::string& text) {
  // As a matrix is read: malformed JSON says where, and a key given twice
  // is refused, not the last one kept.
  const nlohmann::json params = parse_json_text(text, "evaluate: --params");
  if (!params.is_object()) {
    throw ConfigError(fmt::format("evaluate: --params must be a JSON object, got {}", show_value(params)));
  }
  return params;
}

/// Every point of the input, each checked, in file order.
struct Points {
  std::vector<double> coordinates;  ///< column after column
  std::size_t count = 0;
};

Points read_points(const EvaluateOptions& o, int dimension) {
  std::ifstream file;
  const bool from_stdin = o.points == "-";
  if (!from_stdin) {
    std::error_code ec;
    if (std::filesystem::is_directory(o.points, ec)) {
      throw ConfigError(fmt::format("evaluate: --points must name a readable file, got the directory {}", o.points));
    }
    file.open(o.points);
    if (!file) throw ConfigError(fmt::format("evaluate: --points must name a readable file, got {}", o.points));
  }
  std::istream& in = from_stdin ? std::cin : file;
  const std::string source = from_stdin ? "stdin" : o.points;
  Points points;
  std::string line;
  // A point's line is at most 64 bytes a coordinate (a double in full takes
  // 24): a longer one is not a point, and reading on (a file without line
  // breaks, /dev/zero) would only fill the memory.
  const std::size_t max_line = 64 * (static_cast<std::size_t>(dimension) + 1) + 4096;
  const auto next_line = [&](std::size_t number) {
    line.clear();
    std::streambuf* buf = in.rdbuf();
    for (int c; (c = buf->sbumpc()) != std::char_traits<char>::eof();) {
      if (c == '\n') return true;
      if (line.size() == max_line) {
        throw ConfigError(fmt::format("evaluate: line {} of {} must be at most {} bytes ({} coordinates), got more",
                                      number, source, max_line, dimension));
      }
      line.push_back(static_cast<char>(c));
    }
    return !line.empty();
  };
  for (std::size_t number = 1; next_line(number); ++number) {
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = fmt::format("line {} of {}", number, source);
    const std::vector<double> x = parse_point(line, where);
    if (static_cast<int>(x.size()) != dimension) {
      throw ConfigError(fmt::format("evaluate: {} must have {} coordinates ({}'s dimension), got {}", where, dimension,
                                    o.component, x.size()));
    }
    points.coordinates.insert(points.coordinates.end(), x.begin(), x.end());
    ++points.count;
  }
  if (points.count == 0) {
    throw ConfigError(fmt::format("evaluate: {} must hold at least one point, got none", source));
  }
  return points;
}

}  // namespace

int evaluate_command(const EvaluateOptions& o, const Globals& g) {
  const nlohmann::json params = parse_params(o.params);
  const auto reg = g.registry();
  auto problem = reg->make_problem(o.component, params);
  const ProblemInfo info = problem->info();
  if (o.true_value && !info.has_true_value) {
    throw ConfigError(
        fmt::format("evaluate: --true needs a problem with a noise-free value, got {} (it has none)", o.component));
  }
  const Points points = read_points(o, info.dimension);

  const auto count = static_cast<Eigen::Index>(points.count);
  const Eigen::Map<const Eigen::MatrixXd> batch(points.coordinates.data(), info.dimension, count);
  Eigen::VectorXd values(count);
  try {
    if (o.true_value) {
      problem->evaluate_true(batch, values);
    } else {
      Rng rng(o.seed);
      problem->evaluate(batch, values, rng);
    }
  } catch (const EvaluationError& e) {
    // The problem failed on these points (the host's message names it): the
    // command's input is at fault, as for replay, not noisebench.
    throw ConfigError(fmt::format("evaluate: {}", e.what()));
  }
  std::string out;
  for (Eigen::Index i = 0; i < values.size(); ++i) out += fmt::format("{}\n", values[i]);
  std::cout << out << std::flush;
  return kExitOk;
}

}  // namespace noisebench::cli
