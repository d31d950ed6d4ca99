// list, describe and validate: commands that read plugins and matrices
// without running anything.
#include "commands/info.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/suggest.hpp>

#include <fmt/format.h>

#include <iostream>
#include <optional>

namespace noisebench::cli {

namespace {

std::optional<ComponentKind> parse_kind(const std::string& s) {
  if (s.empty() || s == "all") return std::nullopt;
  if (s == "problem" || s == "problems") return ComponentKind::problem;
  if (s == "noise" || s == "noises") return ComponentKind::noise;
  if (s == "optimizer" || s == "optimizers") return ComponentKind::optimizer;
  throw ConfigError(fmt::format("list: kind must be one of problems, noise, optimizers, got \"{}\"{}", s,
                                did_you_mean(s, {"problems", "noise", "optimizers"})));
}

/// "default 0.5", "default none" (optional, absent unless given) or "mandatory".
std::string default_text(const Param& p) {
  if (p.required) return "mandatory";
  return "default " + (p.default_value.is_null() ? std::string("none") : p.default_value.dump());
}

std::string param_line(const Param& p) {
  return fmt::format("{} ({}, {}; must {}): {}", p.name, to_string(p.type), default_text(p), p.rule(), p.doc);
}

nlohmann::json component_json(const ComponentInfo& c) {
  return {{"name", c.name},
          {"kind", to_string(c.kind)},
          {"version", c.version},
          {"description", c.description},
          {"library", c.library.string()},
          {"sdk_version", c.library_sdk_version},
          {"params", c.schema.to_json()}};
}

}  // namespace

int list_command(const ListOptions& o, const Globals& g) {
  const auto k = parse_kind(o.kind);
  const auto reg = g.registry();
  const auto comps = reg->components(k);
  if (o.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto* c : comps) out.push_back(component_json(*c));
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::optional<ComponentKind> current;
  for (const auto* c : comps) {
    if (!current || *current != c->kind) {
      current = c->kind;
      std::cout << (c != comps.front() ? "\n" : "") << to_string(c->kind) << "s\n";
    }
    std::cout << fmt::format("  {:<16} {}\n", c->name, c->description);
    if (o.brief) continue;
    for (const auto& p : c->schema.params()) std::cout << "      " << param_line(p) << "\n";
  }
  if (comps.empty()) std::cout << "no components found (search path: add --plugin-dir or NOISEBENCH_PLUGIN_PATH)\n";
  return kExitOk;
}

int describe_command(const DescribeOptions& o, const Globals& g) {
  const auto reg = g.registry();
  const ComponentInfo* c = reg->find(o.name);
  if (c == nullptr) {
    std::vector<std::string> all;
    for (const auto* x : reg->components()) all.push_back(x->name);
    std::string hint = did_you_mean(o.name, all);
    if (hint.empty()) {
      hint = fmt::format(
          ": not among the {} loaded components (noisebench list); a plugin of your own needs "
          "--plugin-dir or NOISEBENCH_PLUGIN_PATH",
          all.size());
    }
    throw ConfigError(fmt::format("describe: unknown component '{}'{}", show_name(o.name), hint));
  }
  if (o.json) {
    std::cout << component_json(*c).dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} ({} {}, from {})\n  {}\n\nparameters:\n", c->name, to_string(c->kind), c->version,
                           c->library.filename().string(), c->description);
  if (c->schema.params().empty()) std::cout << "  (none)\n";
  for (const auto& p : c->schema.params()) {
    std::cout << fmt::format("  {:<22} {:<11} {}\n", p.name, to_string(p.type), default_text(p));
    std::cout << fmt::format("  {:<22} must {}\n", "", p.rule());
    std::cout << fmt::format("  {:<22} {}\n", "", p.doc);
  }
  return kExitOk;
}

int validate_command(const ValidateOptions& o, const Globals& g) {
  const auto reg = g.registry();
  const Matrix m = load_matrix(o.matrix, *reg, o.limits);
  std::cout << fmt::format("{}: ok: '{}', {} cells x {} runs = {} runs\n", o.matrix, m.name, m.cells.size(), m.runs,
                           m.run_count());
  for (const auto& c : m.cells) {
    std::cout << fmt::format("  cell {:>3}: {} | {} | {}  (budget {})\n", c.index, c.problem.label, c.noise.label,
                             c.optimizer.label, c.budget);
  }
  return kExitOk;
}

}  // namespace noisebench::cli
