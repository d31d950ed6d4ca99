#include <noisebench/ports.hpp>
#include <noisebench/types.hpp>

namespace noisebench {

std::string_view to_string(Sense sense) noexcept { return sense == Sense::minimize ? "minimize" : "maximize"; }

const char* to_string(ComponentKind kind) noexcept {
  switch (kind) {
    case ComponentKind::problem:
      return "problem";
    case ComponentKind::noise:
      return "noise";
    case ComponentKind::optimizer:
      return "optimizer";
  }
  return "unknown";
}

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::none:
      return "none";
    case ErrorCode::parameter:
      return "parameter";
    case ErrorCode::configuration:
      return "configuration";
    case ErrorCode::evaluation:
      return "evaluation";
    case ErrorCode::internal:
      return "internal";
  }
  return "unknown";
}

}  // namespace noisebench
