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

}  // namespace noisebench
