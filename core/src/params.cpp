#include <noisebench/aggregation.hpp>
#include <noisebench/error.hpp>
#include <noisebench/params.hpp>
#include <noisebench/suggest.hpp>

#include <fmt/format.h>

#include <cmath>

namespace noisebench {

using nlohmann::json;

const char* to_string(ParamType type) noexcept {
  switch (type) {
    case ParamType::boolean:
      return "boolean";
    case ParamType::integer:
      return "integer";
    case ParamType::number:
      return "number";
    case ParamType::string:
      return "string";
    case ParamType::choice:
      return "choice";
    case ParamType::number_list:
      return "number_list";
    case ParamType::aggregate:
      return "aggregate";
    case ParamType::json:
      return "json";
  }
  return "unknown";
}

namespace {

ParamType type_from_string(const std::string& s) {
  for (auto t : {ParamType::boolean, ParamType::integer, ParamType::number, ParamType::string, ParamType::choice,
                 ParamType::number_list, ParamType::aggregate, ParamType::json}) {
    if (s == to_string(t)) return t;
  }
  throw PluginLoadError("schema: unknown parameter type '" + s + "'");
}

Param make(std::string name, ParamType type, json def, std::string doc) {
  Param p;
  p.name = std::move(name);
  p.type = type;
  p.default_value = std::move(def);
  p.doc = std::move(doc);
  return p;
}

std::string number_text(double v) { return fmt::format("{}", v); }

}  // namespace

Param Param::boolean(std::string name, bool def, std::string doc) {
  return make(std::move(name), ParamType::boolean, def, std::move(doc));
}
Param Param::integer(std::string name, long long def, std::string doc) {
  return make(std::move(name), ParamType::integer, def, std::move(doc));
}
Param Param::number(std::string name, double def, std::string doc) {
  return make(std::move(name), ParamType::number, def, std::move(doc));
}
Param Param::string(std::string name, std::string def, std::string doc) {
  return make(std::move(name), ParamType::string, std::move(def), std::move(doc));
}
Param Param::choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  Param p = make(std::move(name), ParamType::choice, std::move(def), std::move(doc));
  p.choices = std::move(choices);
  return p;
}
Param Param::number_list(std::string name, json def, std::string doc) {
  return make(std::move(name), ParamType::number_list, std::move(def), std::move(doc));
}
Param Param::aggregate(std::string name, json def, std::string doc) {
  return make(std::move(name), ParamType::aggregate, std::move(def), std::move(doc));
}
Param Param::any(std::string name, json def, std::string doc) {
  return make(std::move(name), ParamType::json, std::move(def), std::move(doc));
}

std::string Param::rule() const {
  switch (type) {
    case ParamType::boolean:
      return "be true or false";
    case ParamType::string:
      return "be a string";
    case ParamType::choice: {
      std::string s = "be one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
    case ParamType::aggregate:
      return "be one of worst, best, mean, median or {\"power\": s}";
    case ParamType::json:
      return "be valid for this component";
    case ParamType::number_list: {
      std::string s = "be a list of numbers";
      if (length) s = fmt::format("be a list of {} numbers", *length);
      return s;
    }
    case ParamType::integer:
    case ParamType::number: {
      const std::string what = type == ParamType::integer ? "be an integer" : "be a number";
      if (min && max) {
        return fmt::format("{} in {}{}, {}{}", what, min_exclusive ? "(" : "[", number_text(*min), number_text(*max),
                           max_exclusive ? ")" : "]");
      }
      if (min) return fmt::format("{} {} {}", what, min_exclusive ? ">" : ">=", number_text(*min));
      if (max) return fmt::format("{} {} {}", what, max_exclusive ? "<" : "<=", number_text(*max));
      return what;
    }
  }
  return "";
}

Schema& Schema::add(Param p) {
  if (find(p.name) != nullptr) throw PluginLoadError("schema: parameter '" + p.name + "' declared twice");
  // Every factory takes a default; a mandatory parameter has none.
  if (p.required) p.default_value = nullptr;
  params_.push_back(std::move(p));
  return *this;
}

const Param* Schema::find(const std::string& name) const noexcept {
  for (const auto& p : params_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

Schema Schema::with_defaults(const json& overrides) const {
  Schema copy = *this;
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    bool found = false;
    for (auto& p : copy.params_) {
      if (p.name == it.key()) {
        p.default_value = it.value();
        p.required = false;  // a preset that gives a mandatory parameter a default makes it optional
        found = true;
      }
    }
    if (!found) throw PluginLoadError("schema: preset default for unknown parameter '" + it.key() + "'");
  }
  return copy;
}

json Schema::to_json() const {
  json out = json::array();
  for (const auto& p : params_) {
    json j{{"name", p.name}, {"type", to_string(p.type)}, {"default", p.default_value}, {"doc", p.doc}};
    if (p.min) j["min"] = *p.min;
    if (p.max) j["max"] = *p.max;
    if (p.min_exclusive) j["min_exclusive"] = true;
    if (p.max_exclusive) j["max_exclusive"] = true;
    if (!p.choices.empty()) j["choices"] = p.choices;
    if (p.length) j["length"] = *p.length;
    if (p.required) j["required"] = true;
    out.push_back(std::move(j));
  }
  return out;
}

Schema Schema::from_json(const json& j) {
  Schema s;
  if (!j.is_array()) throw PluginLoadError("schema: must be an array of parameters");
  for (const auto& e : j) {
    Param p;
    p.name = e.at("name").get<std::string>();
    p.type = type_from_string(e.at("type").get<std::string>());
    p.default_value = e.value("default", json());
    p.doc = e.value("doc", "");
    if (e.contains("min")) p.min = e.at("min").get<double>();
    if (e.contains("max")) p.max = e.at("max").get<double>();
    p.min_exclusive = e.value("min_exclusive", false);
    p.max_exclusive = e.value("max_exclusive", false);
    if (e.contains("choices")) p.choices = e.at("choices").get<std::vector<std::string>>();
    if (e.contains("length")) p.length = e.at("length").get<std::size_t>();
    p.required = e.value("required", false);
    s.add(std::move(p));
  }
  return s;
}

namespace {

// Renders at most about `limit` characters of `v`, never descending more than
// a few levels: a message never serialises a huge or deeply nested value whole.
void render(const json& v, int depth, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  if (!v.is_structured()) {
    std::string s = v.is_string() && v.get_ref<const std::string&>().size() > limit
                        ? json(v.get_ref<const std::string&>().substr(0, limit))
                              .dump(-1, ' ', false, json::error_handler_t::replace)
                        : v.dump(-1, ' ', false, json::error_handler_t::replace);
    out += s;
    return;
  }
  const bool array = v.is_array();
  out += array ? '[' : '{';
  if (depth >= 4 && !v.empty()) {
    out += "...";
  } else {
    bool first = true;
    for (auto it = v.begin(); it != v.end() && out.size() <= limit; ++it) {
      if (!first) out += ',';
      first = false;
      if (!array) out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ':';
      render(it.value(), depth + 1, out, limit);
    }
  }
  out += array ? ']' : '}';
}

}  // namespace

std::string show_value(const json& v) {
  std::string s;
  render(v, 0, s, 64);
  if (s.size() > 60) {
    // Cut at a character boundary: never inside a UTF-8 sequence (the text
    // is valid UTF-8: render replaces invalid bytes).
    std::size_t cut = 57;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + "...";
  }
  return s;
}

std::string where(const std::string& pointer, const std::string& file) {
  if (pointer.empty() && file.empty()) return "";
  if (file.empty()) return " (at " + pointer + ")";
  if (pointer.empty()) return " (in " + file + ")";
  return " (at " + pointer + " in " + file + ")";
}

namespace {

bool in_range(const Param& p, double v) {
  if (p.min && (p.min_exclusive ? !(v > *p.min) : !(v >= *p.min))) return false;
  if (p.max && (p.max_exclusive ? !(v < *p.max) : !(v <= *p.max))) return false;
  return true;
}

bool valid(const Param& p, const json& v) {
  switch (p.type) {
    case ParamType::boolean:
      return v.is_boolean();
    case ParamType::integer:
      return (v.is_number_integer() || (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>())) &&
             in_range(p, v.get<double>());
    case ParamType::number:
      return v.is_number() && std::isfinite(v.get<double>()) && in_range(p, v.get<double>());
    case ParamType::string:
      return v.is_string();
    case ParamType::choice:
      return v.is_string() && std::find(p.choices.begin(), p.choices.end(), v.get<std::string>()) != p.choices.end();
    case ParamType::number_list:
      if (!v.is_array()) return false;
      if (p.length && v.size() != *p.length) return false;
      for (const auto& e : v) {
        if (!e.is_number() || !std::isfinite(e.get<double>())) return false;
      }
      return true;
    case ParamType::aggregate:
      try {
        Aggregation::parse(v);
        return true;
      } catch (const ParameterError&) {
        return false;
      }
    case ParamType::json:
      return true;
  }
  return false;
}

}  // namespace

json Schema::resolve(const json& given, const std::string& subject, const std::string& pointer,
                     const std::string& file) const {
  if (!given.is_null() && !given.is_object()) {
    throw ParameterError(subject + ": params must be an object, got " + show_value(given) + where(pointer, file));
  }
  json out = json::object();
  if (given.is_object()) {
    for (auto it = given.begin(); it != given.end(); ++it) {
      out[it.key()] = check(it.key(), it.value(), subject, pointer + "/" + it.key(), file);
    }
  }
  for (const auto& p : params_) {
    if (out.contains(p.name)) continue;
    if (p.required) {
      throw ParameterError(subject + ": " + p.name + " is required (" + p.doc + ")" + where(pointer, file));
    }
    if (p.default_value.is_null()) continue;
    // A default outside its own rule is the component's fault; it would
    // reach the constructor unchecked.
    if (!valid(p, p.default_value)) {
      throw ParameterError(subject + ": the default of " + p.name + ", " + show_value(p.default_value) +
                           ", breaks its own rule (must " + p.rule() + "): a fault of the component; give " + p.name +
                           " in the matrix" + where(pointer, file));
    }
    out[p.name] = p.default_value;
  }
  return out;
}

json Schema::check(const std::string& name, const json& value, const std::string& subject, const std::string& at,
                   const std::string& file) const {
  const Param* p = find(name);
  if (p == nullptr) {
    std::vector<std::string> names;
    for (const auto& q : params_) names.push_back(q.name);
    throw ParameterError(subject + ": unknown parameter '" + show_name(name) + "'" + did_you_mean(name, names) +
                         where(at, file));
  }
  if (!valid(*p, value)) {
    std::string hint;
    if (p->type == ParamType::choice && value.is_string()) hint = did_you_mean(value.get<std::string>(), p->choices);
    if (p->type == ParamType::aggregate && value.is_string()) {
      hint = did_you_mean(value.get<std::string>(), {"worst", "best", "mean", "median"});
    }
    throw ParameterError(subject + ": " + p->name + " must " + p->rule() + ", got " + show_value(value) + hint +
                         where(at, file));
  }
  if (p->type == ParamType::integer && value.is_number_float()) return static_cast<long long>(value.get<double>());
  return value;
}

}  // namespace noisebench
