// A run's outputs as one transaction: checked distinct and writable before any work, renamed
// into place only once every write succeeded, and left as they were by a failed, interrupted
// or killed run, whose temporaries the next run writing there removes.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "run_program.h"

namespace {

namespace fs = std::filesystem;
using sticky::testing::Background;
using sticky::testing::Describe;
using sticky::testing::ExpectOneLineError;
using sticky::testing::ReadFile;
using sticky::testing::RunResult;
using sticky::testing::Start;
using sticky::testing::Wait;
using sticky::testing::WriteFile;

class Outputs : public sticky::testing::ProgramTest {
 protected:
  Outputs() : ProgramTest("sticky_outputs_") {}
  RunResult Run(const std::vector<std::string>& args) const {
    return sticky::testing::RunProgram(io_, args);
  }
  // names under dir_ (recursively) that hold ".tmp"
  std::vector<std::string> Temporaries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().filename().string().find(".tmp") != std::string::npos)
        out.push_back(e.path().string());
    return out;
  }
  // a trajectory for learn: a few laps of a circle at 10 Hz
  std::string Loop() const {
    std::string csv = "t,x,y,z\n";
    for (int k = 0; k < 600; ++k) {
      const double t = 0.1 * k;
      csv += std::to_string(t) + "," + std::to_string(0.1 * std::cos(t)) + "," +
             std::to_string(0.4 + 0.1 * std::sin(t)) + ",0.6\n";
    }
    const std::string p = P("loop.csv");
    WriteFile(p, csv);
    return p;
  }
};

TEST_F(Outputs, TwoOutputsOnOneFileAreRefusedBeforeAnyWork) {
  const std::string loop = Loop();
  WriteFile(P("x.csv"), "earlier\n");
  fs::create_symlink(P("x.csv"), P("alias.csv"));
  fs::create_directories(P("sub"));
  struct Case {
    std::vector<std::string> args;
    std::string mention;
  } cases[] = {
      {{"learn", "--input", loop, "--predictions", P("x.csv"), "--save-memory", P("x.csv")},
       "--predictions and --save-memory name the same file"},
      // the same file through a link, and through a folder's ".."
      {{"learn", "--input", loop, "--predictions", P("x.csv"), "--save-memory", P("alias.csv")},
       "name the same file"},
      {{"learn", "--input", loop, "--predictions", P("x.csv"), "--generate", "1", "--generated",
        P("sub/../x.csv")},
       "name the same file"},
      {{"play", "--scenario", "circle", "--seconds", "1", "--out", P("out"), "--save-memory",
        P("out/summary.json")},
       "--out's summary.json and --save-memory name the same file"},
      {{"play", "--scenario", "circle", "--seconds", "1", "--out", P("out"), "--frames", "2",
        "--video", P("out/frames/v.mp4")},
       "is inside the folder --frames replaces"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mention);
    const RunResult r = Run(c.args);
    ExpectOneLineError(r, {c.mention});
    EXPECT_EQ(ReadFile(P("x.csv")), "earlier\n");
    EXPECT_FALSE(fs::exists(P("out"))) << "the --out folder was made";
    EXPECT_EQ(Temporaries(), std::vector<std::string>{});
  }
}

TEST_F(Outputs, BadOutputPathsAreRefusedBeforeAnyWork) {
  const std::string loop = Loop();
  fs::create_directories(P("folder"));
  const std::string long_name(300, 'a');
  struct Case {
    std::vector<std::string> args;
    std::string mention;
  } cases[] = {
      {{"learn", "--input", loop, "--predictions", P("folder")}, "is a folder"},
      {{"learn", "--input", loop, "--save-memory", P(long_name + "/m.bin")},
       "longer than 255 bytes"},
      {{"learn", "--input", loop, "--save-memory", P("none/m.bin")}, "no such folder"},
      // a rename over a device would replace it
      {{"learn", "--input", loop, "--predictions", "/dev/null"}, "not a regular file"},
      {{"play", "--scenario", "circle", "--out", P(long_name)}, "longer than 255 bytes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mention);
    ExpectOneLineError(Run(c.args), {c.mention});
  }
  EXPECT_TRUE(fs::exists("/dev/null") && !fs::is_regular_file("/dev/null"));
  EXPECT_EQ(Temporaries(), std::vector<std::string>{});
}

// --seconds 0 once played the scenario's whole length
TEST_F(Outputs, ZeroSecondsIsRefusedNotTakenForTheScenarios) {
  const RunResult r = Run({"play", "--scenario", "circle", "--seconds", "0", "--out", P("out")});
  ExpectOneLineError(r, {"--seconds"});
  EXPECT_FALSE(fs::exists(P("out")));
}

// the log's disk full (a file size limit here): the memory saved by an earlier run stays
TEST_F(Outputs, AFailedWriteRenamesNoOutput) {
  WriteFile(P("mem.bin"), "earlier memory\n");
  const std::string cmd = "ulimit -f 24; trap '' XFSZ; exec '" +
                          sticky::testing::Program().string() +
                          "' play --scenario circle --seconds 20 --quiet --out '" + P("out") +
                          "' --save-memory '" + P("mem.bin") + "'";
  const RunResult r = sticky::testing::RunProgram(io_, {}, {}, {"/bin/sh", "-c", cmd});
  // (24 blocks of 512 bytes: the 10 KB memory fits, the 27 KB log does not)
  ExpectOneLineError(r, {P("out/log.csv"), "write failed (File too large)"});
  EXPECT_EQ(ReadFile(P("mem.bin")), "earlier memory\n");
  EXPECT_FALSE(fs::exists(P("out/summary.json")));
  EXPECT_EQ(Temporaries(), std::vector<std::string>{});
}

// waits (at most 60 s) until every path exists
bool AppearWithin60s(const std::vector<std::string>& paths) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    bool all = true;
    for (const auto& p : paths) all = all && fs::exists(p);
    if (all) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST_F(Outputs, AnInterruptRemovesTheRunsTemporariesAndEndsInOneLine) {
  WriteFile(P("mem.bin"), "earlier memory\n");
  fs::create_directories(P("out"));
  WriteFile(P("out/log.csv"), "earlier log\n");
  for (const auto& [sig, rc, name] :
       {std::tuple{SIGINT, 130, "SIGINT"}, std::tuple{SIGTERM, 143, "SIGTERM"},
        std::tuple{SIGHUP, 129, "SIGHUP"}}) {
    SCOPED_TRACE(name);
    const Background b =
        Start(io_, {"play", "--scenario", "circle", "--seconds", "3600", "--quiet", "--out",
                    P("out"), "--save-memory", P("mem.bin"), "--frames", "5", "--size", "64x48"});
    const std::string tmp = ".tmp-" + std::to_string(b.pid);
    // the run is under way once its temporaries are there
    ASSERT_TRUE(AppearWithin60s(
        {P("mem.bin") + tmp, P("out/log.csv") + tmp, P("out/frames") + tmp + "/00002.png"}));
    kill(b.pid, sig);
    EXPECT_EQ(Wait(b.pid), rc);
    EXPECT_EQ(ReadFile(b.err), std::string("sticky-hands: stopped by ") + name +
                                   "; earlier outputs are as they were\n");
    EXPECT_EQ(ReadFile(P("mem.bin")), "earlier memory\n");
    EXPECT_EQ(ReadFile(P("out/log.csv")), "earlier log\n");
    EXPECT_EQ(Temporaries(), std::vector<std::string>{});
  }
}

TEST_F(Outputs, AKilledRunsTemporariesAreRemovedByTheNextRunWritingThere) {
  const Background b =
      Start(io_, {"play", "--scenario", "circle", "--seconds", "3600", "--quiet", "--out", P("out"),
                  "--save-memory", P("mem.bin"), "--frames", "5", "--size", "64x48"});
  const std::string tmp = ".tmp-" + std::to_string(b.pid);
  ASSERT_TRUE(AppearWithin60s({P("mem.bin") + tmp, P("out/frames") + tmp + "/00002.png"}));
  kill(b.pid, SIGKILL);
  EXPECT_EQ(Wait(b.pid), 128 + SIGKILL);
  EXPECT_EQ(Temporaries().size(), 4u);  // memory, log, summary, frames
  // a temporary of a process still alive (this test's) is that process's own: kept
  const std::string live = P("out/log.csv.tmp-") + std::to_string(::getpid());
  WriteFile(live, "another run's\n");
  const RunResult r = Run({"play", "--scenario", "circle", "--seconds", "1", "--quiet", "--out",
                           P("out"), "--save-memory", P("mem.bin")});
  EXPECT_EQ(r.rc, 0) << Describe(r);
  EXPECT_EQ(Temporaries(), std::vector<std::string>{live});
  fs::remove(live);
}

}  // namespace
