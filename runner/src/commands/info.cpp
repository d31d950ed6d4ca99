// list, describe and validate: commands that read plugins and matrices
// without running anything.
#include "commands/commands.hpp"
#include "execution/run_support.hpp"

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

std::string param_line(const Param& p) {
  std::string def = p.default_value.is_null() ? "none" : p.default_value.dump();
  std::string rule = p.rule();
  return fmt::format("{} ({}, default {}; must {}): {}", p.name, to_string(p.type), def, rule, p.doc);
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

void add_list_command(CLI::App& app, Globals& g) {
  auto* cmd = app.add_subcommand("list", "list every component with its description and parameters");
  auto kind = std::make_shared<std::string>();
  auto brief = std::make_shared<bool>(false);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("kind", *kind, "problems, noise or optimizers (default: all)");
  cmd->add_flag("--brief", *brief, "one line per component, no parameters");
  cmd->add_flag("--json", *as_json, "machine-readable output");
  cmd->callback([&g, kind, brief, as_json] {
    const auto k = parse_kind(*kind);
    const auto reg = g.registry();
    const auto comps = reg->components(k);
    if (*as_json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto* c : comps) out.push_back(component_json(*c));
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::optional<ComponentKind> current;
    for (const auto* c : comps) {
      if (!current || *current != c->kind) {
        current = c->kind;
        std::cout << (c != comps.front() ? "\n" : "") << to_string(c->kind) << "s\n";
      }
      std::cout << fmt::format("  {:<16} {}\n", c->name, c->description);
      if (*brief) continue;
      for (const auto& p : c->schema.params()) std::cout << "      " << param_line(p) << "\n";
    }
    if (comps.empty()) std::cout << "no components found (search path: add --plugin-dir or NOISEBENCH_PLUGIN_PATH)\n";
  });
}

void add_describe_command(CLI::App& app, Globals& g) {
  auto* cmd = app.add_subcommand("describe", "show one component's parameters: type, default, range, doc");
  auto name = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("name", *name, "component name, e.g. pso or sphere")->required();
  cmd->add_flag("--json", *as_json, "machine-readable output");
  cmd->callback([&g, name, as_json] {
    const auto reg = g.registry();
    const ComponentInfo* c = reg->find(*name);
    if (c == nullptr) {
      std::vector<std::string> all;
      for (const auto* x : reg->components()) all.push_back(x->name);
      throw ConfigError(fmt::format("describe: unknown component '{}'{}", *name, did_you_mean(*name, all)));
    }
    if (*as_json) {
      std::cout << component_json(*c).dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{} ({} {}, from {})\n  {}\n\nparameters:\n", c->name, to_string(c->kind), c->version,
                             c->library.filename().string(), c->description);
    if (c->schema.params().empty()) std::cout << "  (none)\n";
    for (const auto& p : c->schema.params()) {
      std::cout << fmt::format("  {:<22} {:<11} default {}\n", p.name, to_string(p.type),
                               p.default_value.is_null() ? "none" : p.default_value.dump());
      std::cout << fmt::format("  {:<22} must {}\n", "", p.rule());
      std::cout << fmt::format("  {:<22} {}\n", "", p.doc);
    }
  });
}

void add_validate_command(CLI::App& app, Globals& g) {
  auto* cmd = app.add_subcommand("validate", "check a matrix without running it");
  auto file = std::make_shared<std::string>();
  auto limits = std::make_shared<MatrixLimits>();
  cmd->add_option("matrix", *file, "matrix file (JSON)")->required();
  add_limit_options(*cmd, *limits);
  cmd->callback([&g, file, limits] {
    const auto reg = g.registry();
    const Matrix m = Matrix::load(*file, *reg, *limits);
    std::cout << fmt::format("{}: ok: '{}', {} cells x {} runs = {} runs\n", *file, m.name, m.cells.size(), m.runs,
                             m.run_count());
    for (const auto& c : m.cells) {
      std::cout << fmt::format("  cell {:>3}: {} | {} | {}  (budget {})\n", c.index, c.problem.label, c.noise.label,
                               c.optimizer.label, c.budget);
    }
  });
}

}  // namespace noisebench::cli
