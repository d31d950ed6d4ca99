/// @file loader.hpp
/// Finding, loading and instantiating plugin components (host side).
///
/// The Registry loads plugin libraries with Boost.DLL, checks each
/// descriptor (ABI version first, then struct size and toolchain) before
/// calling anything else in the library, and indexes the components by
/// name. Creating a component returns the author-facing interface (Problem,
/// NoiseModel, Optimizer) implemented by a host wrapper around the plugin's
/// port: it rethrows a port's failure as the error type the plugin threw
/// (ParameterError, ConfigError, EvaluationError; anything else as the type
/// the call implies), its message prefixed once with the component
/// ("optimizer 'nlopt': ..."), and keeps the library loaded for as long as
/// the object lives. The C descriptors and library handles stay inside the
/// registry: ComponentInfo is plain data.
///
/// Search path, in order: `--plugin-dir` directories, the directories of
/// NOISEBENCH_PLUGIN_PATH (colon-separated), then the bundled plugins'
/// `<libdir>/noisebench/plugins` found from the executable's folder
/// (`<exe>/../lib/noisebench/plugins` by default; build tree and install
/// prefix alike, whatever CMAKE_INSTALL_LIBDIR). Two components of the same name
/// are an error naming both files.
///
/// Example:
///   noisebench::Registry reg;
///   reg.load_search_path({});
///   auto sphere = reg.create_problem("sphere", {{"dimension", 10}});
#pragma once

#include <noisebench/noise.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/params.hpp>
#include <noisebench/ports.hpp>
#include <noisebench/problem.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench {

/// A component as the registry knows it (no instance).
struct ComponentInfo {
  ComponentKind kind = ComponentKind::problem;
  std::string name;
  std::string version;
  std::string description;
  Schema schema;
  std::filesystem::path library;    ///< file it came from
  std::string library_sdk_version;  ///< SDK the library was built with
};

/// The toolchain tag of the host build (compare NOISEBENCH_TOOLCHAIN in plugin.hpp).
const char* host_toolchain() noexcept;

/// The components of every loaded plugin library, by name.
class Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// Directories to search: `extra` first, then NOISEBENCH_PLUGIN_PATH, then
  /// the directory next to the running executable (../lib/noisebench/plugins).
  static std::vector<std::filesystem::path> search_path(const std::vector<std::filesystem::path>& extra);

  /// Loads every plugin library (*.so) of every directory of search_path(extra).
  /// A directory that does not exist is skipped; a library that fails to load
  /// is an error (PluginLoadError / AbiMismatchError naming the file).
  void load_search_path(const std::vector<std::filesystem::path>& extra);

  /// Loads every *.so in one directory (sorted by name). A library without
  /// the entry symbol is not a plugin (a helper library a plugin links to,
  /// built next to it) and is passed over.
  void load_directory(const std::filesystem::path& dir);

  /// Loads one library, resolving all its symbols at once (so that a plugin
  /// built against another SDK or C++ ABI is refused here, not when a symbol
  /// is first used). Throws PluginLoadError (no such file, not loadable, not
  /// a plugin, descriptor error, duplicate name) or AbiMismatchError. With
  /// `skip_non_plugin`, a library that loads but has no entry symbol is
  /// passed over instead.
  void load_library(const std::filesystem::path& file, bool skip_non_plugin = false);

  /// The component of that name, or null.
  const ComponentInfo* find(std::string_view name) const noexcept;

  /// The component of that name and kind; throws ConfigError with "did you
  /// mean" naming the closest component of that kind.
  const ComponentInfo& get(std::string_view name, ComponentKind kind) const;

  /// Every component (of one kind, if given), sorted by kind then name.
  std::vector<const ComponentInfo*> components(std::optional<ComponentKind> kind = std::nullopt) const;

  /// Names of every component of a kind.
  std::vector<std::string> names(ComponentKind kind) const;

  /// The libraries loaded so far.
  std::vector<std::filesystem::path> libraries() const;

  /// Instantiates a component with parameters already resolved against its
  /// schema (Schema::resolve). Throws ConfigError with the plugin's message
  /// when its factory refuses the parameters.
  std::unique_ptr<Problem> create_problem(std::string_view name, const nlohmann::json& params) const;
  std::unique_ptr<NoiseModel> create_noise(std::string_view name, const nlohmann::json& params) const;
  std::unique_ptr<Optimizer> create_optimizer(std::string_view name, const nlohmann::json& params) const;

  /// Resolves `given` against the component's schema then instantiates it.
  std::unique_ptr<Problem> make_problem(std::string_view name, const nlohmann::json& given = nullptr) const;
  std::unique_ptr<NoiseModel> make_noise(std::string_view name, const nlohmann::json& given = nullptr) const;
  std::unique_ptr<Optimizer> make_optimizer(std::string_view name, const nlohmann::json& given = nullptr) const;

  /// The loaded library and the C component behind one ComponentInfo.
  /// Opaque: defined and used only inside the registry's implementation.
  class Binding;

 private:
  struct Entry {
    ComponentInfo info;
    std::shared_ptr<const Binding> binding;
  };
  const Entry& entry(std::string_view name, ComponentKind kind) const;
  std::map<std::string, Entry, std::less<>> components_;
  std::vector<std::filesystem::path> libraries_;
};

}  // namespace noisebench
