// `noisebench check-plugin LIB.so`: the conformance checker of plugin
// components (descriptor, schema, create/destroy, library-wide checks) and
// the subcommand. The per-kind checks live in check_components.cpp; the
// contract they test is the one documented in docs/writing-plugins.md.
#include "commands/check_plugin.hpp"
#include "commands/check_components.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/version.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <iostream>
#include <set>

namespace noisebench::cli {

namespace {

/// Stable component and parameter names: what users type in a matrix.
bool is_lower_snake(const std::string& s) {
  if (s.empty() || !std::islower(static_cast<unsigned char>(s.front()))) return false;
  if (s.back() == '_') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

/// "MAJOR.MINOR.PATCH", optionally followed by "-..." or "+...".
bool is_version(const std::string& s) {
  std::size_t i = 0;
  for (int part = 0; part < 3; ++part) {
    const std::size_t start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    if (i == start) return false;
    if (part < 2) {
      if (i >= s.size() || s[i] != '.') return false;
      ++i;
    }
  }
  return i == s.size() || s[i] == '-' || s[i] == '+';
}

CheckResult check_descriptor(const ComponentInfo& c) {
  CheckResult r{false, c.name, "descriptor", ""};
  if (!is_lower_snake(c.name)) {
    r.detail = fmt::format("name must be lower_snake (a-z, 0-9, _; starting with a letter), got \"{}\"", c.name);
  } else if (!is_version(c.version)) {
    r.detail = fmt::format("version must be MAJOR.MINOR.PATCH, got \"{}\"", c.version);
  } else if (c.description.empty() || c.description.find('\n') != std::string::npos) {
    r.detail = fmt::format("description must be one non-empty line, got \"{}\"", c.description);
  } else if (!is_version(c.library_sdk_version)) {
    r.detail = fmt::format("library sdk version must be MAJOR.MINOR.PATCH, got \"{}\"", c.library_sdk_version);
  } else {
    r.passed = true;
    r.detail = fmt::format("{} {} {}, built with sdk {} (ABI {})", to_string(c.kind), c.name, c.version,
                           c.library_sdk_version, kAbiVersion);
  }
  return r;
}

CheckResult check_schema(const ComponentInfo& c) {
  CheckResult r{false, c.name, "schema", ""};
  std::set<std::string> seen;
  std::vector<std::string> required;  // mandatory(): no default, given with --params
  for (const auto& p : c.schema.params()) {
    if (!is_lower_snake(p.name)) {
      r.detail = fmt::format("parameter names must be lower_snake, got \"{}\"", p.name);
      return r;
    }
    if (!seen.insert(p.name).second) {
      r.detail = fmt::format("parameter {} is declared twice", p.name);
      return r;
    }
    if (p.doc.empty()) {
      r.detail = fmt::format("parameter {} must have a one-line doc", p.name);
      return r;
    }
    if (p.type == ParamType::choice && p.choices.empty()) {
      r.detail = fmt::format("parameter {} is a choice without choices", p.name);
      return r;
    }
    if (p.required) {
      required.push_back(p.name);
    } else if (!p.default_value.is_null()) {
      try {
        c.schema.check(p.name, p.default_value, c.name, "", "");
      } catch (const ParameterError& e) {
        r.detail = fmt::format("the default breaks its own rule: {}", e.what());
        return r;
      }
    }
  }
  if (required.empty()) {
    try {
      c.schema.resolve(nullptr, c.name, "", "");
    } catch (const ParameterError& e) {
      r.detail = fmt::format("the defaults alone do not resolve: {}", e.what());
      return r;
    }
  }
  r.passed = true;
  r.detail = fmt::format("{} parameter{}, defaults valid", seen.size(), seen.size() == 1 ? "" : "s");
  if (!required.empty()) r.detail += fmt::format(", {} mandatory", fmt::join(required, ", "));
  return r;
}

}  // namespace

std::vector<CheckResult> check_components(const Registry& registry, const CheckOptions& options) {
  std::vector<CheckResult> out;
  const auto comps = registry.components();
  if (comps.empty()) {
    out.push_back({false, "library", "components", "the library provides no components"});
    return out;
  }
  bool matched = false;
  for (const ComponentInfo* c : comps) {
    if (!options.component.empty() && c->name != options.component) continue;
    matched = true;
    out.push_back(check_descriptor(*c));
    CheckResult schema = check_schema(*c);
    const bool schema_ok = schema.passed;
    out.push_back(std::move(schema));
    // Without resolvable parameters nothing can be instantiated.
    nlohmann::json params;
    {
      CheckResult resolved = guarded_check(c->name, "params", [&] {
        params = c->schema.resolve(options.params, c->name, "", options.params.is_null() ? "" : "--params");
        return CheckResult{true, c->name, "params", params.dump()};
      });
      if (!resolved.passed && options.params.is_null() && has_mandatory(c->schema)) {
        resolved.detail += "; give the mandatory parameters with --params";
      }
      if (!resolved.passed || !schema_ok) {
        if (!resolved.passed) out.push_back(std::move(resolved));
        continue;
      }
    }
    switch (c->kind) {
      case ComponentKind::problem:
        check_problem(registry, *c, params, out);
        break;
      case ComponentKind::noise:
        check_noise(registry, *c, params, out);
        break;
      case ComponentKind::optimizer:
        check_optimizer(registry, *c, params, options.budget, out);
        break;
    }
  }
  if (!matched) {
    std::vector<std::string> names;
    for (const auto* c : comps) names.push_back(c->name);
    out.push_back({false, options.component, "component",
                   fmt::format("the library has no component of that name (it has {})", fmt::join(names, ", "))});
  }
  return out;
}

std::string format_check(const CheckResult& r) {
  return fmt::format("{} {}: {}: {}", r.passed ? "PASS" : "FAIL", r.component, r.check, r.detail);
}

bool all_passed(const std::vector<CheckResult>& results) noexcept {
  return !results.empty() && std::all_of(results.begin(), results.end(), [](const auto& r) { return r.passed; });
}

namespace {

namespace fs = std::filesystem;

/// One check per component: no other library on the plugin path provides
/// its name (the runner would refuse to load both).
std::vector<CheckResult> check_names(const Registry& tested, const std::vector<std::string>& plugin_dirs,
                                     const std::string& only) {
  Registry path;
  std::string unloadable;
  try {
    path.load_search_path(std::vector<fs::path>(plugin_dirs.begin(), plugin_dirs.end()));
  } catch (const Error& e) {
    unloadable = e.what();
  }
  std::error_code ec;
  std::vector<CheckResult> out;
  for (const ComponentInfo* c : tested.components()) {
    if (!only.empty() && c->name != only) continue;
    CheckResult r{false, c->name, "name", ""};
    const ComponentInfo* other = path.find(c->name);
    if (!unloadable.empty()) {
      r.detail = "the plugin path does not load with this library's components: " + unloadable;
    } else if (other != nullptr && fs::weakly_canonical(other->library, ec) != fs::weakly_canonical(c->library, ec)) {
      r.detail = fmt::format(
          "'{}' is also provided by {} on the plugin path: the runner refuses both together; "
          "give the component another name",
          c->name, other->library.string());
    } else {
      r.passed = true;
      r.detail = "no other library on the plugin path provides it";
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

int check_plugin_command(const CheckPluginOptions& o, const std::vector<std::string>& plugin_dirs) {
  CheckOptions options;
  options.component = o.component;
  options.budget = o.budget;
  if (!o.params.empty()) {
    const std::string shown = o.params.size() > 60 ? o.params.substr(0, 57) + "..." : o.params;
    // As a matrix is read: malformed JSON says where, and a key given twice
    // is refused, not the last one kept.
    options.params = parse_json_text(o.params, "check-plugin: --params");
    if (!options.params.is_object()) {
      throw ConfigError(fmt::format("check-plugin: --params must be a JSON object, got {}", shown));
    }
  }
  // Only the library under test: the real loader, so a broken library fails
  // here exactly as in a run (PluginLoadError / AbiMismatchError, exit 2).
  Registry registry;
  registry.load_library(o.library);
  auto results = check_components(registry, options);
  for (auto& r : check_names(registry, plugin_dirs, o.component)) results.push_back(std::move(r));
  std::size_t failed = 0;
  for (const auto& r : results) {
    std::cout << format_check(r) << "\n";
    if (!r.passed) ++failed;
  }
  std::cout << fmt::format("{}: {} checks, {} passed, {} failed\n", o.library, results.size(), results.size() - failed,
                           failed);
  return all_passed(results) ? kExitOk : kExitRunsFailed;
}

}  // namespace noisebench::cli
