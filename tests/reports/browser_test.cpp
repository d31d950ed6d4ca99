// The report opens in headless Chromium without page errors.
#include "report_fixture.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace reports_test;

TEST(Browser, IndexRendersWithoutPageErrors) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium is not installed (Debian package chromium)";
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const fs::path profile = fs::temp_directory_path() / ("noisebench-chromium-" + std::to_string(::getpid()));
  const fs::path shot = profile.string() + "-shot.png";
  fs::remove_all(profile);
  const std::string cmd =
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --enable-logging=stderr --v=0 --user-data-dir='" +
      profile.string() + "' --screenshot='" + shot.string() + "' --window-size=1200,900 'file://" +
      fs::absolute(s.report / "index.html").string() + "'";
  std::string out;
  const int rc = run(cmd, out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("Uncaught"), std::string::npos) << out;
  EXPECT_EQ(out.find("ERR_FILE_NOT_FOUND"), std::string::npos) << out;
  const std::string bytes = read_file(shot);
  ASSERT_GT(bytes.size(), 1000u) << out;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  fs::remove_all(profile);
  fs::remove(shot);
}
