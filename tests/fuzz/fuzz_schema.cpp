// libFuzzer target: what the loader checks in a plugin descriptor's
// component schema (the JSON a plugin hands over), then parameters checked
// and resolved against an accepted schema. Input: schema JSON, a 0 byte,
// parameters JSON. Refusals are ConfigError (ParameterError) or the schema
// errors the loader turns into "invalid schema"; never a crash.
#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/params.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

using nlohmann::json;
using namespace noisebench;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const auto split = all.find('\0');
  const std::string schema_text = all.substr(0, split);
  const std::string params_text = split == std::string::npos ? "{}" : all.substr(split + 1);
  Schema schema;
  try {
    schema = Schema::from_json(parse_json_text(schema_text, "schema"));
  } catch (const std::exception&) {
    return 0;  // the loader refuses the library: "component 'x' has an invalid schema: ..."
  }
  try {
    const json params = parse_json_text(params_text, "params");
    if (params.is_object()) {
      for (auto it = params.begin(); it != params.end(); ++it)
        (void)schema.check(it.key(), it.value(), "fuzz", "/params", "f");
      (void)schema.resolve(params, "fuzz", "/params", "f");
    }
  } catch (const ConfigError&) {
  }
  return 0;
}
