// `sticky-hands sweep` end to end: a row is what `play` (or `learn`) gives for the same
// settings; a rerun skips what is recorded and cleans a dead run's folder; another plan in the
// folder is refused; a crashed run is recorded and the sweep goes on; shards write the same
// results as one process; an interrupt leaves no temporaries and no children; the charts.
#include <dirent.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_program.h"
#include "sticky/render/offscreen.h"

namespace {

namespace fs = std::filesystem;
using sticky::testing::Describe;
using sticky::testing::ExpectOneLineError;
using sticky::testing::ReadFile;
using sticky::testing::RunProgram;
using sticky::testing::RunResult;
using sticky::testing::Start;
using sticky::testing::Wait;
using sticky::testing::WriteFile;

using Rows = std::vector<std::vector<std::string>>;

// results.csv's rows (the header first); its fields hold no commas but the error's
Rows ReadCsv(const std::string& path) {
  Rows rows;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        f.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

// the rows with the timing columns emptied: all else is deterministic
Rows Untimed(Rows rows) {
  if (rows.empty()) return rows;
  for (size_t c = 0; c < rows[0].size(); ++c)
    if (rows[0][c] == "realtime_factor" || rows[0][c] == "wall_seconds" ||
        rows[0][c].rfind("us_per_sample", 0) == 0)
      for (auto& r : rows) r[c].assign(1, '*');
  return rows;
}

size_t Col(const Rows& rows, const std::string& name) {
  for (size_t c = 0; c < rows[0].size(); ++c)
    if (rows[0][c] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// the processes whose command line holds `part`
std::vector<pid_t> ProcessesWith(const std::string& part) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = ReadFile(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(part) != std::string::npos && cmd.find("sticky-hands") != std::string::npos)
      out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// waits (at most 15 s) until `count` processes hold `part` in their command line
std::vector<pid_t> AwaitProcesses(const std::string& part, size_t count) {
  std::vector<pid_t> found;
  for (int i = 0; i < 3000 && found.size() < count; ++i) {
    found = ProcessesWith(part);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return found;
}

std::vector<std::string> Temporaries(const std::string& runs) {
  std::vector<std::string> t;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs, ec))
    if (e.path().filename().string().find(".tmp-") != std::string::npos)
      t.push_back(e.path().filename().string());
  return t;
}

class Sweep : public sticky::testing::ProgramTest {
 protected:
  Sweep() : ProgramTest("sticky_sweep_") {}
  // four short circles: gp 0.05 and 0.2, seeds 1 and 2
  std::vector<std::string> Small(const std::string& out) {
    return {"sweep",   "--scenario", "circle", "--seconds", "6",      "--grid", "gp=0.05,0.2",
            "--seeds", "1-2",        "--out",  out,         "--jobs", "2"};
  }
};

TEST_F(Sweep, ARowIsWhatPlayGivesForTheSameSettings) {
  const RunResult r = RunProgram(io_, Small(P("s")));
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.out.find("4 runs (0 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("4/4 runs done, 0 failed"), std::string::npos) << r.err;
  const Rows rows = ReadCsv(P("s/results.csv"));
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> head = {"run", "seed", "gp", "contact_fraction", "force_mean_n"};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), rows[0].begin()));
  EXPECT_EQ(rows[0].back(), "error");
  // plan order: gp outermost, the seeds innermost
  EXPECT_EQ((std::vector<std::string>{rows[4][0], rows[4][1], rows[4][2]}),
            (std::vector<std::string>{"0003", "2", "0.2"}));
  // the same run by hand: every field but the timing, digit for digit
  const RunResult p = RunProgram(io_, {"play", "--scenario", "circle", "--seconds", "6", "--seed",
                                       "2", "--set", "gp=0.2", "--out", P("p"), "--quiet"});
  ASSERT_EQ(p.rc, 0) << Describe(p);
  const auto summary = nlohmann::json::parse(ReadFile(P("p/summary.json")));
  for (size_t c = 3; c + 2 < rows[0].size(); ++c) {
    const std::string& name = rows[0][c];
    if (name == "realtime_factor" || name == "wall_seconds") continue;
    ASSERT_TRUE(summary.contains(name)) << name;
    EXPECT_EQ(rows[4][c], summary[name].dump()) << name;
  }
  EXPECT_EQ(rows[4][Col(rows, "status")], "ok");
  // the force differs between the gp values (the grid reached the runs)
  EXPECT_NE(rows[1][Col(rows, "force_mean_n")], rows[3][Col(rows, "force_mean_n")]);
  // the plan and the summary
  const auto plan = nlohmann::json::parse(ReadFile(P("s/plan.json")));
  EXPECT_EQ(plan["runs"].size(), 4u);
  EXPECT_EQ(plan["runs"][3]["gp"], "0.2");
  const std::string md = ReadFile(P("s/summary.md"));
  EXPECT_NE(md.find("Ranked by the mean of `contact_fraction`"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2/2 |"), std::string::npos) << md;
}

TEST_F(Sweep, ARerunSkipsTheRecordedRunsAndCleansADeadRunsFolder) {
  ASSERT_EQ(RunProgram(io_, Small(P("s"))).rc, 0);
  const Rows first = ReadCsv(P("s/results.csv"));
  // run 0001 lost, a dead run's half-made folder of 0002 and a marker in the kept 0000
  fs::remove_all(P("s/runs/0001"));
  fs::create_directories(P("s/runs/0001.tmp-999999999"));
  WriteFile(P("s/runs/0001.tmp-999999999/log.csv"), "t,x\n1,");
  WriteFile(P("s/runs/0000/marker"), "kept");
  const RunResult r = RunProgram(io_, Small(P("s")));
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.err.find("4/4 runs done"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(P("s/runs/0000/marker")), "kept");
  EXPECT_TRUE(fs::exists(P("s/runs/0001/summary.json")));
  EXPECT_EQ(Temporaries(P("s/runs")), std::vector<std::string>{});
  EXPECT_EQ(Untimed(ReadCsv(P("s/results.csv"))), Untimed(first));
}

TEST_F(Sweep, AnotherPlanInTheSameFolderIsRefused) {
  ASSERT_EQ(RunProgram(io_, Small(P("s"))).rc, 0);
  const std::string plan = ReadFile(P("s/plan.json"));
  std::vector<std::string> other = Small(P("s"));
  other[6] = "gp=0.05,0.1";
  ExpectOneLineError(RunProgram(io_, other), {P("s"), "holds another sweep"});
  EXPECT_EQ(ReadFile(P("s/plan.json")), plan);
}

TEST_F(Sweep, ACrashedRunIsRecordedAndTheSweepGoesOn) {
  const std::vector<std::string> args = {
      "sweep", "--scenario", "paper-session", "--seconds", "100", "--seeds",
      "1-2",   "--out",      P("s"),          "--jobs",    "1"};
  const auto b = Start(io_, args);
  const std::vector<pid_t> child = AwaitProcesses(P("s/runs/0000.tmp-"), 1);
  ASSERT_EQ(child.size(), 1u) << "run 0000 never started";
  ::kill(child[0], SIGKILL);
  ASSERT_EQ(Wait(b.pid), 0) << ReadFile(b.err);
  Rows rows = ReadCsv(P("s/results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][Col(rows, "status")], "failed");
  EXPECT_EQ(rows[1][Col(rows, "error")], "killed by signal 9 (Killed)");
  EXPECT_EQ(rows[1][Col(rows, "contact_fraction")], "");
  EXPECT_EQ(rows[2][Col(rows, "status")], "ok");
  EXPECT_NE(ReadFile(P("s/summary.md")).find("| 0000 | killed by signal 9"), std::string::npos);
  // a failed run stays recorded; --retry-failed plays it again
  std::vector<std::string> again = args;
  again.push_back("--retry-failed");
  const RunResult r = RunProgram(io_, again);
  ASSERT_EQ(r.rc, 0) << Describe(r);
  rows = ReadCsv(P("s/results.csv"));
  EXPECT_EQ(rows[1][Col(rows, "status")], "ok");
  EXPECT_GT(std::stod(rows[1][Col(rows, "contact_fraction")]), 0.9);
}

TEST_F(Sweep, ShardsWriteWhatOneProcessWrites) {
  ASSERT_EQ(RunProgram(io_, Small(P("one"))).rc, 0);
  // one shard alone: half the runs, no results yet, and --collect says what is missing
  std::vector<std::string> s0 = Small(P("s"));
  s0.insert(s0.end(), {"--shard", "0/2"});
  const RunResult first = RunProgram(io_, s0);
  ASSERT_EQ(first.rc, 0) << Describe(first);
  EXPECT_NE(first.out.find("2 of 4 runs are still to play"), std::string::npos) << first.out;
  EXPECT_FALSE(fs::exists(P("s/results.csv")));
  EXPECT_TRUE(fs::exists(P("s/runs/0000")) && fs::exists(P("s/runs/0002")));
  EXPECT_FALSE(fs::exists(P("s/runs/0001")));
  ExpectOneLineError(RunProgram(io_, {"sweep", "--collect", P("s")}),
                     {"2 of 4 runs have no result yet"});
  // the other shard, the last to finish, writes the results
  std::vector<std::string> s1 = Small(P("s"));
  s1.insert(s1.end(), {"--shard", "1/2"});
  const RunResult second = RunProgram(io_, s1);
  ASSERT_EQ(second.rc, 0) << Describe(second);
  EXPECT_EQ(Untimed(ReadCsv(P("s/results.csv"))), Untimed(ReadCsv(P("one/results.csv"))));
  // two processes of one plan at once share its runs: each run played once
  std::vector<std::string> both = Small(P("both"));
  both[both.size() - 1] = "1";
  const auto a = Start(io_, both), b = Start(io_, both);
  EXPECT_EQ(Wait(a.pid), 0) << ReadFile(a.err);
  EXPECT_EQ(Wait(b.pid), 0) << ReadFile(b.err);
  EXPECT_EQ(Untimed(ReadCsv(P("both/results.csv"))), Untimed(ReadCsv(P("one/results.csv"))));
  // --collect writes the same again
  const RunResult c = RunProgram(io_, {"sweep", "--collect", P("s"), "--rank-by", "force_mean_n"});
  ASSERT_EQ(c.rc, 0) << Describe(c);
  EXPECT_EQ(Untimed(ReadCsv(P("s/results.csv"))), Untimed(ReadCsv(P("one/results.csv"))));
  EXPECT_NE(ReadFile(P("s/summary.md")).find("Ranked by the mean of `force_mean_n`"),
            std::string::npos);
}

TEST_F(Sweep, AnInterruptStopsTheRunsAndLeavesNoTemporaries) {
  const std::vector<std::string> args = {
      "sweep", "--scenario", "paper-session", "--seconds", "100", "--seeds",
      "1-3",   "--out",      P("s"),          "--jobs",    "2"};
  const auto b = Start(io_, args);
  ASSERT_EQ(AwaitProcesses(P("s/runs/"), 2).size(), 2u) << "the two runs never started";
  ::kill(b.pid, SIGINT);
  EXPECT_EQ(Wait(b.pid), 130);
  EXPECT_NE(ReadFile(b.err).find("stopped by SIGINT"), std::string::npos) << ReadFile(b.err);
  EXPECT_EQ(ProcessesWith(P("s/runs/")), std::vector<pid_t>{});
  EXPECT_EQ(Temporaries(P("s/runs")), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(P("s/results.csv")));
  const RunResult r = RunProgram(io_, args);
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_EQ(ReadCsv(P("s/results.csv")).size(), 4u);
}

TEST_F(Sweep, ALearnSweepHasTheLearnersColumns) {
  // a 10 cm circle of 6 s a lap, 60 s at 10 Hz
  std::ostringstream csv;
  csv << "t,x,y,z\n";
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i, a = 2 * M_PI * t / 6;
    csv << t << "," << 0.18 + 0.1 * std::cos(a) << "," << 0.28 + 0.1 * std::sin(a) << ",0.3\n";
  }
  WriteFile(P("circle.csv"), csv.str());
  const RunResult r =
      RunProgram(io_, {"sweep", "--learn", "--input", P("circle.csv"), "--grid", "gp=0.01,0.1",
                       "--generate", "6", "--out", P("s"), "--jobs", "2"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const Rows rows = ReadCsv(P("s/results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string> head = {"run",       "seed",       "gp",        "error_m_1",
                                         "error_m_5", "error_m_10", "prototypes"};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), rows[0].begin()));
  EXPECT_EQ(rows[2][1], "");
  const RunResult l = RunProgram(io_, {"learn", "--input", P("circle.csv"), "--set", "gp=0.1",
                                       "--generate", "6", "--generated", P("g.csv")});
  ASSERT_EQ(l.rc, 0) << Describe(l);
  const auto j = nlohmann::json::parse(l.out);
  EXPECT_EQ(rows[2][Col(rows, "error_m_10")], j["error_m"]["10"].dump());
  EXPECT_EQ(rows[2][Col(rows, "prototypes")], j["prototypes"].dump());
  EXPECT_EQ(rows[2][Col(rows, "generated_speed_ratio")], j["generated"]["speed_ratio"].dump());
  EXPECT_NE(ReadFile(P("s/summary.md")).find("Ranked by the mean of `error_m_1`"),
            std::string::npos);
}

TEST_F(Sweep, BadInputIsOneLineAndMakesNoFolder) {
  const std::string out = P("never");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"sweep", "--scenario", "circle", "--out", out, "--grid", "nosuch=1,2"}, "--grid nosuch=1"},
      {{"sweep", "--scenario", "circle", "--out", out, "--grid", "gp=0.1,abc"}, "--grid gp=abc"},
      {{"sweep", "--scenario", "circle", "--out", out, "--grid", "gp=0.1", "--set", "gp=0.2"},
       "the same parameter"},
      {{"sweep", "--scenario", "circle", "--out", out, "--seeds", "5-1"}, "--seeds 5-1"},
      {{"sweep", "--scenario", "circle", "--out", out, "--shard", "2/2"}, "--shard 2/2"},
      {{"sweep", "--scenario", "nosuch", "--out", out}, "unknown scenario 'nosuch'"},
      {{"sweep", "--scenario", "circle"}, "--out"},
      {{"sweep", "--scenario", "circle", "--out", out, "--wait"}, "go with --slurm"},
      {{"sweep", "--scenario", "circle", "--out", out, "--rank-by", "force"},
       "--rank-by force: not a metric"},
      {{"sweep", "--learn", "--input", P("none.csv"), "--out", out}, "none.csv"},
      {{"sweep", "--learn", "--input", P("none.csv"), "--out", out, "--seeds", "1"},
       "learn has no seed"},
      {{"sweep", "--collect", P("nowhere")}, "plan.json"},
  };
  for (const auto& [args, says] : cases) {
    SCOPED_TRACE(says);
    ExpectOneLineError(RunProgram(io_, args), {says});
  }
  EXPECT_FALSE(fs::exists(out));
}

// the charts, drawn by the renderer (label gl: they need an EGL context)
TEST_F(Sweep, EachMetricIsChartedAgainstEachGridParameter) {
  std::vector<std::string> args = Small(P("s"));
  args.insert(args.end(), {"--grid", "gs=0.1,0.3"});
  const RunResult r = RunProgram(io_, args);
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.out.find("8 runs (0 failed)"), std::string::npos) << r.out;
  // 12 metrics, against gp and against gs
  EXPECT_NE(r.out.find("24 charts"), std::string::npos) << r.out;
  const auto img = sticky::render::ReadPng(P("s/charts/force_mean_n-vs-gp.png"));
  ASSERT_EQ(img.width, 900);
  ASSERT_EQ(img.height, 560);
  // the two series' colours (gs 0.1 blue, gs 0.3 orange) are both drawn, on white
  int blue = 0, orange = 0, white = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.At(x, y);
      if (p[0] > 245 && p[1] > 245 && p[2] > 245) ++white;
      if (std::abs(p[0] - 31) < 12 && std::abs(p[1] - 99) < 12 && std::abs(p[2] - 181) < 12) ++blue;
      if (std::abs(p[0] - 217) < 12 && std::abs(p[1] - 94) < 12 && std::abs(p[2] - 3) < 12)
        ++orange;
    }
  EXPECT_GT(white, img.width * img.height / 2);
  EXPECT_GT(blue, 200);
  EXPECT_GT(orange, 200);
  EXPECT_NE(ReadFile(P("s/summary.md")).find("![charts/force_mean_n-vs-gp.png]"),
            std::string::npos);
}

}  // namespace
