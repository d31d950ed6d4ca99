#include <noisebench/error.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/plugin.hpp>
#include <noisebench/suggest.hpp>
#include <noisebench/version.hpp>

#include "host_ports.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <fmt/format.h>

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench {

const char* host_toolchain() noexcept { return NOISEBENCH_TOOLCHAIN; }

/// A loaded library and its checked descriptor. Components keep it alive.
class LoadedLibrary {
 public:
  LoadedLibrary(boost::dll::shared_library lib, const noisebench_descriptor* d)
      : lib_(std::move(lib)), descriptor_(d) {}
  const noisebench_descriptor* descriptor() const noexcept { return descriptor_; }

 private:
  boost::dll::shared_library lib_;
  const noisebench_descriptor* descriptor_;
};

/// One component of a loaded library: what a host wrapper needs to create,
/// call and destroy its port. Keeps the library loaded.
class Registry::Binding {
 public:
  Binding(std::shared_ptr<const LoadedLibrary> library, const noisebench_component* component, ComponentKind kind,
          std::string name)
      : library_(std::move(library)), component_(component), kind_(kind), name_(std::move(name)) {}

  ComponentKind kind() const noexcept { return kind_; }
  const std::string& name() const noexcept { return name_; }

  /// "optimizer 'nlopt'": the one prefix of every message about this component.
  std::string subject() const { return fmt::format("{} '{}'", to_string(kind_), name_); }

  /// A new port for resolved parameters; throws the type the plugin's create reported.
  void* create(const json& params) const;
  void destroy(void* port) const noexcept { component_->destroy(component_->context, port); }

 private:
  std::shared_ptr<const LoadedLibrary> library_;
  const noisebench_component* component_;
  ComponentKind kind_;
  std::string name_;
};

namespace {

std::string rebuild_hint(const fs::path& file) {
  return fmt::format("rebuild {} against noisebench {} (ABI {}, toolchain {})", file.filename().string(), kSdkVersion,
                     kAbiVersion, NOISEBENCH_TOOLCHAIN);
}

/// Throws the error.hpp type `code` names, with `message`; `internal` (an
/// exception of another type, or a code this host does not know) becomes
/// `fallback`, the type the failing call implies.
[[noreturn]] void throw_as(ErrorCode code, ErrorCode fallback, const std::string& message) {
  switch (code == ErrorCode::parameter || code == ErrorCode::configuration || code == ErrorCode::evaluation
              ? code
              : fallback) {
    case ErrorCode::parameter:
      throw ParameterError(message);
    case ErrorCode::configuration:
      throw ConfigError(message);
    default:
      throw EvaluationError(message);
  }
}

using BindingPtr = std::shared_ptr<const Registry::Binding>;

/// A port call that failed while running: "<kind> '<name>': <call> failed: <message>".
[[noreturn]] void call_failed(const BindingPtr& b, const char* call, const PortStatus& st) {
  throw_as(st.code, ErrorCode::evaluation, fmt::format("{}: {} failed: {}", b->subject(), call, st.message));
}

/// A component that refused its setup (check, bind): "<kind> '<name>': <message>".
[[noreturn]] void refused(const BindingPtr& b, const PortStatus& st) {
  throw_as(st.code, ErrorCode::configuration, fmt::format("{}: {}", b->subject(), st.message));
}

// Host wrappers: the author-facing interfaces implemented over a plugin port.
// Each keeps the library loaded and rethrows a port failure as its own type.

class HostProblem final : public Problem {
 public:
  HostProblem(BindingPtr binding, ProblemPort* port) : binding_(std::move(binding)), port_(port) {}
  ~HostProblem() override { binding_->destroy(port_); }
  ProblemInfo info() const override {
    ProblemInfo out;
    if (auto st = port_->info(out); !st.ok()) call_failed(binding_, "info", st);
    return out;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) override {
    if (port_->evaluate(x, out, rng) != ErrorCode::none) [[unlikely]]
      evaluate_failed();
  }
  [[noreturn]] void evaluate_failed() const { call_failed(binding_, "evaluate", port_->failure()); }
  ProblemPort* port() const noexcept { return port_; }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    if (port_->evaluate_true(x, out) != ErrorCode::none) [[unlikely]]
      call_failed(binding_, "evaluate_true", port_->failure());
  }
  void record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) override {
    if (auto st = port_->record(x, rng, path); !st.ok()) call_failed(binding_, "record", st);
  }
  bool neighbourhood(NeighbourhoodGraph& out) const override {
    bool published = false;
    if (auto st = port_->neighbourhood(out, published); !st.ok()) call_failed(binding_, "neighbourhood", st);
    return published;
  }

 private:
  BindingPtr binding_;
  ProblemPort* port_;
};

class HostNoise final : public NoiseModel {
 public:
  HostNoise(BindingPtr binding, NoisePort* port) : binding_(std::move(binding)), port_(port) {}
  ~HostNoise() override { binding_->destroy(port_); }
  void bind(const ProblemInfo& problem) override {
    if (auto st = port_->bind(problem); !st.ok()) refused(binding_, st);
  }
  void apply(const CandidatesRef& x, ValuesRef values, Rng& rng) override {
    if (port_->apply(x, values, rng) != ErrorCode::none) [[unlikely]]
      apply_failed();
  }
  [[noreturn]] void apply_failed() const { call_failed(binding_, "apply", port_->failure()); }
  NoisePort* port() const noexcept { return port_; }

 private:
  BindingPtr binding_;
  NoisePort* port_;
};

class HostOptimizer final : public Optimizer {
 public:
  HostOptimizer(BindingPtr binding, OptimizerPort* port) : binding_(std::move(binding)), port_(port) {}
  ~HostOptimizer() override { binding_->destroy(port_); }
  void check(const ProblemInfo& problem) const override {
    if (auto st = port_->check(problem); !st.ok()) refused(binding_, st);
  }
  OptimizerResult run(Objective& objective, RunContext& context) override {
    OptimizerResult out;
    if (auto st = port_->run(objective, context, out); !st.ok()) call_failed(binding_, "run", st);
    return out;
  }

 private:
  BindingPtr binding_;
  OptimizerPort* port_;
};

}  // namespace

ProblemPort* detail::port_of(Problem& problem) noexcept {
  auto* host = dynamic_cast<HostProblem*>(&problem);
  return host != nullptr ? host->port() : nullptr;
}

NoisePort* detail::port_of(NoiseModel& model) noexcept {
  auto* host = dynamic_cast<HostNoise*>(&model);
  return host != nullptr ? host->port() : nullptr;
}

void detail::rethrow_evaluate_failure(Problem& problem) { dynamic_cast<HostProblem&>(problem).evaluate_failed(); }

void detail::rethrow_apply_failure(NoiseModel& model) { dynamic_cast<HostNoise&>(model).apply_failed(); }

void* Registry::Binding::create(const json& params) const {
  char error[2048] = {0};
  auto code = static_cast<std::uint32_t>(ErrorCode::none);
  void* port = component_->create(component_->context, params.dump().c_str(), &code, error, sizeof error);
  if (port != nullptr) return port;
  // The plugin's own message names its subject (the schema's shape,
  // "<component>: <field> must ..."): passed on as it is.
  throw_as(static_cast<ErrorCode>(code), ErrorCode::configuration,
           error[0] != '\0' ? std::string(error) : fmt::format("{}: create failed without a message", subject()));
}

Registry::Registry() = default;
Registry::~Registry() = default;

std::vector<fs::path> Registry::search_path(const std::vector<fs::path>& extra) {
  std::vector<fs::path> dirs = extra;
  if (const char* env = std::getenv("NOISEBENCH_PLUGIN_PATH"); env != nullptr) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(':', start), s.size());
      if (end > start) dirs.emplace_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  try {
    const fs::path exe = boost::dll::program_location().string();
    dirs.push_back((exe.parent_path() / NOISEBENCH_PLUGINS_FROM_BINDIR).lexically_normal());
  } catch (const std::exception&) {
    // No executable location (unusual platforms): rely on the explicit paths.
  }
  return dirs;
}

void Registry::load_search_path(const std::vector<fs::path>& extra) {
  std::vector<fs::path> seen;
  for (const auto& dir : search_path(extra)) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    const fs::path canonical = fs::weakly_canonical(dir, ec);
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) continue;
    seen.push_back(canonical);
    load_directory(canonical);
  }
}

void Registry::load_directory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw PluginLoadError(fmt::format("{}: not a directory", dir.string()));
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_library(f, true);
}

namespace {

boost::dll::shared_library open_library(const fs::path& path) {
  // Opened once by hand first, for dlerror()'s reason (Boost's message ends
  // with an unrelated errno); the handle Boost then takes shares the load.
  void* probe = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (probe == nullptr) {
    const char* why = ::dlerror();
    std::string reason = why != nullptr ? why : "unknown reason";
    if (reason.find("undefined symbol") != std::string::npos) {
      reason += "; it was built against another noisebench SDK or C++ standard library ABI: " + rebuild_hint(path);
    }
    throw PluginLoadError(fmt::format("{}: cannot load library: {}", path.string(), reason));
  }
  boost::dll::shared_library lib;
  try {
    lib.load(path.string(), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    ::dlclose(probe);
    throw PluginLoadError(fmt::format("{}: cannot load library: {}", path.string(), e.what()));
  }
  ::dlclose(probe);
  return lib;
}

/// NOISEBENCH_PLUGIN defines the entry symbol as a data object holding a
/// pointer to a function in the same library. Anything else (a missing
/// symbol, a plain function of that name, a pointer elsewhere) is refused
/// before it is called or dereferenced.
void check_entry_symbol(const boost::dll::shared_library& lib, const fs::path& path) {
  if (!lib.has(NOISEBENCH_ENTRY_SYMBOL)) {
    throw PluginLoadError(
        fmt::format("{}: not a noisebench plugin (no entry symbol '{}'; define one with "
                    "NOISEBENCH_PLUGIN)",
                    path.string(), NOISEBENCH_ENTRY_SYMBOL));
  }
  void* address = ::dlsym(lib.native(), NOISEBENCH_ENTRY_SYMBOL);
  Dl_info where{};
  void* entry_symbol = nullptr;
  if (address == nullptr || ::dladdr1(address, &where, &entry_symbol, RTLD_DL_SYMENT) == 0 || entry_symbol == nullptr) {
    throw PluginLoadError(fmt::format("{}: not a noisebench plugin (its entry symbol '{}' cannot be inspected)",
                                      path.string(), NOISEBENCH_ENTRY_SYMBOL));
  }
  const auto* symbol = static_cast<const ElfW(Sym)*>(entry_symbol);
  const unsigned type = ELF64_ST_TYPE(symbol->st_info);
  if (type == STT_FUNC || type == STT_GNU_IFUNC) {
    throw PluginLoadError(
        fmt::format("{}: not a noisebench plugin (its entry symbol '{}' is a function, not the "
                    "data alias NOISEBENCH_PLUGIN defines; define the plugin with "
                    "NOISEBENCH_PLUGIN)",
                    path.string(), NOISEBENCH_ENTRY_SYMBOL));
  }
  if (type != STT_OBJECT || symbol->st_size < sizeof(void*)) {
    throw PluginLoadError(
        fmt::format("{}: not a noisebench plugin (its entry symbol '{}' is not a pointer to the "
                    "entry function; define the plugin with NOISEBENCH_PLUGIN)",
                    path.string(), NOISEBENCH_ENTRY_SYMBOL));
  }
  void* target = nullptr;
  std::memcpy(&target, address, sizeof target);
  Dl_info in{};
  if (target == nullptr || ::dladdr(target, &in) == 0 || in.dli_fbase != where.dli_fbase) {
    throw PluginLoadError(
        fmt::format("{}: not a noisebench plugin (its entry symbol '{}' does not point into the "
                    "library; define the plugin with NOISEBENCH_PLUGIN)",
                    path.string(), NOISEBENCH_ENTRY_SYMBOL));
  }
}

/// Calls the entry symbol and checks the descriptor's ABI version (its first
/// member, read before anything else), size and toolchain.
const noisebench_descriptor* read_descriptor(const boost::dll::shared_library& lib, const fs::path& path) {
  auto entry = lib.get_alias<const noisebench_descriptor*()>(NOISEBENCH_ENTRY_SYMBOL);
  const noisebench_descriptor* d = entry();
  if (d == nullptr) throw PluginLoadError(fmt::format("{}: the entry symbol returned no descriptor", path.string()));
  // The ABI version is the first member: check it before reading anything else.
  if (d->abi_version != kAbiVersion) {
    throw AbiMismatchError(fmt::format("{}: plugin ABI version {} does not match the host's {}; {}", path.string(),
                                       d->abi_version, kAbiVersion, rebuild_hint(path)));
  }
  if (d->struct_size != sizeof(noisebench_descriptor)) {
    throw AbiMismatchError(fmt::format("{}: descriptor size {} does not match the host's {}; {}", path.string(),
                                       d->struct_size, sizeof(noisebench_descriptor), rebuild_hint(path)));
  }
  if (std::string_view(d->toolchain) != NOISEBENCH_TOOLCHAIN) {
    throw AbiMismatchError(fmt::format("{}: plugin toolchain '{}' does not match the host's '{}'; {}", path.string(),
                                       d->toolchain, NOISEBENCH_TOOLCHAIN, rebuild_hint(path)));
  }
  if (d->error != nullptr) {
    throw PluginLoadError(fmt::format("{}: the plugin could not describe itself: {}", path.string(), d->error));
  }

  return d;
}

/// One component of the descriptor, as plain data.
ComponentInfo describe_component(const noisebench_component& c, std::uint32_t i, const noisebench_descriptor& d,
                                 const fs::path& path) {
  ComponentInfo info;
  if (c.kind < 1 || c.kind > 3) {
    throw PluginLoadError(fmt::format("{}: component {} has unknown kind {}", path.string(), i, c.kind));
  }
  info.kind = static_cast<ComponentKind>(c.kind);
  info.name = c.name;
  info.version = c.version;
  info.description = c.description;
  try {
    info.schema = Schema::from_json(json::parse(c.schema_json));
  } catch (const std::exception& e) {
    throw PluginLoadError(
        fmt::format("{}: component '{}' has an invalid schema: {}", path.string(), info.name, e.what()));
  }
  info.library = path;
  info.library_sdk_version = d.sdk_version;
  return info;
}

}  // namespace

void Registry::load_library(const fs::path& file, bool skip_non_plugin) {
  std::error_code ec;
  const fs::path path = fs::weakly_canonical(file, ec);
  if (std::find(libraries_.begin(), libraries_.end(), path) != libraries_.end()) return;
  if (!fs::exists(path)) throw PluginLoadError(fmt::format("{}: no such plugin library", file.string()));
  boost::dll::shared_library lib = open_library(path);
  if (skip_non_plugin && !lib.has(NOISEBENCH_ENTRY_SYMBOL)) return;
  check_entry_symbol(lib, path);
  const noisebench_descriptor* d = read_descriptor(lib, path);

  auto handle = std::make_shared<const LoadedLibrary>(std::move(lib), d);
  std::vector<Entry> found;
  for (std::uint32_t i = 0; i < d->component_count; ++i) {
    const noisebench_component& c = d->components[i];
    ComponentInfo info = describe_component(c, i, *d, path);
    if (const auto* other = find(info.name); other != nullptr) {
      throw PluginLoadError(fmt::format("duplicate component name '{}': provided by {} and by {}", info.name,
                                        other->library.string(), path.string()));
    }
    for (const auto& f : found) {
      if (f.info.name == info.name) {
        throw PluginLoadError(
            fmt::format("duplicate component name '{}': provided twice by {}", info.name, path.string()));
      }
    }
    auto binding = std::make_shared<const Binding>(handle, &c, info.kind, info.name);
    found.push_back({std::move(info), std::move(binding)});
  }
  for (auto& f : found) {
    std::string name = f.info.name;
    components_.emplace(std::move(name), std::move(f));
  }
  libraries_.push_back(path);
}

const ComponentInfo* Registry::find(std::string_view name) const noexcept {
  auto it = components_.find(name);
  return it == components_.end() ? nullptr : &it->second.info;
}

const Registry::Entry& Registry::entry(std::string_view name, ComponentKind kind) const {
  auto it = components_.find(name);
  if (it != components_.end() && it->second.info.kind == kind) return it->second;
  if (it != components_.end()) {
    throw ConfigError(fmt::format("'{}' is {} {} component, expected a component of kind {}", name,
                                  it->second.info.kind == ComponentKind::optimizer ? "an" : "a",
                                  to_string(it->second.info.kind), to_string(kind)));
  }
  const std::vector<std::string> known = names(kind);
  std::string hint = did_you_mean(name, known);
  if (hint.empty()) {
    // Nothing close: most often a plugin of the user's own that was not
    // loaded, so say where components come from.
    const char* plural = kind == ComponentKind::problem ? "problems"
                         : kind == ComponentKind::noise ? "noise models"
                                                        : "optimizers";
    hint = fmt::format(
        ": not among the {} loaded {} (noisebench list); a plugin of your own needs --plugin-dir or "
        "NOISEBENCH_PLUGIN_PATH",
        known.size(), plural);
  }
  throw ConfigError(fmt::format("unknown {} '{}'{}", to_string(kind), show_name(name), hint));
}

const ComponentInfo& Registry::get(std::string_view name, ComponentKind kind) const { return entry(name, kind).info; }

std::vector<const ComponentInfo*> Registry::components(std::optional<ComponentKind> kind) const {
  std::vector<const ComponentInfo*> out;
  for (const auto& [name, e] : components_) {
    if (!kind || e.info.kind == *kind) out.push_back(&e.info);
  }
  std::stable_sort(out.begin(), out.end(), [](const ComponentInfo* a, const ComponentInfo* b) {
    return static_cast<int>(a->kind) < static_cast<int>(b->kind);
  });
  return out;
}

std::vector<std::string> Registry::names(ComponentKind kind) const {
  std::vector<std::string> out;
  for (const auto& [name, e] : components_) {
    if (e.info.kind == kind) out.push_back(name);
  }
  return out;
}

std::vector<fs::path> Registry::libraries() const { return libraries_; }

std::unique_ptr<Problem> Registry::create_problem(std::string_view name, const json& params) const {
  const auto& e = entry(name, ComponentKind::problem);
  return std::make_unique<HostProblem>(e.binding, static_cast<ProblemPort*>(e.binding->create(params)));
}

std::unique_ptr<NoiseModel> Registry::create_noise(std::string_view name, const json& params) const {
  const auto& e = entry(name, ComponentKind::noise);
  return std::make_unique<HostNoise>(e.binding, static_cast<NoisePort*>(e.binding->create(params)));
}

std::unique_ptr<Optimizer> Registry::create_optimizer(std::string_view name, const json& params) const {
  const auto& e = entry(name, ComponentKind::optimizer);
  return std::make_unique<HostOptimizer>(e.binding, static_cast<OptimizerPort*>(e.binding->create(params)));
}

std::unique_ptr<Problem> Registry::make_problem(std::string_view name, const json& given) const {
  const auto& info = get(name, ComponentKind::problem);
  return create_problem(name, info.schema.resolve(given, info.name, "", ""));
}

std::unique_ptr<NoiseModel> Registry::make_noise(std::string_view name, const json& given) const {
  const auto& info = get(name, ComponentKind::noise);
  return create_noise(name, info.schema.resolve(given, info.name, "", ""));
}

std::unique_ptr<Optimizer> Registry::make_optimizer(std::string_view name, const json& given) const {
  const auto& info = get(name, ComponentKind::optimizer);
  return create_optimizer(name, info.schema.resolve(given, info.name, "", ""));
}

}  // namespace noisebench
