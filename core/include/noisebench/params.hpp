/// @file params.hpp
/// Parameter schemas: the data that describes a component's parameters.
///
/// A plugin declares each parameter (name, type, default, range or choices,
/// one-line doc) as data in its descriptor, so that `noisebench describe` and
/// matrix validation work without instantiating the component. The host
/// resolves a matrix entry's `params` against the schema (`resolve`): unknown
/// names are rejected with "did you mean", types and ranges are checked, and
/// defaults are filled in. The plugin's factory receives the resolved object
/// as JSON text and may add checks across parameters of its own.
///
/// Example:
///   Schema s;
///   s.add(Param::number("sigma", 1.0, "standard deviation of the noise").at_least(0.0));
///   s.add(Param::choice("topology", "ring", {"ring", "global"}, "neighbourhood"));
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace noisebench {

/// Parameter types a schema knows.
enum class ParamType {
  boolean,
  integer,
  number,
  string,
  choice,       ///< one string of `choices`
  number_list,  ///< an array of numbers (optionally of a fixed length)
  aggregate,    ///< an Aggregation spec: "worst", "mean", ..., {"power": s}
  json,         ///< anything; the component checks it
};

/// "boolean", "integer", ...
const char* to_string(ParamType type) noexcept;

/// One parameter's description.
struct Param {
  std::string name;
  ParamType type = ParamType::number;
  nlohmann::json default_value;  ///< null: optional without default (absent unless given)
  std::string doc;
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;
  std::optional<std::size_t> length;  ///< number_list: required length
  bool required = false;              ///< mandatory(): a matrix must give it

  static Param boolean(std::string name, bool def, std::string doc);
  static Param integer(std::string name, long long def, std::string doc);
  static Param number(std::string name, double def, std::string doc);
  static Param string(std::string name, std::string def, std::string doc);
  static Param choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
  static Param number_list(std::string name, nlohmann::json def, std::string doc);
  static Param aggregate(std::string name, nlohmann::json def, std::string doc);
  static Param any(std::string name, nlohmann::json def, std::string doc);

  Param& at_least(double v) {
    min = v;
    min_exclusive = false;
    return *this;
  }
  Param& above(double v) {
    min = v;
    min_exclusive = true;
    return *this;
  }
  Param& at_most(double v) {
    max = v;
    max_exclusive = false;
    return *this;
  }
  Param& below(double v) {
    max = v;
    max_exclusive = true;
    return *this;
  }
  Param& of_length(std::size_t n) {
    length = n;
    return *this;
  }
  /// No default: every matrix entry must give the parameter. The default
  /// passed to the factory is dropped when the parameter is added to a Schema.
  Param& mandatory() {
    required = true;
    return *this;
  }

  /// The range as text: "in [0, 1]", ">= 1", "one of ring, global", "".
  std::string rule() const;
};

/// A component's parameters, in declaration order.
class Schema {
 public:
  Schema& add(Param p);
  const std::vector<Param>& params() const noexcept { return params_; }
  const Param* find(const std::string& name) const noexcept;
  /// A copy whose defaults are replaced by `overrides` (presets such as
  /// pso_min); a mandatory parameter given one becomes optional.
  Schema with_defaults(const nlohmann::json& overrides) const;

  nlohmann::json to_json() const;
  static Schema from_json(const nlohmann::json& j);

  /// Checks `given` (an object, or null for none) and returns it with the
  /// defaults filled in. Throws ParameterError:
  ///   "<subject>: <name> must <rule>, got <value> (at <pointer> in <file>)".
  /// `pointer` is the JSON pointer of the params object in the matrix.
  nlohmann::json resolve(const nlohmann::json& given, const std::string& subject, const std::string& pointer,
                         const std::string& file) const;

  /// Checks one value of parameter `name` (at JSON pointer `at`) and returns
  /// it normalised (an integral float becomes an integer). Throws
  /// ParameterError like `resolve`, with "did you mean" for unknown names.
  nlohmann::json check(const std::string& name, const nlohmann::json& value, const std::string& subject,
                       const std::string& at, const std::string& file) const;

 private:
  std::vector<Param> params_;
};

/// Formats a JSON value for an error message (strings quoted, long values cut).
std::string show_value(const nlohmann::json& v);

/// "(at /problems/0/params/dimension in m.json)" or "" when both are empty.
std::string where(const std::string& pointer, const std::string& file);

}  // namespace noisebench
