#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/params.hpp>
#include <noisebench/rng.hpp>
#include <noisebench/suggest.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench {

std::size_t json_depth_exceeded(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

namespace {

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return fmt::format("line {}, column {}", line, column);
}

/// Follows the parser through the document to refuse a key given twice in
/// one object: JSON parsers keep one of the two values (nlohmann the last),
/// so a matrix with "runs" twice would silently run what its author did not
/// read. Knows where it is, to name the duplicate with its JSON pointer.
class DuplicateKeys {
 public:
  explicit DuplicateKeys(const std::string& subject) : subject_(subject) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        element();
        frames_.push_back({true, {}, {}, 0});
        break;
      case json::parse_event_t::array_start:
        element();
        frames_.push_back({false, {}, {}, 0});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        Frame& f = frames_.back();
        if (!f.keys.insert(key).second) {
          throw ConfigError(fmt::format("{}: key '{}' must appear once in an object, got it twice (at {})", subject_,
                                        key, (pointer_to_top() / key).to_string()));
        }
        f.key = key;
        break;
      }
      case json::parse_event_t::value:
        element();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    // the member being read (objects)
    std::size_t count;  // elements begun so far (arrays)
  };

  // A value or container begins: one more element of an enclosing array.
  void element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().count;
  }

  // The pointer of the innermost open container (json_pointer escapes '~' and '/').
  json::json_pointer pointer_to_top() const {
    json::json_pointer out;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      out = f.object ? out / f.key : out / (f.count - 1);
    }
    return out;
  }

  const std::string& subject_;
  std::vector<Frame> frames_;
};

}  // namespace

json parse_json_text(const std::string& text, const std::string& subject, std::size_t max_depth) {
  if (const auto at = json_depth_exceeded(text, max_depth); at != std::string::npos) {
    throw ConfigError(fmt::format("{}: JSON must nest at most {} levels deep, got more (at {})", subject, max_depth,
                                  line_column(text, at)));
  }
  try {
    return json::parse(text, DuplicateKeys(subject));
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    throw ConfigError(fmt::format("{}: malformed JSON: {}", subject, what));
  } catch (const json::exception& e) {
    // A number out of range ("1e400"): nlohmann names the literal but not where it is.
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    std::string at;
    if (const auto q1 = what.find('\''), q2 = what.rfind('\''); q1 != std::string::npos && q2 > q1) {
      if (const auto pos = text.find(what.substr(q1 + 1, q2 - q1 - 1)); pos != std::string::npos) {
        at = " (at " + line_column(text, pos) + ")";
      }
    }
    throw ConfigError(fmt::format("{}: malformed JSON: {}: numbers must fit a double{}", subject, what, at));
  }
}

json read_json_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw ConfigError(fmt::format("{}: must be a JSON file, got a directory", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open file: no such file or not readable", file.string()));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxJsonFileBytes) {
      throw ConfigError(
          fmt::format("{}: must be a JSON file of at most {} MiB, got more", file.string(), kMaxJsonFileBytes >> 20));
    }
  }
  return parse_json_text(text, file.string());
}

namespace {

/// True when `v` nests deeper than `limit` (walks at most `limit` levels).
bool deeper_than(const json& v, std::size_t limit) {
  if (!v.is_structured()) return false;
  if (limit == 0) return true;
  for (const auto& e : v) {
    if (deeper_than(e, limit - 1)) return true;
  }
  return false;
}

/// Checks one JSON object of the matrix against its allowed fields.
class Ctx {
 public:
  Ctx(std::string file, const MatrixLimits& limits) : file_(std::move(file)), limits_(limits) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& field, const std::string& rule,
                         const json& value, const std::string& hint = "") const {
    throw ConfigError(
        fmt::format("{}: {} must {}, got {}{}{}", file_, field, rule, show_value(value), hint, where(pointer, "")));
  }

  void only(const json& obj, const std::string& pointer, const std::vector<std::string>& allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
        throw ConfigError(fmt::format("{}: unknown field '{}'{}{}", file_, show_name(it.key()),
                                      did_you_mean(it.key(), allowed),
                                      where(pointer + "/" + pointer_token(it.key()), "")));
      }
    }
  }

  void object(const json& v, const std::string& pointer, const std::string& field) const {
    if (!v.is_object()) fail(pointer, field, "be an object", v);
  }

  /// An integer in [min, max]; whole floats (1e3) count. Nothing is clamped.
  std::int64_t integer(const json& v, const std::string& pointer, const std::string& field, std::int64_t min,
                       std::int64_t max = std::numeric_limits<std::int64_t>::max()) const {
    const std::string low = fmt::format("be an integer >= {}", min);
    const std::string high = max == std::numeric_limits<std::int64_t>::max() ? std::string("be an integer < 2^63")
                                                                             : fmt::format("be an integer <= {}", max);
    if (!v.is_number_integer() && !(v.is_number_float() && v.get<double>() == std::floor(v.get<double>()))) {
      fail(pointer, field, low, v);
    }
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max))
      fail(pointer, field, high, v);
    if (v.is_number_float() && v.get<double>() > 9.2e18) fail(pointer, field, high, v);
    if (v.is_number_float() && v.get<double>() < -9.2e18) fail(pointer, field, low, v);
    const auto n = v.is_number_unsigned()  ? static_cast<std::int64_t>(v.get<std::uint64_t>())
                   : v.is_number_integer() ? v.get<std::int64_t>()
                                           : static_cast<std::int64_t>(v.get<double>());
    if (n < min) fail(pointer, field, low, v);
    if (n > max) fail(pointer, field, high, v);
    return n;
  }

  std::string string(const json& v, const std::string& pointer, const std::string& field, bool nonempty) const {
    if (!v.is_string() || (nonempty && v.get<std::string>().empty())) {
      fail(pointer, field, nonempty ? "be a non-empty string" : "be a string", v);
    }
    return v.get<std::string>();
  }

  const std::string& file() const noexcept { return file_; }
  const MatrixLimits& limits() const noexcept { return limits_; }

  /// A label: at most kMaxLabelLength bytes of UTF-8, no control characters, no '|'.
  void label(const std::string& label, const std::string& pointer) const {
    if (label.size() > kMaxLabelLength) {
      fail(pointer, "label", fmt::format("have at most {} bytes (UTF-8)", kMaxLabelLength), label,
           fmt::format(" ({} bytes)", label.size()));
    }
    if (!label.empty() && (label.front() == ' ' || label.back() == ' ')) {
      fail(pointer, "label", "not begin or end with a space", label);
    }
    if (label.find('|') != std::string::npos) {
      fail(pointer, "label", "not contain '|' (it separates the labels in a cell's key, which seeds its runs)", label);
    }
    for (const char c : label) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        fail(pointer, "label", "not contain control characters", label);
    }
  }

 private:
  std::string file_;
  MatrixLimits limits_;
};

std::string value_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

/// Label of an expansion: "base" or "base(k=v,k2=v2)".
std::string expansion_label(const std::string& base, const json& swept) {
  if (swept.empty()) return base;
  std::string s = base + "(";
  bool first = true;
  for (auto it = swept.begin(); it != swept.end(); ++it) {
    s += (first ? "" : ",") + it.key() + "=" + value_text(it.value());
    first = false;
  }
  return s + ")";
}

__extension__ using int128 = __int128;

/// A JSON integer (signed or unsigned: every one fits) as a 128-bit integer.
int128 integer_of(const json& x) {
  return x.is_number_unsigned() ? static_cast<int128>(x.get<std::uint64_t>())
                                : static_cast<int128>(x.get<std::int64_t>());
}

/// A range of integers, counted exactly: in double, 2^62 and 2^62 + 2 are
/// the same number (the doubles there are 1024 apart).
std::vector<json> integer_range(const Ctx& ctx, const json& range, const json& step, const std::string& at,
                                const std::string& field, std::size_t max_values) {
  const json& from = range.at("from");
  const json& to = range.at("to");
  const int128 a = integer_of(from), b = integer_of(to), s = integer_of(step);
  if (s <= 0) ctx.fail(at + "/step", field + ".step", "be > 0", step);
  if (a > b) ctx.fail(at + "/to", field + ".to", fmt::format("be >= from ({})", show_value(from)), to);
  const int128 count = (b - a) / s + 1;
  if (count > static_cast<int128>(max_values)) {
    ctx.fail(at, field, fmt::format("expand to at most {} values", max_values), range);
  }
  std::vector<json> out;
  for (int128 k = 0; k < count; ++k) {
    const int128 x = a + k * s;  // within [a, b]: a JSON integer
    if (x > std::numeric_limits<std::int64_t>::max()) {
      out.emplace_back(static_cast<std::uint64_t>(x));
    } else {
      out.emplace_back(static_cast<std::int64_t>(x));
    }
  }
  return out;
}

/// A sweep's values: an array as given, or a range {"from": a, "to": b, "step": s}
/// (step default 1, > 0; from <= to) expanded to a, a + s, ... <= b (integers
/// stay integers).
std::vector<json> sweep_values(const Ctx& ctx, const json& v, const std::string& at, const std::string& field) {
  constexpr std::size_t kMaxValues = 100000;
  if (v.is_array()) {
    if (v.empty()) ctx.fail(at, field, "be a non-empty array of values or a range {\"from\": a, \"to\": b}", v);
    if (v.size() > kMaxValues) {
      ctx.fail(at, field, fmt::format("list at most {} values", kMaxValues), v, fmt::format(" ({} values)", v.size()));
    }
    return {v.begin(), v.end()};
  }
  if (!v.is_object()) ctx.fail(at, field, "be a non-empty array of values or a range {\"from\": a, \"to\": b}", v);
  ctx.only(v, at, {"from", "to", "step"});
  for (const char* key : {"from", "to"}) {
    if (!v.contains(key)) ctx.fail(at, field, fmt::format("have '{}' (a range is {{\"from\": a, \"to\": b}})", key), v);
  }
  const json step = v.contains("step") ? v.at("step") : json(1);
  for (const auto& [key, x] :
       {std::pair<const char*, const json&>{"from", v.at("from")}, {"to", v.at("to")}, {"step", step}}) {
    if (!x.is_number()) ctx.fail(at + "/" + key, field + "." + key, "be a number", x);
  }
  const bool integral = v.at("from").is_number_integer() && v.at("to").is_number_integer() && step.is_number_integer();
  if (integral) return integer_range(ctx, v, step, at, field, kMaxValues);
  const double from = v.at("from").get<double>(), to = v.at("to").get<double>(), by = step.get<double>();
  if (!(by > 0.0)) ctx.fail(at + "/step", field + ".step", "be > 0", step);
  if (!(from <= to))
    ctx.fail(at + "/to", field + ".to", fmt::format("be >= from ({})", show_value(v.at("from"))), v.at("to"));
  const double count = std::floor((to - from) / by + 1e-9) + 1;
  if (!(count <= static_cast<double>(kMaxValues))) {
    ctx.fail(at, field, fmt::format("expand to at most {} values", kMaxValues), v);
  }
  // Decimal from and step (0.1, 2.5): count in units of their last decimal
  // place, so that 0 + 3 x 0.1 is the double nearest 0.3, not
  // 0.30000000000000004 (a value above `to`, and in the label).
  double scale = 1;
  for (int d = 0; d <= 12; ++d, scale *= 10) {
    const auto whole = [&](double x) { return std::abs(x * scale - std::round(x * scale)) <= 1e-6; };
    if (whole(from) && whole(by)) break;
  }
  const bool decimal = scale <= 1e12;
  std::vector<json> out;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(count); ++k) {
    if (decimal) {
      out.emplace_back((std::round(from * scale) + static_cast<double>(k) * std::round(by * scale)) / scale);
    } else {
      out.emplace_back(from + static_cast<double>(k) * by);
    }
  }
  return out;
}

/// A label with `{name}` or `{name:0W}` (zero-padded to W digits) placeholders
/// filled from the entry's resolved parameters: "f{function:02}-d{dimension}".
bool is_label_template(const std::string& label) { return label.find('{') != std::string::npos; }

std::string fill_label(const Ctx& ctx, const std::string& label, const json& params, const std::string& pointer) {
  std::string out;
  std::size_t i = 0;
  while (i < label.size()) {
    if (label[i] != '{') {
      out += label[i++];
      continue;
    }
    const auto close = label.find('}', i);
    if (close == std::string::npos) ctx.fail(pointer, "label", "close every '{' with '}'", label);
    std::string name = label.substr(i + 1, close - i - 1);
    int width = 0;
    if (const auto colon = name.find(':'); colon != std::string::npos) {
      const std::string spec = name.substr(colon + 1);
      name = name.substr(0, colon);
      // W is 1 to 20 digits wide: a whole number has at most 20 characters.
      const bool digits = spec.size() >= 2 && spec.size() <= 3 && spec[0] == '0' &&
                          spec.find_first_not_of("0123456789") == std::string::npos;
      width = digits ? std::stoi(spec.substr(1)) : 0;
      if (width < 1 || width > 20) {
        ctx.fail(pointer, "label", "write a placeholder as {name} or {name:0W} (W from 1 to 20, zero-padded)", label);
      }
    }
    if (!params.contains(name)) {
      std::vector<std::string> names;
      for (auto it = params.begin(); it != params.end(); ++it) names.push_back(it.key());
      ctx.fail(pointer, "label", fmt::format("name a parameter in {{{}}}", name), label, did_you_mean(name, names));
    }
    const json& v = params.at(name);
    if (width > 0 && !v.is_number_integer()) {
      ctx.fail(pointer, "label",
               fmt::format("pad only whole numbers with {{{}:0{}}}; '{}' is {}", name, width, name, value_text(v)),
               label);
    }
    if (width > 0) {
      const auto n = v.get<std::int64_t>();
      const std::uint64_t magnitude =
          n < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
      out += fmt::format("{}{:0{}}", n < 0 ? "-" : "", magnitude, width);
    } else {
      out += value_text(v);
    }
    i = close + 1;
  }
  return out;
}

std::int64_t parse_budget(const Ctx& ctx, const json& b, const std::string& pointer) {
  ctx.object(b, pointer, "budget");
  ctx.only(b, pointer, {"evaluations"});
  if (!b.contains("evaluations")) ctx.fail(pointer, "budget", "have an 'evaluations' field", b);
  return ctx.integer(b.at("evaluations"), pointer + "/evaluations", "budget.evaluations", 1);
}

/// Calls `f(index)` for every combination of one element of each of
/// `sizes.size()` lists, index[k] < sizes[k], the last list fastest (once, with
/// an empty index, when there are no lists; never when a list is empty). The
/// one cartesian product of the matrix: sweep axes and noise stacks.
template <class F>
void for_each_combination(const std::vector<std::size_t>& sizes, F&& f) {
  if (std::find(sizes.begin(), sizes.end(), std::size_t{0}) != sizes.end()) return;
  std::vector<std::size_t> index(sizes.size(), 0);
  for (;;) {
    f(static_cast<const std::vector<std::size_t>&>(index));
    std::size_t a = sizes.size();
    for (;;) {
      if (a == 0) return;
      --a;
      if (++index[a] < sizes[a]) break;
      index[a] = 0;
    }
  }
}

/// The number of combinations `for_each_combination` makes (as a double: it may be huge).
double combinations(const std::vector<std::size_t>& sizes) {
  double product = 1;
  for (const std::size_t n : sizes) product *= static_cast<double>(n);
  return product;
}

/// One matrix entry's fields before its sweep is expanded.
struct Entry {
  std::string plugin, label;
  const ComponentInfo* info = nullptr;
  json params = json::object();  ///< each given parameter checked
  std::optional<std::int64_t> budget;
  std::vector<std::pair<std::string, std::vector<json>>> axes;  ///< the swept parameters and their values
};

/// The entry's own fields: plugin (a known component), label, params, budget.
Entry parse_entry_fields(const Ctx& ctx, const json& e, const std::string& pointer, ComponentKind kind,
                         const Registry& registry, bool allow_budget) {
  ctx.object(e, pointer, std::string(to_string(kind)) + " entry");
  std::vector<std::string> allowed{"plugin", "label", "params", "sweep"};
  if (allow_budget) allowed.push_back("budget");
  ctx.only(e, pointer, allowed);
  if (!e.contains("plugin")) ctx.fail(pointer, "plugin", "be given (the component name)", e);
  Entry out;
  out.plugin = ctx.string(e.at("plugin"), pointer + "/plugin", "plugin", true);
  try {
    out.info = &registry.get(out.plugin, kind);
  } catch (const ConfigError& err) {
    throw ConfigError(fmt::format("{}: {}{}", ctx.file(), err.what(), where(pointer + "/plugin", "")));
  }
  out.label = out.plugin;
  if (e.contains("label")) out.label = ctx.string(e.at("label"), pointer + "/label", "label", true);
  if (e.contains("params")) {
    ctx.object(e.at("params"), pointer + "/params", "params");
    out.params = e.at("params");
  }
  if (e.contains("budget")) out.budget = parse_budget(ctx, e.at("budget"), pointer + "/budget");
  // Check given parameters one by one so that errors point at the right place.
  for (auto it = out.params.begin(); it != out.params.end(); ++it) {
    try {
      it.value() = out.info->schema.check(it.key(), it.value(), out.plugin,
                                          pointer + "/params/" + pointer_token(it.key()), ctx.file());
    } catch (const ParameterError& err) {
      throw ConfigError(err.what());
    }
  }
  return out;
}

/// The entry's sweep: each swept parameter with its checked values, and the size of the expansion.
void parse_sweep(const Ctx& ctx, const json& e, const std::string& pointer, Entry& entry) {
  if (!e.contains("sweep")) return;
  const auto& sweep = e.at("sweep");
  ctx.object(sweep, pointer + "/sweep", "sweep");
  if (sweep.empty()) {
    ctx.fail(pointer + "/sweep", "sweep", "name at least one parameter (leave 'sweep' out to run the entry as it is)",
             sweep);
  }
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const std::string at = pointer + "/sweep/" + pointer_token(it.key());
    const std::vector<json> given = sweep_values(ctx, it.value(), at, "sweep." + it.key());
    if (entry.params.contains(it.key())) {
      ctx.fail(at, "sweep." + it.key(), "not also be set in params", entry.params.at(it.key()));
    }
    std::vector<json> values;
    for (std::size_t i = 0; i < given.size(); ++i) {
      try {
        values.push_back(entry.info->schema.check(
            it.key(), given[i], entry.plugin, it.value().is_array() ? at + "/" + std::to_string(i) : at, ctx.file()));
      } catch (const ParameterError& err) {
        throw ConfigError(err.what());
      }
      // A value given twice would make two cells of one configuration.
      for (std::size_t j = 0; j < i; ++j) {
        if (values[j] == values[i]) {
          ctx.fail(it.value().is_array() ? at + "/" + std::to_string(i) : at, "sweep." + it.key(),
                   fmt::format("hold distinct values (entry {} repeats entry {})", i, j), given[i]);
        }
      }
    }
    entry.axes.emplace_back(it.key(), std::move(values));
  }
  // The expansion's size before anything is expanded.
  std::vector<std::size_t> sizes;
  for (const auto& a : entry.axes) sizes.push_back(a.second.size());
  const double product = combinations(sizes);
  if (product > static_cast<double>(ctx.limits().max_cells)) {
    ctx.fail(pointer + "/sweep", "sweep",
             fmt::format("expand to at most {} combinations (--max-cells)", ctx.limits().max_cells), e.at("sweep"),
             fmt::format(" ({:.0f} combinations)", product));
  }
}

/// One component per combination of the swept values, each resolved against the schema and labelled.
std::vector<ComponentSpec> expand_entry(const Ctx& ctx, const Entry& entry, const std::string& pointer) {
  std::vector<std::size_t> sizes;
  for (const auto& a : entry.axes) sizes.push_back(a.second.size());
  std::vector<ComponentSpec> out;
  for_each_combination(sizes, [&](const std::vector<std::size_t>& index) {
    ComponentSpec spec;
    spec.plugin = entry.plugin;
    spec.pointer = pointer;
    spec.budget = entry.budget;
    spec.swept = json::object();
    json merged = entry.params;
    for (std::size_t a = 0; a < entry.axes.size(); ++a) {
      merged[entry.axes[a].first] = entry.axes[a].second[index[a]];
      spec.swept[entry.axes[a].first] = entry.axes[a].second[index[a]];
    }
    try {
      spec.params = entry.info->schema.resolve(merged, entry.plugin, pointer + "/params", ctx.file());
    } catch (const ParameterError& err) {
      throw ConfigError(err.what());
    }
    spec.label = is_label_template(entry.label) ? fill_label(ctx, entry.label, spec.params, pointer + "/label")
                                                : expansion_label(entry.label, spec.swept);
    ctx.label(spec.label, pointer + "/label");
    out.push_back(std::move(spec));
  });
  return out;
}

/// Parses one entry and expands its sweep. Validates plugin name and every parameter.
std::vector<ComponentSpec> parse_entry(const Ctx& ctx, const json& e, const std::string& pointer, ComponentKind kind,
                                       const Registry& registry, bool allow_budget) {
  Entry entry = parse_entry_fields(ctx, e, pointer, kind, registry, allow_budget);
  parse_sweep(ctx, e, pointer, entry);
  if (!is_label_template(entry.label)) ctx.label(entry.label, pointer + "/label");
  return expand_entry(ctx, entry, pointer);
}

/// Noise element: one entry or a list (a stack). Sweeps inside a stack expand the stack.
std::vector<NoiseSpec> parse_noise(const Ctx& ctx, const json& e, const std::string& pointer,
                                   const Registry& registry) {
  std::vector<std::vector<ComponentSpec>> layers;
  if (e.is_array()) {
    if (e.empty()) ctx.fail(pointer, "noise stack", "hold at least one noise entry", e);
    for (std::size_t i = 0; i < e.size(); ++i) {
      layers.push_back(
          parse_entry(ctx, e[i], pointer + "/" + std::to_string(i), ComponentKind::noise, registry, false));
    }
  } else {
    layers.push_back(parse_entry(ctx, e, pointer, ComponentKind::noise, registry, false));
  }
  std::vector<std::size_t> sizes;
  for (const auto& l : layers) sizes.push_back(l.size());
  const double product = combinations(sizes);
  if (product > static_cast<double>(ctx.limits().max_cells)) {
    ctx.fail(pointer, "noise stack", fmt::format("expand to at most {} stacks (--max-cells)", ctx.limits().max_cells),
             e, fmt::format(" ({:.0f} stacks)", product));
  }
  std::vector<NoiseSpec> out;
  for_each_combination(sizes, [&](const std::vector<std::size_t>& index) {
    NoiseSpec spec;
    spec.pointer = pointer;
    for (std::size_t l = 0; l < layers.size(); ++l) {
      spec.layers.push_back(layers[l][index[l]]);
      spec.label += (l ? "+" : "") + layers[l][index[l]].label;
    }
    ctx.label(spec.label, pointer);
    out.push_back(std::move(spec));
  });
  return out;
}

template <class T>
void unique_labels(const Ctx& ctx, const std::vector<T>& specs, const std::string& what) {
  std::map<std::string, std::string> seen;
  for (const auto& s : specs) {
    auto [it, inserted] = seen.emplace(s.label, s.pointer);
    if (!inserted) {
      throw ConfigError(fmt::format("{}: {} label '{}' is used twice (at {} and {}); give one of them a 'label'",
                                    ctx.file(), what, s.label, it->second, s.pointer));
    }
  }
}

/// The top-level fields: name, description, seed, runs; the top-level budget, if given.
std::optional<std::int64_t> parse_header(const Ctx& ctx, const json& doc, Matrix& m) {
  if (!doc.contains("name")) ctx.fail("/name", "name", "be given", nullptr);
  m.name = ctx.string(doc.at("name"), "/name", "name", true);
  // The default output directory is results/<name>: the name must be one path component.
  bool safe = m.name.size() <= kMaxLabelLength && m.name != "." && m.name != "..";
  for (const char c : m.name) {
    safe = safe && c != '/' && c != '\\' && static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  }
  if (!safe) {
    ctx.fail("/name", "name",
             fmt::format("be a file name of at most {} bytes (no '/', '\\' or control characters, not . or "
                         "..): it names the default output directory results/<name>",
                         kMaxLabelLength),
             doc.at("name"));
  }
  if (m.name.front() == ' ' || m.name.back() == ' ')
    ctx.fail("/name", "name", "not begin or end with a space", doc.at("name"));
  if (doc.contains("$schema")) ctx.string(doc.at("$schema"), "/$schema", "$schema", true);
  if (doc.contains("description"))
    m.description = ctx.string(doc.at("description"), "/description", "description", false);
  if (doc.contains("seed")) m.seed = static_cast<std::uint64_t>(ctx.integer(doc.at("seed"), "/seed", "seed", 0));
  if (!doc.contains("runs")) ctx.fail("/runs", "runs", "be given (runs per cell)", nullptr);
  m.runs = static_cast<int>(ctx.integer(doc.at("runs"), "/runs", "runs", 1, 1'000'000));
  std::optional<std::int64_t> budget;
  if (doc.contains("budget")) budget = parse_budget(ctx, doc.at("budget"), "/budget");
  return budget;
}

/// The matrix's components after sweep expansion.
struct Components {
  std::vector<ComponentSpec> problems, optimizers;
  std::vector<NoiseSpec> noises;
};

/// The problems, noise stacks and optimizers, expanded; labels unique in each list.
Components parse_components(const Ctx& ctx, const json& doc, const Registry& registry) {
  auto list = [&](const char* key, bool required) -> const json* {
    const std::string at = std::string("/") + key;
    if (!doc.contains(key)) {
      if (required) ctx.fail(at, key, "be given (a non-empty array)", nullptr);
      return nullptr;
    }
    const json& v = doc.at(key);
    if (!v.is_array() || (required && v.empty())) ctx.fail(at, key, "be a non-empty array", v);
    return &v;
  };
  Components c;
  const json* ps = list("problems", true);
  for (std::size_t i = 0; i < ps->size(); ++i) {
    auto v = parse_entry(ctx, (*ps)[i], "/problems/" + std::to_string(i), ComponentKind::problem, registry, true);
    c.problems.insert(c.problems.end(), v.begin(), v.end());
  }
  if (const json* ns = list("noise", false); ns != nullptr) {
    for (std::size_t i = 0; i < ns->size(); ++i) {
      auto v = parse_noise(ctx, (*ns)[i], "/noise/" + std::to_string(i), registry);
      c.noises.insert(c.noises.end(), v.begin(), v.end());
    }
  }
  if (c.noises.empty()) c.noises.push_back(NoiseSpec{{}, "none", "/noise"});
  const json* os = list("optimizers", true);
  for (std::size_t i = 0; i < os->size(); ++i) {
    auto v = parse_entry(ctx, (*os)[i], "/optimizers/" + std::to_string(i), ComponentKind::optimizer, registry, true);
    c.optimizers.insert(c.optimizers.end(), v.begin(), v.end());
  }
  unique_labels(ctx, c.problems, "problem");
  unique_labels(ctx, c.noises, "noise");
  unique_labels(ctx, c.optimizers, "optimizer");
  return c;
}

/// "assessment": how each run's final score is measured.
AssessmentSpec parse_assessment(const Ctx& ctx, const json& doc) {
  AssessmentSpec spec;
  if (!doc.contains("assessment")) return spec;
  const json& a = doc.at("assessment");
  ctx.object(a, "/assessment", "assessment");
  ctx.only(a, "/assessment", {"mode", "selection_samples", "final_samples"});
  if (a.contains("selection_samples")) {
    spec.selection_samples = static_cast<int>(
        ctx.integer(a.at("selection_samples"), "/assessment/selection_samples", "selection_samples", 1, 100000));
  }
  if (a.contains("final_samples")) {
    spec.final_samples =
        static_cast<int>(ctx.integer(a.at("final_samples"), "/assessment/final_samples", "final_samples", 1, 100000));
  }
  if (a.contains("mode")) {
    const std::string mode = ctx.string(a.at("mode"), "/assessment/mode", "mode", true);
    const std::vector<std::string> modes{"auto", "true_value", "reevaluate"};
    if (mode == "auto") {
      spec.mode = AssessmentSpec::Mode::automatic;
    } else if (mode == "true_value") {
      spec.mode = AssessmentSpec::Mode::true_value;
    } else if (mode == "reevaluate") {
      spec.mode = AssessmentSpec::Mode::reevaluate;
    } else {
      ctx.fail("/assessment/mode", "mode", "be one of auto, true_value, reevaluate", a.at("mode"),
               did_you_mean(mode, modes));
    }
  }
  return spec;
}

/// "report": options of `noisebench report` (targets, budgets; docs/reports.md).
/// Only its shape is checked here; the report library checks its values
/// (the runner asks it to when it loads a matrix: runner/src/commands/commands.hpp).
void check_report_shape(const Ctx& ctx, const json& doc) {
  if (!doc.contains("report")) return;
  const json& r = doc.at("report");
  ctx.object(r, "/report", "report");
  ctx.only(r, "/report", {"targets", "budgets"});
  if (r.contains("targets")) {
    ctx.object(r.at("targets"), "/report/targets", "targets");
    ctx.only(r.at("targets"), "/report/targets", {"per_decade", "from", "to", "values"});
  }
}

/// The size of the expansion, checked against the limits before any cell is made.
void check_size(const Ctx& ctx, const Components& c, int runs) {
  const MatrixLimits& limits = ctx.limits();
  const double cell_count = combinations({c.problems.size(), c.noises.size(), c.optimizers.size()});
  if (cell_count > static_cast<double>(limits.max_cells)) {
    throw ConfigError(
        fmt::format("{}: the matrix must expand to at most {} cells (--max-cells), got {:.0f} ({} "
                    "problems x {} noise stacks x {} optimizers)",
                    ctx.file(), limits.max_cells, cell_count, c.problems.size(), c.noises.size(), c.optimizers.size()));
  }
  if (cell_count * runs > static_cast<double>(limits.max_runs)) {
    throw ConfigError(
        fmt::format("{}: the matrix must expand to at most {} runs (--max-runs), got {:.0f} ({:.0f} "
                    "cells x {} runs){}",
                    ctx.file(), limits.max_runs, cell_count * runs, cell_count, runs, where("/runs", "")));
  }
}

/// Where a component's own refusal points: at the parameter its message
/// names, when it has the shape of every noisebench message
/// ("<component>: <field> must ...") and the entry gives that field under
/// `params` or `sweep`; else at the entry.
std::string refusal_pointer(const json& doc, const std::string& entry, const std::string& message) {
  const auto colon = message.find(": ");
  if (colon == std::string::npos) return entry;
  const auto must = message.find(" must ", colon + 2);
  if (must == std::string::npos) return entry;
  const std::string field = message.substr(colon + 2, must - colon - 2);
  if (field.empty() || field.find_first_of(" :'\"") != std::string::npos) return entry;
  const json::json_pointer at(entry);
  if (!doc.contains(at)) return entry;
  const json& e = doc.at(at);
  for (const char* part : {"params", "sweep"}) {
    if (e.contains(part) && e.at(part).is_object() && e.at(part).contains(field)) {
      return (at / part / field).to_string();
    }
  }
  return entry;
}

/// Each problem instantiated once (its own checks run); its facts, in order.
std::vector<ProblemInfo> instantiate_problems(const Ctx& ctx, const json& doc, const Components& c,
                                              const Registry& registry, const AssessmentSpec& assessment) {
  std::vector<ProblemInfo> infos;
  for (const auto& p : c.problems) {
    try {
      infos.push_back(registry.create_problem(p.plugin, p.params)->info());
    } catch (const Error& err) {
      throw ConfigError(
          fmt::format("{}: {}{}", ctx.file(), err.what(), where(refusal_pointer(doc, p.pointer, err.what()), "")));
    }
    const ProblemInfo& info = infos.back();
    const bool true_mode = assessment.mode == AssessmentSpec::Mode::true_value;
    if (true_mode && !info.has_true_value) {
      throw ConfigError(
          fmt::format("{}: assessment.mode must be auto or reevaluate for problem '{}', which has no "
                      "noise-free value, got \"true_value\"{}",
                      ctx.file(), p.label, where("/assessment/mode", "")));
    }
  }
  return infos;
}

/// Each noise layer bound to each problem, each optimizer checked against each problem.
void check_pairs(const Ctx& ctx, const json& doc, const Components& c, const Registry& registry,
                 const std::vector<ProblemInfo>& infos) {
  for (const auto& n : c.noises) {
    for (const auto& layer : n.layers) {
      for (std::size_t i = 0; i < c.problems.size(); ++i) {
        try {
          registry.create_noise(layer.plugin, layer.params)->bind(infos[i]);
        } catch (const Error& err) {
          throw ConfigError(fmt::format("{}: {} (with problem '{}'){}", ctx.file(), err.what(), c.problems[i].label,
                                        where(refusal_pointer(doc, layer.pointer, err.what()), "")));
        }
      }
    }
  }
  for (const auto& o : c.optimizers) {
    std::unique_ptr<Optimizer> opt;
    try {
      opt = registry.create_optimizer(o.plugin, o.params);
    } catch (const Error& err) {
      throw ConfigError(
          fmt::format("{}: {}{}", ctx.file(), err.what(), where(refusal_pointer(doc, o.pointer, err.what()), "")));
    }
    for (std::size_t i = 0; i < c.problems.size(); ++i) {
      try {
        opt->check(infos[i]);
      } catch (const Error& err) {
        throw ConfigError(fmt::format("{}: {} cannot run on problem '{}': {}{}", ctx.file(), o.label,
                                      c.problems[i].label, err.what(), where(o.pointer, "")));
      }
    }
  }
}

/// The cells: problems x noise stacks x optimizers, the last fastest.
std::vector<Cell> expand_cells(const Ctx& ctx, const Components& c, const std::optional<std::int64_t>& budget) {
  std::vector<Cell> cells;
  for_each_combination(
      {c.problems.size(), c.noises.size(), c.optimizers.size()}, [&](const std::vector<std::size_t>& index) {
        Cell cell;
        cell.index = cells.size();
        cell.problem = c.problems[index[0]];
        cell.noise = c.noises[index[1]];
        cell.optimizer = c.optimizers[index[2]];
        const ComponentSpec& p = cell.problem;
        const ComponentSpec& o = cell.optimizer;
        const auto b = o.budget ? o.budget : (p.budget ? p.budget : budget);
        if (!b) {
          ctx.fail("/budget", "budget", "be given at the top level or on every problem or optimizer", nullptr);
        }
        cell.budget = *b;
        cell.key = p.label + "|" + cell.noise.label + "|" + o.label;
        cells.push_back(std::move(cell));
      });
  return cells;
}

}  // namespace

Matrix Matrix::load(const fs::path& file, const Registry& registry, const MatrixLimits& limits) {
  return from_json(read_json_file(file), file.string(), registry, limits);
}

Matrix Matrix::from_json(const json& doc, const std::string& file, const Registry& registry,
                         const MatrixLimits& limits) {
  const Ctx ctx(file, limits);
  if (deeper_than(doc, kMaxJsonDepth)) {
    throw ConfigError(fmt::format("{}: JSON must nest at most {} levels deep, got more", file, kMaxJsonDepth));
  }
  ctx.object(doc, "", "the matrix");
  ctx.only(doc, "",
           {"$schema", "name", "description", "seed", "runs", "budget", "problems", "noise", "optimizers", "assessment",
            "report"});
  Matrix m;
  m.source = doc;
  const std::optional<std::int64_t> budget = parse_header(ctx, doc, m);
  const Components components = parse_components(ctx, doc, registry);
  m.assessment = parse_assessment(ctx, doc);
  check_report_shape(ctx, doc);
  check_size(ctx, components, m.runs);
  // Instantiate every component once: its own checks run before any evaluation.
  const std::vector<ProblemInfo> infos = instantiate_problems(ctx, doc, components, registry, m.assessment);
  check_pairs(ctx, doc, components, registry, infos);
  m.cells = expand_cells(ctx, components, budget);
  return m;
}

std::uint64_t Matrix::seed_of(const Cell& cell, int run) const noexcept {
  return run_seed(seed, cell.key, static_cast<std::uint64_t>(run));
}

}  // namespace noisebench
