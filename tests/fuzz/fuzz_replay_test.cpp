// Every seed and every input a fuzzer once found a defect with, run through its target in
// the normal build: a regression aborts the test (tests/fuzz/README.md says how to add one).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "targets.h"

namespace sticky::fuzz {
namespace {

namespace fs = std::filesystem;
const fs::path kFuzzDir = fs::path(STICKY_SOURCE_DIR) / "tests" / "fuzz";

int RunFolder(const Target& t, const fs::path& folder) {
  int n = 0;
  if (!fs::is_directory(folder)) return 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.is_regular_file() || e.path().filename() == ".gitkeep") continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(e.path().string());
    t.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    ++n;
  }
  return n;
}

TEST(FuzzReplay, EverySeedAndRegressionPassesItsTarget) {
  for (const Target& t : Targets()) {
    SCOPED_TRACE(t.name);
    const int seeds = RunFolder(t, kFuzzDir / "corpus" / t.name);
    const int regressions = RunFolder(t, kFuzzDir / "regressions" / t.name);
    std::printf("%s: %d seeds, %d regressions\n", t.name, seeds, regressions);
    EXPECT_GE(seeds, 3) << "a target's corpus needs seeds to start from";
  }
}

TEST(FuzzReplay, TheInputsOfIssue14PassTheirTargets) {
  // the crashes the issue reported, rebuilt here at their full size
  std::string key = "a";
  for (int i = 0; i < 31000; ++i) key += ".a";
  const std::string toml = "seconds = 10\n" + key + " = 1\n";
  std::string urdf = "<robot name=\"r\">";
  for (int i = 0; i < 37500; ++i) urdf += "<a>";
  for (int i = 0; i < 37500; ++i) urdf += "</a>";
  urdf += "</robot>";
  const std::string far = "t,x,y,z\n0,0,0.4,0.6\n1e9,0,0.4,0.6\n2e9,0,0.4,0.6\n";
  auto bytes = [](const std::string& s) { return reinterpret_cast<const uint8_t*>(s.data()); };
  Scenario(bytes(toml), toml.size());
  Params(bytes(toml), toml.size());
  Urdf(bytes(urdf), urdf.size());
  Csv(bytes(far), far.size());
  SUCCEED();
}

}  // namespace
}  // namespace sticky::fuzz
