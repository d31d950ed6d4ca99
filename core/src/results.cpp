#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <noisebench/params.hpp>
#include <noisebench/rng.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <climits>
#include <cmath>
#include <map>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench {

namespace {

// JSON has no NaN: store non-finite numbers as null and read them back as NaN.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::numeric_limits<double>::quiet_NaN();
  return j.at(key).get<double>();
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

[[noreturn]] void write_error(const fs::path& path, int err) {
  if (err == ELOOP) {
    throw ConfigError(
        fmt::format("{}: is a symbolic link; noisebench does not write through links in a results or "
                    "report directory: remove it or choose another output directory",
                    path.string()));
  }
  if (err == EACCES || err == EROFS || err == EPERM || err == ENOSPC || err == ENAMETOOLONG || err == ENOTDIR ||
      err == EISDIR || err == EDQUOT) {
    throw ConfigError(fmt::format("{}: cannot write: {}", path.string(), std::strerror(err)));
  }
  throw Error(fmt::format("{}: cannot write: {}", path.string(), std::strerror(err)));
}

void write_all(int fd, const std::string& text, const fs::path& path) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      write_error(path, errno);
    }
    written += static_cast<std::size_t>(n);
  }
}

/// A short, single-line excerpt of a stored line for messages.
std::string excerpt(std::string_view text) {
  std::string s;
  for (char c : text.substr(0, 40)) s += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  return text.size() > 40 ? s + "..." : s;
}

// ---- checking one line of runs.jsonl ----

const char* const kStatuses[] = {"ok", "failed", "crashed"};

std::optional<std::string> check_record(const json& j, const StoreLayout& layout) {
  if (!j.is_object()) return fmt::format("a record must be a JSON object, got {}", show_value(j));
  const auto natural = [&](const char* key, bool required) -> std::optional<std::string> {
    if (!j.contains(key)) {
      if (required) return fmt::format("{} must be given", key);
      return std::nullopt;
    }
    const json& v = j.at(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      return fmt::format("{} must be an integer >= 0, got {}", key, show_value(v));
    }
    return std::nullopt;
  };
  for (const auto& [key, required] : {std::pair{"cell", true},
                                      {"run", true},
                                      {"seed", false},
                                      {"evaluations", false},
                                      {"budget", false},
                                      {"iterations", false}}) {
    if (auto e = natural(key, required)) return e;
  }
  if (j.at("run").get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    return fmt::format("run must be < 2^31, got {}", show_value(j.at("run")));
  }
  for (const char* key : {"evaluations", "budget", "iterations"}) {
    if (j.contains(key) && j.at(key).get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
      return fmt::format("{} must be < 2^63, got {}", key, show_value(j.at(key)));
    }
  }
  for (const char* key : {"problem", "noise", "optimizer", "status", "assessment", "trace", "error"}) {
    if (j.contains(key) && !j.at(key).is_string())
      return fmt::format("{} must be a string, got {}", key, show_value(j.at(key)));
  }
  if (!j.contains("status")) return std::string("status must be given");
  const std::string status = j.at("status").get<std::string>();
  if (std::find(std::begin(kStatuses), std::end(kStatuses), status) == std::end(kStatuses)) {
    return fmt::format("status must be one of ok, failed, crashed, got {}", show_value(j.at("status")));
  }
  if (!j.contains("value")) return std::string("value must be given (a number, or null)");
  for (const char* key : {"value", "believed", "population_mean", "wall_s"}) {
    if (j.contains(key) && !j.at(key).is_number() && !j.at(key).is_null()) {
      return fmt::format("{} must be a number or null, got {}", key, show_value(j.at(key)));
    }
  }
  if (j.contains("recommendation")) {
    const json& r = j.at("recommendation");
    if (!r.is_array()) return fmt::format("recommendation must be an array of numbers, got {}", show_value(r));
    for (const auto& v : r) {
      if (!v.is_number() && !v.is_null()) {
        return fmt::format("recommendation must be an array of numbers, got an element {}", show_value(v));
      }
    }
  }
  if (j.contains("trace")) {
    const fs::path t(j.at("trace").get<std::string>());
    bool up = false;
    for (const auto& part : t) up = up || part == "..";
    if (t.is_absolute() || up) {
      return fmt::format("trace must be a path inside the store, got {}", show_value(j.at("trace")));
    }
  }
  const auto cell = j.at("cell").get<std::uint64_t>();
  const auto run = j.at("run").get<std::uint64_t>();
  if (layout.cells && cell >= *layout.cells) {
    return fmt::format("cell must be < {} (the matrix's cells), got {}", *layout.cells, cell);
  }
  if (layout.runs && run >= static_cast<std::uint64_t>(*layout.runs)) {
    return fmt::format("run must be < {} (the matrix's runs per cell), got {}", *layout.runs, run);
  }
  if (cell < layout.labels.size()) {
    const auto& l = layout.labels[cell];
    for (const auto& [key, want] : {std::pair<const char*, const std::string&>{"problem", l.problem},
                                    {"noise", l.noise},
                                    {"optimizer", l.optimizer}}) {
      if (!want.empty() && j.contains(key) && j.at(key).get<std::string>() != want) {
        return fmt::format("{} must be {} (cell {}'s label), got {}", key, show_value(json(want)), cell,
                           show_value(j.at(key)));
      }
    }
    if (layout.seed && !l.key.empty() && j.contains("seed")) {
      const std::uint64_t want = run_seed(*layout.seed, l.key, run);
      if (j.at("seed").get<std::uint64_t>() != want) {
        return fmt::format("seed must be {} (the seed of cell {} run {} of this matrix), got {}", want, cell, run,
                           show_value(j.at("seed")));
      }
    }
  }
  return std::nullopt;
}

}  // namespace

int open_for_writing(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | flags, 0644);
  if (fd < 0) write_error(path, errno);
  return fd;
}

void refuse_symlinks(const fs::path& root, const fs::path& path) {
  std::error_code ec;
  fs::path p = path;
  const fs::path stop = root.lexically_normal();
  for (int i = 0; i < 64 && !p.empty(); ++i) {
    if (fs::is_symlink(p, ec)) write_error(p, ELOOP);
    if (p.lexically_normal() == stop || p == p.parent_path()) break;
    p = p.parent_path();
  }
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  if (fs::is_symlink(path)) write_error(path, ELOOP);
  const int fd = open_for_writing(tmp, O_TRUNC);
  try {
    write_all(fd, text, tmp);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) write_error(path, ec.value());
}

json RunRecord::to_json() const {
  json j{{"cell", cell},
         {"problem", problem},
         {"noise", noise},
         {"optimizer", optimizer},
         {"run", run},
         {"seed", seed},
         {"status", status},
         {"evaluations", evaluations},
         {"budget", budget},
         {"iterations", iterations},
         {"value", number(value)},
         {"believed", number(believed)},
         {"population_mean", population_mean ? number(*population_mean) : json(nullptr)},
         {"recommendation", recommendation},
         {"assessment", assessment},
         {"trace", trace},
         {"wall_s", wall_s}};
  if (!error.empty()) j["error"] = error;
  if (!message.empty()) j["message"] = message;
  return j;
}

RunRecord RunRecord::from_json(const json& j) {
  RunRecord r;
  r.cell = j.at("cell").get<std::size_t>();
  r.problem = j.value("problem", "");
  r.noise = j.value("noise", "");
  r.optimizer = j.value("optimizer", "");
  r.run = j.at("run").get<int>();
  r.seed = j.value("seed", std::uint64_t{0});
  r.status = j.value("status", "ok");
  r.evaluations = j.value("evaluations", std::int64_t{0});
  r.budget = j.value("budget", std::int64_t{0});
  r.iterations = j.value("iterations", std::int64_t{0});
  r.value = number_of(j, "value");
  r.believed = number_of(j, "believed");
  if (j.contains("population_mean") && !j.at("population_mean").is_null()) {
    r.population_mean = j.at("population_mean").get<double>();
  }
  if (j.contains("recommendation") && j.at("recommendation").is_array()) {
    for (const auto& v : j.at("recommendation")) r.recommendation.push_back(v.is_null() ? NAN : v.get<double>());
  }
  r.assessment = j.value("assessment", "");
  r.trace = j.value("trace", "");
  r.wall_s = j.value("wall_s", 0.0);
  r.error = j.value("error", "");
  r.message = j.value("message", "");
  return r;
}

StoreLayout StoreLayout::of(const Matrix& matrix) {
  StoreLayout l;
  l.cells = matrix.cells.size();
  l.runs = matrix.runs;
  l.seed = matrix.seed;
  for (const auto& c : matrix.cells) l.labels.push_back({c.key, c.problem.label, c.noise.label, c.optimizer.label});
  return l;
}

StoreLayout StoreLayout::read(const fs::path& dir) {
  std::error_code ec;
  const json cells = fs::is_regular_file(dir / "cells.json", ec) ? read_json_file(dir / "cells.json") : json(nullptr);
  const json matrix =
      fs::is_regular_file(dir / "matrix.json", ec) ? read_json_file(dir / "matrix.json") : json(nullptr);
  return from_documents(cells, matrix, (dir / "cells.json").string());
}

StoreLayout StoreLayout::from_documents(const json& c, const json& m, const std::string& where) {
  StoreLayout l;
  if (!c.is_null()) {
    if (!c.is_object() || !c.contains("cells") || !c.at("cells").is_array()) {
      throw ConfigError(fmt::format("{}: cells must be an array of the store's cells, got {}", where,
                                    c.is_object() && c.contains("cells") ? show_value(c.at("cells")) : "nothing"));
    }
    l.cells = c.at("cells").size();
    if (c.contains("runs")) {
      const json& r = c.at("runs");
      if (!r.is_number_unsigned() || r.get<std::uint64_t>() > static_cast<std::uint64_t>(INT_MAX)) {
        throw ConfigError(fmt::format("{}: runs must be an integer >= 0, got {}", where, show_value(r)));
      }
      l.runs = r.get<int>();
    }
    for (const auto& cell : c.at("cells")) {
      StoreLayout::CellLabels labels;
      const auto text = [](const json& o, const char* key) {
        return o.is_object() && o.contains(key) && o.at(key).is_string() ? o.at(key).get<std::string>() : std::string();
      };
      labels.key = text(cell, "key");
      for (const auto& [part, out] : {std::pair<const char*, std::string*>{"problem", &labels.problem},
                                      {"noise", &labels.noise},
                                      {"optimizer", &labels.optimizer}}) {
        if (cell.is_object() && cell.contains(part)) *out = text(cell.at(part), "label");
      }
      l.labels.push_back(std::move(labels));
    }
  }
  if (m.is_object()) {
    if (!m.contains("seed")) {
      l.seed = 0;
    } else if (m.at("seed").is_number_unsigned()) {
      l.seed = m.at("seed").get<std::uint64_t>();
    }
  }
  return l;
}

StoreContents ResultsStore::check_lines(const std::string& text, const StoreLayout& layout) {
  StoreContents c;
  c.expected = layout.expected();
  struct Kept {
    std::uint64_t digest;
    std::size_t line;
    std::size_t slot;  // index in `records`, or npos once refused as a conflict
  };
  std::map<std::pair<std::uint64_t, std::uint64_t>, Kept> seen;
  std::vector<std::optional<RunRecord>> records;
  std::vector<std::size_t> lines;
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      c.torn =
          BadLine{number, "incomplete last line (no newline: a run being written, or cut off)", text.substr(start)};
      break;
    }
    const std::string_view line(text.data() + start, nl - start);
    start = nl + 1;
    const auto refuse = [&](std::string reason) { c.bad.push_back({number, std::move(reason), std::string(line)}); };
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) {
      refuse("an empty line");
      continue;
    }
    if (json_depth_exceeded(line, 16) != std::string::npos) {
      refuse("a record must nest at most 16 levels deep");
      continue;
    }
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      std::string what = e.what();
      if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
      refuse(fmt::format("not valid JSON ({}): {}", what, excerpt(line)));
      continue;
    }
    if (auto reason = check_record(j, layout)) {
      refuse(*reason);
      continue;
    }
    const std::pair key{j.at("cell").get<std::uint64_t>(), j.at("run").get<std::uint64_t>()};
    json canonical = j;
    for (const auto& f : timing_fields()) canonical.erase(f);
    const std::uint64_t digest = std::hash<std::string>{}(canonical.dump());
    auto it = seen.find(key);
    if (it != seen.end()) {
      Kept& k = it->second;
      if (k.slot == std::string::npos) {
        refuse(fmt::format("cell {} run {} is recorded again (its records at line {} and later conflict)", key.first,
                           key.second, k.line));
      } else if (k.digest == digest) {
        c.copies.push_back({number, fmt::format("an identical copy of line {}", k.line), std::string(line)});
      } else {
        refuse(fmt::format("cell {} run {} is recorded twice with different values (lines {} and {})", key.first,
                           key.second, k.line, number));
        // The first record of the pair is refused too: neither can be trusted.
        const std::size_t first = k.line;
        c.bad.push_back({first,
                         fmt::format("cell {} run {} is recorded twice with different values (lines {} and {})",
                                     key.first, key.second, first, number),
                         std::string()});
        records[k.slot].reset();
        k.slot = std::string::npos;
      }
      continue;
    }
    seen.emplace(key, Kept{digest, number, records.size()});
    records.push_back(RunRecord::from_json(j));
    lines.push_back(number);
  }
  // Fill in the text of conflicting first records and keep the line order.
  if (!c.bad.empty()) {
    std::vector<std::string_view> all;
    for (std::size_t b = 0, n = 0; b < text.size() && n < number; ++n) {
      const std::size_t e = text.find('\n', b);
      all.emplace_back(text.data() + b, (e == std::string::npos ? text.size() : e) - b);
      if (e == std::string::npos) break;
      b = e + 1;
    }
    for (auto& b : c.bad) {
      if (b.text.empty() && b.line - 1 < all.size()) b.text = std::string(all[b.line - 1]);
    }
    std::stable_sort(c.bad.begin(), c.bad.end(), [](const BadLine& a, const BadLine& b) { return a.line < b.line; });
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (records[i]) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::tie(records[a]->cell, records[a]->run) < std::tie(records[b]->cell, records[b]->run);
  });
  c.runs.reserve(order.size());
  for (std::size_t i : order) {
    c.runs.push_back(std::move(*records[i]));
    c.run_lines.push_back(lines[i]);
  }
  return c;
}

StoreContents ResultsStore::read_store(const fs::path& dir, const StoreLayout& layout) {
  const fs::path file = dir / "runs.jsonl";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw ConfigError(fmt::format("{}: no runs.jsonl: not a results directory", dir.string()));
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw ConfigError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(err)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return check_lines(text, layout);
}

std::string ResultsStore::describe_bad(const fs::path& file, const StoreContents& c) {
  if (c.bad.empty()) return "";
  const BadLine& b = c.bad.front();
  std::string s = fmt::format("{}:{}: {}", file.string(), b.line, b.reason);
  if (c.bad.size() > 1) s += fmt::format(" (and {} more bad lines)", c.bad.size() - 1);
  return s;
}

std::vector<RunRecord> ResultsStore::read_runs(const fs::path& dir, const ReadOptions& options) {
  StoreContents c = read_store(dir, StoreLayout::read(dir));
  if (!c.bad.empty()) {
    if (!options.skip_bad) {
      throw ConfigError(describe_bad(dir / "runs.jsonl", c) +
                        "; pass --skip-bad to read the store without them, or repair it with noisebench run MATRIX "
                        "--out " +
                        dir.string() + " --resume, which moves them to runs.rejected.jsonl");
    }
    if (options.notes) {
      options.notes->push_back(fmt::format("skipped {} bad lines of {} (--skip-bad); the first: {}", c.bad.size(),
                                           (dir / "runs.jsonl").string(), describe_bad(dir / "runs.jsonl", c)));
    }
  }
  if (options.traces) {
    std::size_t damaged = 0;
    std::string first;
    for (auto& r : c.runs) {
      if (r.trace.empty()) continue;
      const fs::path file = dir / r.trace;
      std::error_code ec;
      std::optional<std::string> problem;
      if (fs::is_symlink(file, ec) || !fs::is_regular_file(file, ec)) {
        problem = "missing";
      } else {
        problem = check_trace(read_file(file));
      }
      if (!problem) continue;
      if (++damaged == 1)
        first = fmt::format("{}: {} (the trace of cell {} run {})", file.string(), *problem, r.cell, r.run);
      r.trace.clear();
    }
    if (damaged > 0) {
      if (!options.skip_bad) {
        throw ConfigError(fmt::format("{}{}; pass --skip-bad to read the store without those traces", first,
                                      damaged > 1 ? fmt::format(" (and {} more damaged traces)", damaged - 1) : ""));
      }
      if (options.notes) {
        options.notes->push_back(
            fmt::format("left out {} missing or damaged traces (--skip-bad); the first: {}", damaged, first));
      }
    }
  }
  if (options.notes && c.torn) {
    options.notes->push_back(
        fmt::format("{}:{}: {}: not read", (dir / "runs.jsonl").string(), c.torn->line, c.torn->reason));
  }
  return std::move(c.runs);
}

std::optional<std::string> ResultsStore::check_trace(std::string_view csv) {
  std::size_t start = 0, number = 0, columns = 0;
  int iteration = -1, evaluations = -1;
  std::vector<std::string_view> fields;
  while (start < csv.size()) {
    ++number;
    const std::size_t nl = csv.find('\n', start);
    if (nl == std::string_view::npos)
      return fmt::format("line {}: incomplete (no newline: the file was cut short)", number);
    std::string_view line = csv.substr(start, nl - start);
    start = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    fields.clear();
    for (std::size_t a = 0;;) {
      const std::size_t b = line.find(',', a);
      fields.push_back(line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
      if (b == std::string_view::npos) break;
      a = b + 1;
    }
    if (number == 1) {
      columns = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "iteration") iteration = static_cast<int>(i);
        if (fields[i] == "evaluations") evaluations = static_cast<int>(i);
      }
      if (iteration < 0 || evaluations < 0) {
        return fmt::format("line 1: the header must name iteration and evaluations, got {}",
                           show_value(json(std::string(line.substr(0, 80)))));
      }
      continue;
    }
    if (fields.size() != columns) {
      return fmt::format("line {}: a row must have {} fields, got {}", number, columns, fields.size());
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view f = fields[i];
      const bool whole = static_cast<int>(i) == iteration || static_cast<int>(i) == evaluations;
      if (f.empty() && !whole) continue;
      const std::string text(f);
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      const bool number_ok = !text.empty() && end == text.c_str() + text.size() &&
                             (!whole || (std::isfinite(v) && v >= 0 && v == std::floor(v)));
      if (!number_ok) {
        return fmt::format("line {}: field {} must be {}, got {}", number, i + 1,
                           whole ? "a whole number >= 0" : "a number or empty", show_value(json(text.substr(0, 40))));
      }
    }
  }
  if (number == 0) return std::string("line 1: empty (no header)");
  return std::nullopt;
}

bool ResultsStore::exists(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "runs.jsonl", ec) || fs::exists(dir / "matrix.json", ec);
}

// ---- the lock ----

StoreLock::StoreLock(const fs::path& dir, const std::string& command) {
  const fs::path file = dir / ".lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) write_error(file, errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[64] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw Error(fmt::format("{}: cannot lock: {}", file.string(), std::strerror(err)));
    std::string holder(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    holder = holder.substr(0, holder.find_first_not_of("0123456789"));
    throw ConfigError(
        fmt::format("{}: {} refused: the store is being written by another noisebench (pid {}); wait "
                    "for it to finish or choose another output directory",
                    dir.string(), command, holder.empty() ? "unknown" : holder));
  }
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) ::close(fd_);
}

int StoreLock::release() noexcept { return std::exchange(fd_, -1); }

// ---- the store ----

namespace {

/// Creates the store directory; ConfigError when it cannot be one.
void make_store_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw ConfigError(fmt::format("{}: the output directory must be a directory, got a file", dir.string()));
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw ConfigError(fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw ConfigError(fmt::format("{}: the output directory must be writable: {}", dir.string(), std::strerror(errno)));
  }
}

}  // namespace

ResultsStore::ResultsStore(const fs::path& dir, const Matrix& matrix, bool resume, const json& manifest) : dir_(dir) {
  make_store_dir(dir);
  StoreLock lock(dir, resume ? "--resume" : "run");
  const bool present = exists(dir);
  if (present && !resume) {
    throw ConfigError(
        fmt::format("{}: output directory already holds results; pass --resume to continue them or "
                    "choose another --out",
                    dir.string()));
  }
  for (const char* name :
       {"traces", "runs.jsonl", "matrix.json", "cells.json", "manifest.json", "runs.rejected.jsonl"}) {
    if (fs::is_symlink(dir / name)) write_error(dir / name, ELOOP);
  }
  std::error_code ec;
  fs::create_directories(dir / "traces", ec);
  if (ec) throw ConfigError(fmt::format("{}: cannot create: {}", (dir / "traces").string(), ec.message()));
  const fs::path runs = dir / "runs.jsonl";
  if (present) {
    const fs::path stored = dir / "matrix.json";
    if (fs::exists(stored)) {
      json old;
      try {
        old = read_json_file(stored);
      } catch (const ConfigError& e) {
        throw ConfigError(
            fmt::format("{}; cannot resume: restore it from the matrix file or choose another --out", e.what()));
      }
      if (old != matrix.source) {
        throw ConfigError(
            fmt::format("{}: --resume refused: the stored matrix differs from the one given; resume "
                        "with the same matrix or choose another --out",
                        stored.string()));
      }
    } else if (fs::exists(runs) && fs::file_size(runs) > 0) {
      throw ConfigError(
          fmt::format("{}: --resume refused: the store holds runs but no matrix.json, so they cannot be "
                      "checked against the matrix given; copy the matrix the runs were made with to {} "
                      "and resume again, or choose another --out",
                      dir.string(), stored.string()));
    }
    if (fs::exists(runs)) {
      const StoreContents c = read_store(dir, StoreLayout::of(matrix));
      for (const auto& r : c.runs) done_.emplace(r.cell, r.run);
      std::vector<BadLine> moved = c.bad;
      moved.insert(moved.end(), c.copies.begin(), c.copies.end());
      if (c.torn) moved.push_back(*c.torn);
      if (!moved.empty()) {
        std::sort(moved.begin(), moved.end(), [](const BadLine& a, const BadLine& b) { return a.line < b.line; });
        // The lines moved aside first (appended, fsync'd), then runs.jsonl
        // replaced by its valid lines: a crash in between leaves a copy in
        // both, never a line in neither.
        std::string rejected;
        for (const auto& b : moved) {
          rejected += json{{"line", b.line}, {"reason", b.reason}, {"text", b.text}}.dump(
                          -1, ' ', false, json::error_handler_t::replace) +
                      "\n";
        }
        const fs::path rejected_file = dir / "runs.rejected.jsonl";
        const int rfd = open_for_writing(rejected_file, O_APPEND);
        write_all(rfd, rejected, rejected_file);
        ::fsync(rfd);
        ::close(rfd);
        const std::string text = read_file(runs);
        std::vector<std::size_t> keep = c.run_lines;
        std::sort(keep.begin(), keep.end());
        std::string kept;
        std::size_t start = 0, number = 0, k = 0;
        while (start < text.size() && k < keep.size()) {
          ++number;
          const std::size_t nl = text.find('\n', start);
          if (nl == std::string::npos) break;
          if (number == keep[k]) {
            kept.append(text, start, nl + 1 - start);
            ++k;
          }
          start = nl + 1;
        }
        const fs::path tmp = dir / "runs.jsonl.tmp";
        const int tfd = open_for_writing(tmp, O_TRUNC);
        write_all(tfd, kept, tmp);
        if (::fsync(tfd) != 0) write_error(tmp, errno);
        ::close(tfd);
        fs::rename(tmp, runs);
        std::string what = fmt::format("{} bad", c.bad.size());
        if (!c.copies.empty()) what += fmt::format(", {} duplicate", c.copies.size());
        if (c.torn) what += ", 1 incomplete";
        notices_.push_back(
            fmt::format("resume: moved {} lines of {} ({}; the first: line {}: {}) to {}; the {} valid "
                        "records are kept and the missing runs are run again",
                        moved.size(), runs.string(), what, moved.front().line, moved.front().reason,
                        rejected_file.string(), c.runs.size()));
      }
    }
  }
  if (!fs::exists(dir / "matrix.json")) write_file_atomically(dir / "matrix.json", matrix.source.dump(2) + "\n");
  json cells = json::array();
  for (const auto& c : matrix.cells) {
    json layers = json::array();
    for (const auto& l : c.noise.layers)
      layers.push_back({{"plugin", l.plugin}, {"label", l.label}, {"params", l.params}, {"swept", l.swept}});
    cells.push_back({{"cell", c.index},
                     {"key", c.key},
                     {"budget", c.budget},
                     {"problem",
                      {{"plugin", c.problem.plugin},
                       {"label", c.problem.label},
                       {"params", c.problem.params},
                       {"swept", c.problem.swept}}},
                     {"noise", {{"label", c.noise.label}, {"layers", layers}}},
                     {"optimizer",
                      {{"plugin", c.optimizer.plugin},
                       {"label", c.optimizer.label},
                       {"params", c.optimizer.params},
                       {"swept", c.optimizer.swept}}}});
  }
  write_file_atomically(dir / "cells.json", json{{"runs", matrix.runs}, {"cells", cells}}.dump(1) + "\n");
  if (!present || !fs::exists(dir / "manifest.json")) {
    write_file_atomically(dir / "manifest.json", manifest.dump(2) + "\n");
  }
  fd_ = open_for_writing(runs, O_APPEND);
  lock_fd_ = lock.release();
}

ResultsStore::~ResultsStore() {
  if (fd_ >= 0) ::close(fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

bool ResultsStore::has(std::size_t cell, int run) const {
  std::lock_guard lock(mutex_);
  return done_.count({cell, run}) != 0;
}

std::size_t ResultsStore::size() const {
  std::lock_guard lock(mutex_);
  return done_.size();
}

void ResultsStore::append(const RunRecord& record) {
  const std::string line = record.to_json().dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  std::lock_guard lock(mutex_);
  if (done_.count({record.cell, record.run}) != 0) return;
  // One write call per line (O_APPEND), then fsync: the line is whole on disk
  // before the run counts as done.
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("{}: write failed: {}", (dir_ / "runs.jsonl").string(), std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    throw Error(fmt::format("{}: fsync failed: {}", (dir_ / "runs.jsonl").string(), std::strerror(errno)));
  }
  done_.emplace(record.cell, record.run);
}

std::string ResultsStore::write_trace(std::size_t cell, int run, const std::string& csv) const {
  const std::string rel = fmt::format("traces/c{:04d}_r{:04d}.csv", cell, run);
  write_file_atomically(dir_ / rel, csv);
  return rel;
}

}  // namespace noisebench
