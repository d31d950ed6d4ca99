// libFuzzer target: the results-store reader. The first byte picks the input:
//   0  runs.jsonl text, checked against a fixed layout (2 cells x 3 runs)
//   1  cells.json text, then its layout checks a few fixed lines
//   2  a trace CSV
//   3  manifest.json text, its fields read as merge reads them
// Any input must give records, bad lines or a ConfigError: never a crash.
#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

using nlohmann::json;
using namespace noisebench;

namespace {

StoreLayout fixed_layout() {
  StoreLayout l;
  l.cells = 2;
  l.runs = 3;
  l.seed = 7;
  l.labels = {{"sphere|none|RS", "sphere", "none", "RS"}, {"rastrigin|none|RS", "rastrigin", "none", "RS"}};
  return l;
}

void check_contents(const StoreContents& c, const StoreLayout& l) {
  // Invariants the reader promises: unique runs, within the layout, sorted,
  // never more than expected.
  std::set<std::pair<std::size_t, int>> seen;
  for (const auto& r : c.runs) {
    if (!seen.emplace(r.cell, r.run).second) std::abort();
    if (l.cells && r.cell >= *l.cells) std::abort();
    if (l.runs && r.run >= *l.runs) std::abort();
  }
  if (c.expected > 0 && c.runs.size() > c.expected) std::abort();
  if (c.run_lines.size() != c.runs.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0: {
        const StoreLayout l = fixed_layout();
        check_contents(ResultsStore::check_lines(text, l), l);
        break;
      }
      case 1: {
        const StoreLayout l =
            StoreLayout::from_documents(parse_json_text(text, "cells.json"), json{{"seed", 7}}, "cells.json");
        const std::string lines = R"({"cell":0,"run":0,"status":"ok","value":1,"problem":"sphere","seed":1})"
                                  "\n"
                                  R"({"cell":1,"run":2,"status":"failed","value":null})"
                                  "\n";
        check_contents(ResultsStore::check_lines(lines, l), l);
        break;
      }
      case 2:
        (void)ResultsStore::check_trace(text);
        break;
      default: {
        const json m = parse_json_text(text, "manifest.json");
        if (m.is_object()) {
          for (const char* key : {"host", "start_time", "shard"}) {
            if (m.contains(key) && m.at(key).is_string()) (void)m.at(key).get<std::string>();
          }
        }
        (void)show_value(m);
        break;
      }
    }
  } catch (const ConfigError&) {
  }
  return 0;
}
