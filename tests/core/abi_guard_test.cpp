// Fails when a header that is part of the plugin ABI changes without a bump
// of kAbiVersion. The lock file records, for the current ABI version, a hash
// of those headers with comments and white space removed (so documentation
// edits do not count). The headers are those whose types or code cross the
// boundary: the component interfaces and the types they pass, the ports and
// the C descriptor, the plugin side (plugin.hpp and plugin/), and the error
// types the shims classify. After a real ABI change: bump kAbiVersion in
// core/include/noisebench/version.hpp and write the new hash this test prints
// into tests/core/abi.lock.
#include <noisebench/rng.hpp>
#include <noisebench/version.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <fmt/format.h>

namespace {

const char* const kAbiHeaders[] = {
    "aggregation.hpp",    "error.hpp",        "neighbourhood.hpp", "noise.hpp",
    "objective.hpp",      "optimizer.hpp",    "params.hpp",        "plugin.hpp",
    "plugin/builder.hpp", "plugin/entry.hpp", "plugin/shims.hpp",  "plugin/toolchain.hpp",
    "ports.hpp",          "problem.hpp",      "rng.hpp",           "types.hpp"};

/// The header without comments and white space.
std::string normalise(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (text.compare(i, 2, "/*") == 0) {
      const auto end = text.find("*/", i + 2);
      i = end == std::string::npos ? text.size() : end + 1;
      continue;
    }
    if (!std::isspace(static_cast<unsigned char>(text[i]))) out += text[i];
  }
  return out;
}

std::string abi_hash() {
  std::string all;
  for (const char* h : kAbiHeaders) {
    all += h;
    all += normalise(
        noisebench::test::read_file(std::string(NOISEBENCH_TEST_SOURCE_DIR) + "/core/include/noisebench/" + h));
  }
  return fmt::format("{:016x}", noisebench::hash_string(all));
}

}  // namespace

TEST(AbiGuard, HeadersMatchTheRecordedHashForThisAbiVersion) {
  const std::string lock = noisebench::test::read_file(NOISEBENCH_TEST_ABI_LOCK);
  const std::string expected = fmt::format("abi_version {}\nheaders {}\n", noisebench::kAbiVersion, abi_hash());
  EXPECT_EQ(lock, expected) << "The plugin ABI headers changed. If the change alters layout or behaviour across the "
                               "boundary, bump kAbiVersion in core/include/noisebench/version.hpp; then write the "
                               "expected text above into tests/core/abi.lock.";
}

TEST(AbiGuard, NormalisationIgnoresCommentsAndSpacing) {
  EXPECT_EQ(normalise("int  a; // x\n/* y */ int b;"), normalise("int a;\nint b; // other words"));
  EXPECT_NE(normalise("int a;"), normalise("long a;"));
}
