// libFuzzer target: a matrix file as noisebench reads it. Any input must end
// in a validated Matrix or a ConfigError, never in a crash, a sanitizer
// report or another exception type.
#include <noisebench/error.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/matrix.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

namespace {

const noisebench::Registry& registry() {
  static const std::unique_ptr<noisebench::Registry> reg = [] {
    auto r = std::make_unique<noisebench::Registry>();
    r->load_directory(NOISEBENCH_FUZZ_PLUGIN_DIR);
    return r;
  }();
  return *reg;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Small caps keep one input fast; the checks are the same as the defaults'.
  noisebench::MatrixLimits limits;
  limits.max_cells = 64;
  limits.max_runs = 4096;
  try {
    const auto doc = noisebench::parse_json_text(text, "fuzz.json");
    const auto m = noisebench::Matrix::from_json(doc, "fuzz.json", registry(), limits);
    if (m.cells.empty() || m.run_count() > limits.max_runs) std::abort();  // a validated matrix has cells, within caps
    for (const auto& c : m.cells) (void)m.seed_of(c, 0);
  } catch (const noisebench::ConfigError&) {
    // the expected answer to bad input
  }
  return 0;
}
