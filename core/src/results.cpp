#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <noisebench/params.hpp>
#include <noisebench/suggest.hpp>
#include <noisebench/rng.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdlib>
#include <climits>
#include <cmath>
#include <map>
#include <mutex>
#include <cerrno>
#include <cstring>
#include <exception>
#include <thread>
#include <variant>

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

/// Everything left to read from `fd`, appended to `out` in place (a trace
/// store holds hundreds of megabytes, read by every report): 0, or the errno
/// of a read that failed. The file's size is only a hint: a file still being
/// written may grow, and a special file reports none.
int read_all(int fd, std::string& out) {
  struct stat st {};
  const std::size_t hint = ::fstat(fd, &st) == 0 && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) : 0;
  std::size_t got = out.size();
  out.resize(got + hint + 1);
  int err = 0;
  for (;;) {
    if (got == out.size()) out.resize(out.size() * 2);
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) err = errno;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  out.resize(got);
  return err;
}

/// The whole file; empty if it cannot be opened, what could be read if a read fails.
std::string read_file(const fs::path& path) {
  std::string out;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return out;
  read_all(fd, out);
  ::close(fd);
  return out;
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

/// The whole numbers of a record: present when required, integers >= 0, in range.
std::optional<std::string> check_counts(const json& j) {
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
  return std::nullopt;
}

/// The strings, the status and the numbers of a record.
std::optional<std::string> check_fields(const json& j) {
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
  for (const char* key : {"recommendation", "selected"}) {
    if (!j.contains(key)) continue;
    const json& r = j.at(key);
    if (!r.is_array()) return fmt::format("{} must be an array of numbers, got {}", key, show_value(r));
    for (const auto& v : r) {
      if (!v.is_number() && !v.is_null()) {
        return fmt::format("{} must be an array of numbers, got an element {}", key, show_value(v));
      }
    }
  }
  if (j.contains("trace") && !j.at("trace").get<std::string>().empty()) {
    // A file of the store's traces/ folder, as the runner names them: not
    // a path out of the store, nor one of its own parts ("" is no trace).
    const fs::path t(j.at("trace").get<std::string>());
    const fs::path folder = store_path(fs::path(), StorePart::traces);
    const fs::path name = t.filename();
    if (t.parent_path() != folder || name.empty() || name == "." || name == "..") {
      return fmt::format("trace must name a file in the store's {}/ folder, got {}", folder.string(),
                         show_value(j.at("trace")));
    }
  }
  return std::nullopt;
}

/// A well-typed record against the store's layout: its cell, run, labels and seed.
std::optional<std::string> check_place(const json& j, const StoreLayout& layout) {
  const auto cell = j.at("cell").get<std::uint64_t>();
  const auto run = j.at("run").get<std::uint64_t>();
  if (layout.cells && cell >= *layout.cells) {
    return fmt::format("cell must be < {} (the matrix's cells), got {}", *layout.cells, cell);
  }
  if (layout.runs && run >= static_cast<std::uint64_t>(*layout.runs)) {
    return fmt::format("run must be < {} (the matrix's runs per cell), got {}", *layout.runs, run);
  }
  if (cell >= layout.labels.size()) return std::nullopt;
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
  return std::nullopt;
}

std::optional<std::string> check_record(const json& j, const StoreLayout& layout) {
  if (!j.is_object()) return fmt::format("a record must be a JSON object, got {}", show_value(j));
  if (auto e = check_counts(j)) return e;
  if (auto e = check_fields(j)) return e;
  return check_place(j, layout);
}

/// A line of runs.jsonl parsed and checked on its own: the record, or why it is refused.
std::variant<json, std::string> parse_line(std::string_view line, const StoreLayout& layout) {
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) return std::string("an empty line");
  if (json_depth_exceeded(line, 16) != std::string::npos) {
    return std::string("a record must nest at most 16 levels deep");
  }
  json j;
  try {
    j = json::parse(line);
  } catch (const json::exception& e) {
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    return fmt::format("not valid JSON ({}): {}", what, excerpt(line));
  }
  if (auto reason = check_record(j, layout)) return *reason;
  return j;
}

/// Calls `f(number, line)` for each complete line of `text` (1-based numbers,
/// without the newline); returns the number of the incomplete last line, or 0.
template <class F>
std::size_t for_each_line(std::string_view text, F&& f) {
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return number;
    f(number, text.substr(start, nl - start));
    start = nl + 1;
  }
  return 0;
}

/// The records of runs.jsonl as they are read: each (cell, run) kept once,
/// identical copies noted, conflicting records refused both.
class LineChecker {
 public:
  LineChecker(StoreContents& c, const StoreLayout& layout) : c_(c), layout_(layout) {}

  void check(std::size_t number, std::string_view line) {
    auto parsed = parse_line(line, layout_);
    if (auto* reason = std::get_if<std::string>(&parsed)) {
      c_.bad.push_back({number, std::move(*reason), std::string(line)});
      return;
    }
    const json& j = std::get<json>(parsed);
    const std::pair key{j.at("cell").get<std::uint64_t>(), j.at("run").get<std::uint64_t>()};
    json canonical = j;
    for (const auto& f : timing_fields()) canonical.erase(f);
    const std::uint64_t digest = std::hash<std::string>{}(canonical.dump());
    auto it = seen_.find(key);
    if (it == seen_.end()) {
      seen_.emplace(key, Kept{digest, number, records_.size()});
      records_.push_back(RunRecord::from_json(j));
      lines_.push_back(number);
    } else {
      again(it->second, key, digest, number, line);
    }
  }

  /// Fills in the text of refused first records, orders the bad lines and the runs.
  void finish(std::string_view text) {
    if (!c_.bad.empty()) {
      std::vector<std::string_view> all;
      for_each_line(text, [&](std::size_t, std::string_view line) { all.push_back(line); });
      for (auto& b : c_.bad) {
        if (b.text.empty() && b.line - 1 < all.size()) b.text = std::string(all[b.line - 1]);
      }
      std::stable_sort(c_.bad.begin(), c_.bad.end(),
                       [](const BadLine& a, const BadLine& b) { return a.line < b.line; });
    }
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < records_.size(); ++i) {
      if (records_[i]) order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::tie(records_[a]->cell, records_[a]->run) < std::tie(records_[b]->cell, records_[b]->run);
    });
    c_.runs.reserve(order.size());
    for (std::size_t i : order) {
      c_.runs.push_back(std::move(*records_[i]));
      c_.run_lines.push_back(lines_[i]);
    }
  }

 private:
  struct Kept {
    std::uint64_t digest;
    std::size_t line;
    std::size_t slot;  // index in `records_`, or npos once refused as a conflict
  };

  /// A second record of a (cell, run) already read.
  void again(Kept& k, std::pair<std::uint64_t, std::uint64_t> key, std::uint64_t digest, std::size_t number,
             std::string_view line) {
    if (k.slot == std::string::npos) {
      c_.bad.push_back({number,
                        fmt::format("cell {} run {} is recorded again (its records at line {} and later conflict)",
                                    key.first, key.second, k.line),
                        std::string(line)});
    } else if (k.digest == digest) {
      c_.copies.push_back({number, fmt::format("an identical copy of line {}", k.line), std::string(line)});
    } else {
      const std::string reason = fmt::format("cell {} run {} is recorded twice with different values (lines {} and {})",
                                             key.first, key.second, k.line, number);
      c_.bad.push_back({number, reason, std::string(line)});
      // The first record of the pair is refused too: neither can be trusted.
      c_.bad.push_back({k.line, reason, std::string()});
      records_[k.slot].reset();
      k.slot = std::string::npos;
    }
  }

  StoreContents& c_;
  const StoreLayout& layout_;
  std::map<std::pair<std::uint64_t, std::uint64_t>, Kept> seen_;
  std::vector<std::optional<RunRecord>> records_;
  std::vector<std::size_t> lines_;
};

/// The bytes of a store's runs.jsonl; ConfigError when it is missing or unreadable.
std::string read_runs_file(const fs::path& dir) {
  const fs::path file = store_path(dir, StorePart::runs);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    if (fs::exists(file, ec)) throw ConfigError(fmt::format("{}: must be a regular file", file.string()));
    throw ConfigError(fmt::format("{}: no runs.jsonl: not a results directory", dir.string()));
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  std::string text;
  const int err = read_all(fd, text);
  ::close(fd);
  if (err != 0) throw ConfigError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(err)));
  return text;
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

void write_file_atomically(const fs::path& path, const std::string& text, bool sync) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const fs::path tmp = path.string() + ".tmp";
  if (fs::is_symlink(path, ec)) write_error(path, ELOOP);
  const int fd = open_for_writing(tmp, O_TRUNC);
  try {
    write_all(fd, text, tmp);
    if (sync && ::fsync(fd) != 0) write_error(tmp, errno);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  fs::rename(tmp, path, ec);
  if (ec) write_error(path, ec.value());
}

fs::path store_path(const fs::path& dir, StorePart part) {
  switch (part) {
    case StorePart::matrix:
      return dir / "matrix.json";
    case StorePart::manifest:
      return dir / "manifest.json";
    case StorePart::cells:
      return dir / "cells.json";
    case StorePart::runs:
      return dir / "runs.jsonl";
    case StorePart::traces:
      return dir / "traces";
    case StorePart::rejected:
      return dir / "runs.rejected.jsonl";
    case StorePart::lock:
      return dir / ".lock";
  }
  return dir;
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
  if (!selected.empty()) j["selected"] = selected;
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
  if (j.contains("selected") && j.at("selected").is_array()) {
    for (const auto& v : j.at("selected")) r.selected.push_back(v.is_null() ? NAN : v.get<double>());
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
  const fs::path cells_file = store_path(dir, StorePart::cells), matrix_file = store_path(dir, StorePart::matrix);
  const json cells = fs::is_regular_file(cells_file, ec) ? read_json_file(cells_file) : json(nullptr);
  const json matrix = fs::is_regular_file(matrix_file, ec) ? read_json_file(matrix_file) : json(nullptr);
  return from_documents(cells, matrix, cells_file.string());
}

StoreLayout StoreLayout::from_documents(const json& c, const json& m, const std::string& where) {
  StoreLayout l;
  if (!c.is_null()) {
    // Checked whole first: every field read below is there, of its type.
    ResultsStore::check_cells(c, where);
    l.cells = c.at("cells").size();
    l.runs = c.at("runs").get<int>();
    for (const auto& cell : c.at("cells")) {
      StoreLayout::CellLabels labels;
      labels.key = cell.value("key", std::string());
      labels.problem = cell.at("problem").at("label").get<std::string>();
      labels.noise = cell.at("noise").at("label").get<std::string>();
      labels.optimizer = cell.at("optimizer").at("label").get<std::string>();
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
  LineChecker checker(c, layout);
  const std::size_t torn =
      for_each_line(text, [&](std::size_t number, std::string_view line) { checker.check(number, line); });
  if (torn != 0) {
    std::size_t start = text.rfind('\n');
    start = start == std::string::npos ? 0 : start + 1;
    c.torn = BadLine{torn, "incomplete last line (no newline: a run being written, or cut off)", text.substr(start)};
  }
  checker.finish(text);
  return c;
}

StoreContents ResultsStore::read_store(const fs::path& dir, const StoreLayout& layout) {
  return check_lines(read_runs_file(dir), layout);
}

StoreText ResultsStore::read_text(const fs::path& dir, const StoreLayout& layout) {
  StoreText t;
  t.text = read_runs_file(dir);
  t.contents = check_lines(t.text, layout);
  return t;
}

std::vector<std::string_view> StoreText::valid_lines() const {
  std::vector<std::size_t> valid = contents.run_lines;
  std::sort(valid.begin(), valid.end());
  std::vector<std::string_view> out;
  out.reserve(valid.size());
  std::size_t k = 0;
  for_each_line(text, [&](std::size_t number, std::string_view line) {
    if (k < valid.size() && number == valid[k]) {
      out.push_back(line);
      ++k;
    }
  });
  return out;
}

std::string ResultsStore::describe_bad(const fs::path& file, const StoreContents& c) {
  if (c.bad.empty()) return "";
  const BadLine& b = c.bad.front();
  std::string s = fmt::format("{}:{}: {}", file.string(), b.line, b.reason);
  if (c.bad.size() > 1) s += fmt::format(" (and {} more bad lines)", c.bad.size() - 1);
  return s;
}

std::vector<std::optional<std::string>> ResultsStore::damaged_traces(const fs::path& dir,
                                                                     const std::vector<RunRecord>& runs) {
  std::vector<std::optional<std::string>> problems(runs.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors;  // out of memory in a reader, thrown after the join
  std::mutex errors_mutex;
  auto work = [&] {
    try {
      for (std::size_t k; (k = next.fetch_add(1)) < runs.size();) {
        if (runs[k].trace.empty()) continue;
        const fs::path file = ResultsStore::trace_path(dir, runs[k]);
        std::error_code ec;
        if (fs::is_symlink(file, ec))
          problems[k] = "a symbolic link, not a trace";
        else if (!fs::exists(file, ec))
          problems[k] = fs::exists(file.parent_path(), ec) && !fs::is_directory(file.parent_path(), ec)
                            ? "missing: the store's traces is not a directory"
                            : "missing";
        else if (!fs::is_regular_file(file, ec))
          problems[k] = "not a regular file";
        else
          problems[k] = ResultsStore::check_trace(read_file(file));
      }
    } catch (...) {
      next = runs.size();
      const std::lock_guard<std::mutex> lock(errors_mutex);
      errors.push_back(std::current_exception());
    }
  };
  {
    const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads && t < runs.size(); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  if (!errors.empty()) std::rethrow_exception(errors.front());
  return problems;
}

namespace {

/// Clears the trace of each record whose trace file is missing or damaged; the
/// number of them and a line naming the first.
std::pair<std::size_t, std::string> drop_damaged_traces(const fs::path& dir, std::vector<RunRecord>& runs) {
  const auto problems = ResultsStore::damaged_traces(dir, runs);
  std::size_t damaged = 0;
  std::string first;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!problems[k]) continue;
    const RunRecord& r = runs[k];
    if (++damaged == 1)
      first = fmt::format("{}: {} (the trace of cell {} run {})", ResultsStore::trace_path(dir, r).string(),
                          *problems[k], r.cell, r.run);
    runs[k].trace.clear();
  }
  return {damaged, first};
}

}  // namespace

std::vector<RunRecord> ResultsStore::read_runs(const fs::path& dir, const ReadOptions& options) {
  StoreContents c = read_store(dir, StoreLayout::read(dir));
  const fs::path runs_file = store_path(dir, StorePart::runs);
  if (!c.bad.empty()) {
    if (!options.skip_bad) {
      throw ConfigError(describe_bad(runs_file, c) +
                        "; pass --skip-bad to read the store without them, or repair it with noisebench run MATRIX "
                        "--out " +
                        dir.string() + " --resume, which moves them to runs.rejected.jsonl");
    }
    if (options.notes) {
      options.notes->push_back(fmt::format("skipped {} bad lines of {} (--skip-bad); the first: {}", c.bad.size(),
                                           runs_file.string(), describe_bad(runs_file, c)));
    }
  }
  if (options.traces) {
    const auto [damaged, first] = drop_damaged_traces(dir, c.runs);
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
    options.notes->push_back(fmt::format("{}:{}: {}: not read", runs_file.string(), c.torn->line, c.torn->reason));
  }
  return std::move(c.runs);
}

std::optional<std::string> ResultsStore::check_trace(std::string_view csv) {
  std::size_t start = 0, number = 0, columns = 0;
  int iteration = -1, evaluations = -1;
  double last_evaluations = 0;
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
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (std::find(fields.begin(), fields.begin() + static_cast<std::ptrdiff_t>(i), fields[i]) !=
            fields.begin() + static_cast<std::ptrdiff_t>(i)) {
          return fmt::format("line 1: the header names column {} twice",
                             show_value(json(std::string(fields[i].substr(0, 40)))));
        }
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
      // The reports read numbers with std::from_chars: a field they would
      // not read is damage.
      double v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      // Whole numbers are read into 64-bit integers: below 2^63.
      const bool number_ok = !f.empty() && ec == std::errc() && end == f.data() + f.size() &&
                             (!whole || (std::isfinite(v) && v >= 0 && v == std::floor(v) && v < 0x1p63));
      if (!number_ok) {
        return fmt::format("line {}: field {} must be {}, got {}", number, i + 1,
                           whole ? "a whole number in [0, 2^63)" : "a number or empty",
                           show_value(json(std::string(f.substr(0, 40)))));
      }
      if (static_cast<int>(i) == evaluations) {
        // A run's evaluations only grow.
        if (v < last_evaluations) {
          return fmt::format("line {}: evaluations must not decrease, got {} after {}", number, v, last_evaluations);
        }
        last_evaluations = v;
      }
    }
  }
  if (number == 0) return std::string("line 1: empty (no header)");
  return std::nullopt;
}

bool ResultsStore::exists(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(store_path(dir, StorePart::runs), ec) || fs::exists(store_path(dir, StorePart::matrix), ec);
}

bool ResultsStore::complete(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(store_path(dir, StorePart::matrix), ec) && fs::exists(store_path(dir, StorePart::runs), ec);
}

// ---- the documents ----

json ResultsStore::read_document(const fs::path& dir, StorePart part) {
  const fs::path file = store_path(dir, part);
  std::error_code ec;
  if (!fs::exists(file, ec)) return nullptr;
  return read_json_file(file);
}

void ResultsStore::write_document(const fs::path& dir, StorePart part, const json& doc) {
  write_file_atomically(store_path(dir, part), doc.dump(part == StorePart::cells ? 1 : 2) + "\n");
}

json ResultsStore::read_cells(const fs::path& dir) {
  const fs::path file = store_path(dir, StorePart::cells);
  if (!fs::is_regular_file(file)) {
    throw ConfigError(fmt::format("{}: no cells.json: not a results directory", dir.string()));
  }
  json doc = read_json_file(file);
  check_cells(doc, file.string());
  return doc;
}

void ResultsStore::check_cells(const json& doc, const std::string& where) {
  const auto bad = [&](const std::string& pointer, const std::string& rule, const json& got) {
    // The last token names the field; an index names its array's element.
    std::string name = pointer.substr(pointer.rfind('/') + 1);
    if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos) {
      const std::string array = pointer.substr(0, pointer.rfind('/'));
      name = array.substr(array.rfind('/') + 1) + " " + name;
    }
    throw ConfigError(fmt::format("{}: {} must be {}, got {} (at {})", where, name, rule, show_value(got), pointer));
  };
  if (!doc.is_object() || !doc.contains("cells") || !doc.at("cells").is_array()) {
    bad("/cells", "an array of the store's cells", !doc.is_object() ? doc : doc.value("cells", json()));
  }
  const auto field = [&](const json& o, const std::string& at, const char* key) -> const json& {
    if (!o.contains(key)) throw ConfigError(fmt::format("{}: {} is missing (at {}/{})", where, key, at, key));
    return o.at(key);
  };
  const json& runs = field(doc, "", "runs");
  if (!runs.is_number_integer() || runs.get<std::int64_t>() < 0 || runs.get<std::int64_t>() > INT_MAX) {
    bad("/runs", fmt::format("an integer in [0, {}]", INT_MAX), runs);
  }
  const auto text = [&](const json& o, const std::string& at, const char* key) {
    if (!field(o, at, key).is_string()) bad(at + "/" + key, "a string", o.at(key));
  };
  const auto component = [&](const json& c, const std::string& at) {
    if (!c.is_object()) bad(at, "an object (a component: plugin, label, params)", c);
    text(c, at, "plugin");
    text(c, at, "label");
    if (!field(c, at, "params").is_object()) bad(at + "/params", "an object", c.at("params"));
    if (c.contains("swept") && !c.at("swept").is_object()) bad(at + "/swept", "an object", c.at("swept"));
  };
  const json& cells = doc.at("cells");
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const json& c = cells[k];
    const std::string at = fmt::format("/cells/{}", k);
    if (!c.is_object()) bad(at, "an object (a cell)", c);
    const json& index = field(c, at, "cell");
    if (!index.is_number_unsigned() || index.get<std::uint64_t>() != k) bad(at + "/cell", std::to_string(k), index);
    if (c.contains("key") && !c.at("key").is_string()) bad(at + "/key", "a string", c.at("key"));
    const json& budget = field(c, at, "budget");
    if (!budget.is_number_integer() || budget.get<std::int64_t>() < 1) bad(at + "/budget", "an integer >= 1", budget);
    component(field(c, at, "problem"), at + "/problem");
    component(field(c, at, "optimizer"), at + "/optimizer");
    const json& noise = field(c, at, "noise");
    if (!noise.is_object()) bad(at + "/noise", "an object (label, layers)", noise);
    text(noise, at + "/noise", "label");
    const json& layers = field(noise, at + "/noise", "layers");
    if (!layers.is_array()) bad(at + "/noise/layers", "an array of components", layers);
    for (std::size_t l = 0; l < layers.size(); ++l) component(layers[l], fmt::format("{}/noise/layers/{}", at, l));
  }
}

json ResultsStore::cells_document(const Matrix& matrix) {
  const auto component = [](const ComponentSpec& c) {
    return json{{"plugin", c.plugin}, {"label", c.label}, {"params", c.params}, {"swept", c.swept}};
  };
  json cells = json::array();
  for (const auto& c : matrix.cells) {
    json layers = json::array();
    for (const auto& l : c.noise.layers) layers.push_back(component(l));
    cells.push_back({{"cell", c.index},
                     {"key", c.key},
                     {"budget", c.budget},
                     {"problem", component(c.problem)},
                     {"noise", {{"label", c.noise.label}, {"layers", layers}}},
                     {"optimizer", component(c.optimizer)}});
  }
  return json{{"runs", matrix.runs}, {"cells", cells}};
}

fs::path ResultsStore::trace_path(const fs::path& dir, const RunRecord& record) {
  return record.trace.empty() ? fs::path() : dir / record.trace;
}

std::optional<std::string> ResultsStore::read_trace(const fs::path& dir, const RunRecord& record) {
  if (record.trace.empty()) return std::nullopt;
  std::error_code ec;
  const fs::path file = trace_path(dir, record);
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return read_file(file);
}

bool ResultsStore::is_part(const fs::path& relative) {
  for (const StorePart part : {StorePart::matrix, StorePart::manifest, StorePart::cells, StorePart::runs,
                               StorePart::traces, StorePart::rejected, StorePart::lock}) {
    if (relative == store_path(fs::path(), part)) return true;
  }
  return false;
}

// ---- the lock ----

StoreLock::StoreLock(const fs::path& dir, const std::string& command) {
  const fs::path file = store_path(dir, StorePart::lock);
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

/// Refuses a store whose parts are symbolic links.
void refuse_linked_parts(const fs::path& dir) {
  for (const StorePart part : {StorePart::traces, StorePart::runs, StorePart::matrix, StorePart::cells,
                               StorePart::manifest, StorePart::rejected}) {
    if (fs::is_symlink(store_path(dir, part))) write_error(store_path(dir, part), ELOOP);
  }
  // A link among the traces would be refused when its run is written again,
  // after the resume had begun to change the store: refused now, first.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(store_path(dir, StorePart::traces), ec)) {
    if (e.is_symlink(ec)) write_error(e.path(), ELOOP);
  }
}

/// " at /seed (stored 1, given 2)": where `given` first differs from
/// `stored` (JSON Patch order), or "" when that cannot be said.
std::string first_difference(const json& stored, const json& given) {
  try {
    const json patch = json::diff(stored, given);
    if (patch.empty()) return "";
    std::string path = patch.front().at("path").get<std::string>();
    // An element appended to an array: show the arrays.
    if (path.ends_with("/-")) path.resize(path.size() - 2);
    const json::json_pointer at(path);
    const auto show = [&](const json& doc) { return doc.contains(at) ? show_value(doc.at(at)) : "nothing"; };
    return fmt::format(" at {} (stored {}, given {})", path.empty() ? "/" : show_name(path), show(stored), show(given));
  } catch (const json::exception&) {
    return "";
  }
}

/// Resume: the stored matrix must be the one given.
void check_stored_matrix(const fs::path& dir, const Matrix& matrix) {
  const fs::path stored = store_path(dir, StorePart::matrix);
  const fs::path runs = store_path(dir, StorePart::runs);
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
          fmt::format("{}: --resume refused: the stored matrix differs from the one given{}; resume "
                      "with the same matrix or choose another --out",
                      stored.string(), first_difference(old, matrix.source)));
    }
  } else if (fs::exists(runs) && fs::file_size(runs) > 0) {
    throw ConfigError(
        fmt::format("{}: --resume refused: the store holds runs but no matrix.json, so they cannot be "
                    "checked against the matrix given; copy the matrix the runs were made with to {} "
                    "and resume again, or choose another --out",
                    dir.string(), stored.string()));
  }
  // The same matrix text can resolve to other parameters (a matrix.json
  // copied back from another version of the study, plugin defaults that
  // changed): the recorded runs were made with the store's cells.json, and
  // runs of two settings must not be mixed in one store.
  const fs::path cells = store_path(dir, StorePart::cells);
  std::error_code ec;
  if (fs::exists(cells, ec) && fs::exists(runs, ec) && fs::file_size(runs, ec) > 0) {
    json old;
    try {
      old = read_json_file(cells);
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}; cannot resume: choose another --out", e.what()));
    }
    const json given = ResultsStore::cells_document(matrix);
    if (old != given) {
      throw ConfigError(fmt::format(
          "{}: --resume refused: the runs recorded were made with other cells than the matrix given resolves "
          "to{} (a matrix.json that was replaced, or plugin defaults that changed); resume with the matrix and "
          "plugins they were made with, or choose another --out",
          cells.string(), first_difference(old, given)));
    }
  }
}

/// Resume: a record whose trace is missing or damaged counts as not done.
/// Its line joins the bad ones (moved aside) and the run is run again, so
/// that the store reads whole afterwards.
void refuse_damaged_traces(const fs::path& dir, StoreText& t) {
  StoreContents& c = t.contents;
  const auto problems = ResultsStore::damaged_traces(dir, c.runs);
  if (std::none_of(problems.begin(), problems.end(), [](const auto& p) { return p.has_value(); })) return;
  std::map<std::size_t, std::string> why;  // line -> reason
  std::vector<RunRecord> runs;
  std::vector<std::size_t> lines;
  for (std::size_t k = 0; k < c.runs.size(); ++k) {
    if (problems[k]) {
      why[c.run_lines[k]] = fmt::format("the trace {} of cell {} run {} is {}", c.runs[k].trace, c.runs[k].cell,
                                        c.runs[k].run, *problems[k]);
    } else {
      runs.push_back(std::move(c.runs[k]));
      lines.push_back(c.run_lines[k]);
    }
  }
  c.runs = std::move(runs);
  c.run_lines = std::move(lines);
  for_each_line(t.text, [&](std::size_t number, std::string_view line) {
    if (const auto it = why.find(number); it != why.end()) c.bad.push_back({number, it->second, std::string(line)});
  });
  std::sort(c.bad.begin(), c.bad.end(), [](const BadLine& a, const BadLine& b) { return a.line < b.line; });
}

/// Resume: moves the lines of `t` that are not valid records to
/// runs.rejected.jsonl and keeps the others; a notice saying so, or "".
std::string move_bad_lines(const fs::path& dir, const StoreText& t) {
  const StoreContents& c = t.contents;
  std::vector<BadLine> moved = c.bad;
  moved.insert(moved.end(), c.copies.begin(), c.copies.end());
  if (c.torn) moved.push_back(*c.torn);
  if (moved.empty()) return "";
  std::sort(moved.begin(), moved.end(), [](const BadLine& a, const BadLine& b) { return a.line < b.line; });
  // The lines moved aside first (appended, fsync'd), then runs.jsonl
  // replaced by its valid lines: a crash in between leaves a copy in
  // both, never a line in neither.
  std::string rejected;
  for (const auto& b : moved) {
    rejected += json{{"line", b.line}, {"reason", b.reason}, {"text", b.text}}.dump(-1, ' ', false,
                                                                                    json::error_handler_t::replace) +
                "\n";
  }
  const fs::path rejected_file = store_path(dir, StorePart::rejected);
  const int rfd = open_for_writing(rejected_file, O_APPEND);
  write_all(rfd, rejected, rejected_file);
  ::fsync(rfd);
  ::close(rfd);
  std::string kept;
  for (const std::string_view line : t.valid_lines()) {
    kept += line;
    kept += '\n';
  }
  const fs::path runs = store_path(dir, StorePart::runs);
  write_file_atomically(runs, kept, true);
  std::string what = fmt::format("{} bad", c.bad.size());
  if (!c.copies.empty()) what += fmt::format(", {} duplicate", c.copies.size());
  if (c.torn) what += ", 1 incomplete";
  return fmt::format(
      "resume: moved {} lines of {} ({}; the first: line {}: {}) to {}; the {} valid "
      "records are kept and the missing runs are run again",
      moved.size(), runs.string(), what, moved.front().line, moved.front().reason, rejected_file.string(),
      c.runs.size());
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
  refuse_linked_parts(dir);
  const fs::path traces = store_path(dir, StorePart::traces);
  std::error_code ec;
  fs::create_directories(traces, ec);
  if (ec) throw ConfigError(fmt::format("{}: cannot create: {}", traces.string(), ec.message()));
  const fs::path runs = store_path(dir, StorePart::runs);
  if (present) {
    check_stored_matrix(dir, matrix);
    if (fs::exists(runs)) {
      StoreText t = read_text(dir, StoreLayout::of(matrix));
      refuse_damaged_traces(dir, t);
      for (const auto& r : t.contents.runs) done_.emplace(r.cell, r.run);
      if (std::string notice = move_bad_lines(dir, t); !notice.empty()) notices_.push_back(std::move(notice));
    }
  }
  if (!fs::exists(store_path(dir, StorePart::matrix))) write_document(dir, StorePart::matrix, matrix.source);
  write_document(dir, StorePart::cells, cells_document(matrix));
  if (!present || !fs::exists(store_path(dir, StorePart::manifest))) {
    write_document(dir, StorePart::manifest, manifest);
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

namespace {

/// A record as a line of runs.jsonl, with its newline.
std::string record_line(const RunRecord& record) {
  return record.to_json().dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

/// The relative path of a run's trace.
std::string trace_name(std::size_t cell, int run) {
  return fmt::format("{}/c{:04d}_r{:04d}.csv", store_path(fs::path(), StorePart::traces).string(), cell, run);
}

}  // namespace

void ResultsStore::append(const RunRecord& record) {
  const std::string line = record_line(record);
  std::lock_guard lock(mutex_);
  if (done_.count({record.cell, record.run}) != 0) return;
  // One write call per line (O_APPEND), then fsync: the line is whole on disk
  // before the run counts as done.
  const fs::path runs = store_path(dir_, StorePart::runs);
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("{}: write failed: {}", runs.string(), std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    throw Error(fmt::format("{}: fsync failed: {}", runs.string(), std::strerror(errno)));
  }
  done_.emplace(record.cell, record.run);
}

std::string ResultsStore::write_trace(std::size_t cell, int run, const std::string& csv) const {
  const std::string rel = trace_name(cell, run);
  write_file_atomically(dir_ / rel, csv);
  return rel;
}

// ---- a store written from parts of others ----

namespace {

/// Creates the output directory of a StoreWriter; ConfigError naming `command` when it cannot be one.
const fs::path& make_output_dir(const fs::path& dir, const std::string& command) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw ConfigError(fmt::format("{}: --out must be a directory, got a file: {}", command, dir.string()));
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw ConfigError(
        fmt::format("{}: cannot create the output directory {}: {}", command, dir.string(), ec.message()));
  }
  return dir;
}

}  // namespace

StoreWriter::StoreWriter(const fs::path& dir, const std::string& command)
    : dir_(dir), command_(command), lock_(make_output_dir(dir, command), command) {
  if (ResultsStore::exists(dir_)) {
    throw ConfigError(
        fmt::format("{}: --out {} already holds results; choose a new directory", command_, dir_.string()));
  }
}

void StoreWriter::refuse_links() const {
  const fs::path runs = store_path(dir_, StorePart::runs);
  std::error_code ec;
  for (const fs::path& p : {store_path(dir_, StorePart::traces), runs, fs::path(runs.string() + ".tmp"),
                            store_path(dir_, StorePart::matrix), store_path(dir_, StorePart::cells),
                            store_path(dir_, StorePart::manifest)}) {
    if (fs::is_symlink(p, ec)) {
      throw ConfigError(
          fmt::format("{}: {} is a symbolic link; noisebench does not write through links in a "
                      "results directory: remove it or choose another --out",
                      command_, p.string()));
    }
  }
}

void StoreWriter::begin() {
  const fs::path traces = store_path(dir_, StorePart::traces);
  fs::create_directories(traces);
  std::error_code ec;
  if (fs::is_symlink(traces, ec)) {
    throw ConfigError(
        fmt::format("{}: {} is a symbolic link; noisebench does not write through links in a results "
                    "directory: remove it or choose another --out",
                    command_, traces.string()));
  }
}

void StoreWriter::add_line(std::string_view line) {
  runs_ += line;
  runs_ += '\n';
}

void StoreWriter::add(const RunRecord& record) { runs_ += record_line(record); }

bool StoreWriter::copy_trace(const fs::path& from, const std::string& relative) const {
  const fs::path source = from / relative, target = dir_ / relative;
  std::error_code ec;
  if (fs::is_symlink(target, ec)) {
    throw ConfigError(
        fmt::format("{}: {} is a symbolic link; noisebench does not write through links in a "
                    "results directory",
                    command_, target.string()));
  }
  if (!fs::exists(source)) return false;
  if (!fs::is_regular_file(source)) {
    throw ConfigError(fmt::format("{}: {} (a run's trace) must be a regular file", command_, source.string()));
  }
  fs::create_directories(target.parent_path());
  fs::copy_file(source, target, fs::copy_options::overwrite_existing);
  return true;
}

std::string StoreWriter::write_trace(std::size_t cell, int run, const std::string& csv) const {
  const std::string rel = trace_name(cell, run);
  write_file_atomically(dir_ / rel, csv);
  return rel;
}

void StoreWriter::finish(const json& matrix, const json& cells, const json& manifest) {
  if (!cells.is_null()) ResultsStore::write_document(dir_, StorePart::cells, cells);
  ResultsStore::write_document(dir_, StorePart::manifest, manifest);
  write_file_atomically(store_path(dir_, StorePart::runs), runs_, true);
  ResultsStore::write_document(dir_, StorePart::matrix, matrix);
}

}  // namespace noisebench
