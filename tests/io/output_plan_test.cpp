// The outputs' transaction in the small: the plan's checks, the removal of dead runs'
// temporaries, and the interrupt thread that removes a run's own (also run under TSan).
#include "sticky/io/outputs.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sticky/io/files.h"
#include "temp_dir.h"

namespace sticky::io {
namespace {

namespace fs = std::filesystem;

class OutputPlanTest : public sticky::testing::TempDirTest {
 protected:
  void Touch(const std::string& name) const { std::ofstream(P(name)) << "x"; }
};

std::string Refusal(const OutputPlan& plan) {
  try {
    plan.Check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(OutputPlanTest, ThePlanRefusesOutputsThatAreOneFile) {
  using Kind = OutputPlan::Kind;
  Touch("a.csv");
  fs::create_symlink(P("a.csv"), P("link.csv"));
  fs::create_directories(P("sub"));
  OutputPlan same;
  same.Add(P("a.csv"), "--one");
  same.Add(P("sub/../link.csv"), "--two");
  EXPECT_EQ(Refusal(same), "--one and --two name the same file " + P("a.csv"));
  OutputPlan inside;
  inside.Add(P("out"), "--out", Kind::kFolder);
  inside.Add(P("out/frames"), "--frames", Kind::kReplaced);
  inside.Add(P("out/frames/v.mp4"), "--video");
  EXPECT_EQ(Refusal(inside),
            "--video " + P("out/frames/v.mp4") + " is inside the folder --frames replaces");
  // files in a folder the run makes are fine; distinct files are fine
  OutputPlan ok;
  ok.Add(P("out"), "--out", Kind::kFolder);
  ok.Add(P("out/log.csv"), "--log");
  ok.Add(P("out/frames"), "--frames", Kind::kReplaced);
  ok.Add(P("b.csv"), "--other");
  EXPECT_EQ(Refusal(ok), "");
  EXPECT_FALSE(fs::exists(P("out"))) << "the check made the folder";
}

TEST_F(OutputPlanTest, ThePlanRefusesFoldersDevicesAndMissingFolders) {
  using Kind = OutputPlan::Kind;
  Touch("file");
  fs::create_directories(P("folder"));
  auto one = [](const std::string& path, Kind kind = Kind::kFile) {
    OutputPlan p;
    p.Add(path, "--x", kind);
    return Refusal(p);
  };
  EXPECT_EQ(one(P("folder")), "--x " + P("folder") + ": is a folder");
  EXPECT_EQ(one("/dev/null"), "--x /dev/null: is not a regular file");
  EXPECT_EQ(one(P("file"), Kind::kFolder), "--x " + P("file") + ": is a file, not a folder");
  EXPECT_EQ(one(P("none/x.csv")), "--x " + P("none/x.csv") + ": no such folder " + P("none"));
  EXPECT_EQ(one(P("file/x.csv")),
            "--x " + P("file/x.csv") + ": " + P("file") + " is a file, not a folder");
  EXPECT_EQ(one(""), "--x: the name is empty");
  EXPECT_NE(one(P(std::string(256, 'n'))).find("longer than 255 bytes"), std::string::npos);
  EXPECT_EQ(one(P("fine.csv")), "");
}

// a process id that is no live process: a child's, once it has been reaped
pid_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST_F(OutputPlanTest, ADeadRunsTemporariesGoAndALiveRunsStay) {
  const std::string dead = std::to_string(DeadPid());
  const std::string live = std::to_string(::getppid());
  Touch("m.bin.tmp-" + dead);
  Touch("m.bin.tmp." + dead);  // the older spelling
  Touch("m.bin.tmp-" + live);
  Touch("other.bin.tmp-" + dead);  // another output's: not this one's to remove
  fs::create_directories(P("frames.tmp-" + dead + "/sub"));
  Touch("frames.tmp-" + dead + "/sub/00001.png");
  EXPECT_EQ(RemoveStaleTemporaries(P("m.bin")), 2);
  EXPECT_EQ(RemoveStaleTemporaries(P("frames")), 1);
  EXPECT_TRUE(fs::exists(P("m.bin.tmp-" + live)));
  EXPECT_TRUE(fs::exists(P("other.bin.tmp-" + dead)));
  EXPECT_FALSE(fs::exists(P("frames.tmp-" + dead)));
  // a folder the run writes in is swept of every dead run's temporary
  OutputPlan plan;
  plan.Add(dir_.string(), "--out", OutputPlan::Kind::kFolder);
  plan.Check();
  EXPECT_FALSE(fs::exists(P("other.bin.tmp-" + dead)));
  EXPECT_TRUE(fs::exists(P("m.bin.tmp-" + live)));
}

TEST_F(OutputPlanTest, AnInterruptRemovesWhatThreadsRegisteredAndExitsWithItsCode) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(sig);
    const pid_t pid = fork();
    if (pid == 0) {
      HandleInterrupts("outputs_test");
      // two threads register and forget temporaries while the signal comes
      std::atomic<int> ready{0};
      auto churn = [&](int id) {
        std::string keep = P("keep");
        keep += std::to_string(id) + ".tmp-" + std::to_string(::getpid());
        fs::create_directories(keep + "/inside");
        std::ofstream(keep + "/inside/f") << "x";
        RegisterTemporary(keep);
        ready.fetch_add(1);
        std::vector<std::string> names;
        for (int k = 0; k < 8; ++k) {
          names.push_back(P("t"));
          names.back() += std::to_string(10 * id + k);
        }
        for (size_t k = 0;; ++k) {
          RegisterTemporary(names[k % names.size()]);
          ForgetTemporary(names[k % names.size()]);
        }
      };
      std::thread a(churn, 1), b(churn, 2);
      while (ready.load() < 2) std::this_thread::yield();
      ::kill(::getpid(), sig);
      a.join();  // never: the interrupt ends the process
      _exit(99);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    for (const int id : {1, 2})
      EXPECT_FALSE(fs::exists(P("keep" + std::to_string(id) + ".tmp-" + std::to_string(pid))));
  }
}

}  // namespace
}  // namespace sticky::io
