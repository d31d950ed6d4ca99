/// @file plugin/entry.hpp
/// The entry symbol: the C descriptor of a library and NOISEBENCH_PLUGIN.
///
/// The macro writes the one exported entry symbol (through BOOST_DLL_ALIAS).
/// Nothing runs when the library is loaded: the author's block runs the first
/// time the loader calls the entry symbol, which builds the descriptor
/// (ports.hpp) from the PluginBuilder's entries. `create` and `destroy` of
/// each component are the C functions below; `create` reports a failure as an
/// ErrorCode and a message, never as an exception. Part of the plugin ABI
/// (version.hpp).
#pragma once

#include <noisebench/plugin/builder.hpp>
#include <noisebench/plugin/shims.hpp>
#include <noisebench/plugin/toolchain.hpp>
#include <noisebench/ports.hpp>
#include <noisebench/version.hpp>

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace noisebench::detail {

/// Copies msg into dst (at most size bytes, NUL-terminated).
inline void copy_message(char* dst, std::size_t size, const char* msg) noexcept {
  if (dst == nullptr || size == 0) return;
  std::strncpy(dst, msg, size - 1);
  dst[size - 1] = '\0';
}

inline void* create_component(void* context, const char* params_json, std::uint32_t* error_code, char* error,
                              std::size_t error_size) noexcept {
  try {
    auto* entry = static_cast<const ComponentEntry*>(context);
    return entry->make(nlohmann::json::parse(params_json));
  } catch (...) {
    if (error_code != nullptr) *error_code = static_cast<std::uint32_t>(current_error_code());
    copy_message(error, error_size, current_error_message().c_str());
  }
  return nullptr;
}

inline void destroy_component(void* context, void* port) noexcept {
  if (port == nullptr) return;
  switch (static_cast<const ComponentEntry*>(context)->kind) {
    case ComponentKind::problem:
      delete static_cast<ProblemShim*>(static_cast<ProblemPort*>(port));
      break;
    case ComponentKind::noise:
      delete static_cast<NoiseShim*>(static_cast<NoisePort*>(port));
      break;
    case ComponentKind::optimizer:
      delete static_cast<OptimizerShim*>(static_cast<OptimizerPort*>(port));
      break;
  }
}

/// Builds the descriptor once, the first time the entry symbol is called.
class DescriptorHolder {
 public:
  explicit DescriptorHolder(void (*define)(PluginBuilder&)) noexcept {
    descriptor_.abi_version = kAbiVersion;
    descriptor_.struct_size = sizeof(noisebench_descriptor);
    descriptor_.sdk_version = kSdkVersion;
    descriptor_.toolchain = NOISEBENCH_TOOLCHAIN;
    descriptor_.error = nullptr;
    descriptor_.component_count = 0;
    descriptor_.components = nullptr;
    try {
      define(builder_);
      for (ComponentEntry& e : builder_.entries_) {
        components_.push_back({static_cast<std::uint32_t>(e.kind), e.name.c_str(), e.version.c_str(),
                               e.description.c_str(), e.schema_json.c_str(), &e, &create_component,
                               &destroy_component});
      }
      descriptor_.component_count = static_cast<std::uint32_t>(components_.size());
      descriptor_.components = components_.data();
    } catch (const std::exception& e) {
      error_ = e.what();
      descriptor_.error = error_.c_str();
    } catch (...) {
      error_ = "unknown exception while describing the plugin";
      descriptor_.error = error_.c_str();
    }
  }
  const noisebench_descriptor* get() const noexcept { return &descriptor_; }

 private:
  PluginBuilder builder_;
  std::vector<noisebench_component> components_;
  std::string error_;
  noisebench_descriptor descriptor_{};
};

}  // namespace noisebench::detail

/// Defines the plugin's components and writes its single exported entry
/// symbol. Use once per library; the block that follows receives a
/// PluginBuilder named by the argument.
#define NOISEBENCH_PLUGIN(builder)                                                          \
  static void noisebench_define_plugin_(::noisebench::PluginBuilder& builder);              \
  static const noisebench_descriptor* noisebench_plugin_entry_impl_() {                     \
    static const ::noisebench::detail::DescriptorHolder holder(&noisebench_define_plugin_); \
    return holder.get();                                                                    \
  }                                                                                         \
  BOOST_DLL_ALIAS(noisebench_plugin_entry_impl_, noisebench_plugin_entry)                   \
  static void noisebench_define_plugin_(::noisebench::PluginBuilder& builder)
