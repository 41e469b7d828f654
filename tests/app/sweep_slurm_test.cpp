// `sweep --slurm` against a real Slurm: a one-node cluster this test starts on the machine
// (scripts/slurm_cluster.sh: munge, slurmctld and slurmd as root, all state in a scratch
// folder). The job array's results equal a local run's, apart from the timing columns. The
// test skips, saying why, only where the daemons cannot start (not root, Slurm not installed).
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "run_program.h"

namespace {

namespace fs = std::filesystem;
using sticky::testing::Describe;
using sticky::testing::ReadFile;
using sticky::testing::RunProgram;
using sticky::testing::RunResult;

const std::string kCluster = std::string(STICKY_SOURCE_DIR) + "/scripts/slurm_cluster.sh";

// results.csv with its timing columns blanked (it has no quoted fields when no run failed)
std::string Untimed(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> timed;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (timed.empty())
      for (const auto& c : f) timed.push_back(c == "realtime_factor" || c == "wall_seconds");
    for (size_t i = 0; i < f.size(); ++i) {
      if (i) out += ',';
      out += i < timed.size() && timed[i] ? std::string(1, '*') : f[i];
    }
    out += '\n';
  }
  return out;
}

class SweepSlurm : public sticky::testing::ProgramTest {
 protected:
  SweepSlurm() : ProgramTest("sticky_slurm_") {}
  void TearDown() override {
    if (started_) RunProgram(io_, {}, {}, {"/bin/bash", kCluster, "stop", P("cluster")});
    ProgramTest::TearDown();
  }
  bool started_ = false;
};

TEST_F(SweepSlurm, TheJobArraysResultsAreALocalRunsResults) {
  const RunResult up = RunProgram(io_, {}, {}, {"/bin/bash", kCluster, "start", P("cluster")});
  if (up.rc == 3) GTEST_SKIP() << "no Slurm cluster here: " << up.err;
  ASSERT_EQ(up.rc, 0) << Describe(up);
  started_ = true;
  const std::string conf = "SLURM_CONF=" + P("cluster/slurm.conf");
  const std::vector<std::string> plan = {"sweep",  "--scenario",  "circle",  "--seconds", "6",
                                         "--grid", "gp=0.05,0.2", "--seeds", "1-3"};
  std::vector<std::string> local = plan, slurm = plan;
  local.insert(local.end(), {"--out", P("local"), "--jobs", "2"});
  slurm.insert(slurm.end(), {"--out", P("slurm"), "--slurm", "--wait", "--slurm-tasks", "4",
                             "--partition", "sticky", "--time", "00:05:00"});
  const RunResult l = RunProgram(io_, local);
  ASSERT_EQ(l.rc, 0) << Describe(l);
  const RunResult s = RunProgram(io_, slurm, {conf});
  ASSERT_EQ(s.rc, 0) << Describe(s) << "\n--- collect.out:\n"
                     << ReadFile(P("slurm/slurm/collect.out"));
  EXPECT_NE(s.out.find("submitted job array"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("(4 tasks)"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("done: " + P("slurm") + "/results.csv"), std::string::npos) << s.out;
  // every task ran its shard (6 runs over 4 tasks: 2, 2, 1, 1)
  for (int t = 0; t < 4; ++t)
    EXPECT_TRUE(fs::exists(P("slurm/slurm/shard-" + std::to_string(t) + ".out"))) << t;
  EXPECT_NE(ReadFile(P("slurm/slurm/collect.out")).find("6 runs (0 failed)"), std::string::npos)
      << ReadFile(P("slurm/slurm/collect.out"));
  const std::string a = Untimed(ReadFile(P("slurm/results.csv")));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 7);
  EXPECT_EQ(a, Untimed(ReadFile(P("local/results.csv"))));
  EXPECT_TRUE(fs::exists(P("slurm/summary.md")));
}

}  // namespace
