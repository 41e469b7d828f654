// End-to-end tests of `sticky-hands play`: each test runs the program on the shipped scenarios
// (or files it writes into a temporary folder of its own) for a few simulated seconds and
// checks the exit code, log.csv, summary.json and stdout, or the one-line error and that
// nothing was written.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "log_csv.h"
#include "run_program.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sticky::testing::Describe;
using sticky::testing::ReadFile;
using sticky::testing::RunResult;
using sticky::testing::WriteFile;

constexpr double kPi = 3.14159265358979323846;
const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

// ---------------------------------------------------------------------------------------
// the log

// the columns the program writes, in its order (the game's CsvHeader)
const std::vector<std::string> kColumns = {
    "t",         "hand_x",    "hand_y",       "hand_z",      "partner_x",
    "partner_y", "partner_z", "suggested_x",  "suggested_y", "suggested_z",
    "force_n",   "contact",   "partner_mode", "matched",     "knot_shift",
    "gaze",      "frozen",    "prototypes",   "mode",        "push_n"};
// columns that hold words, not numbers
const std::set<std::string> kWordColumns = {"partner_mode", "gaze", "mode"};

using sticky::testing::Log;
using sticky::testing::NumberOrNaN;
using sticky::testing::ParseLog;

/// Every row has every column, and every numeric cell is a finite number.
void ExpectWellFormed(const Log& log) {
  for (size_t i = 0; i < log.rows.size(); ++i) {
    ASSERT_EQ(log.rows[i].size(), log.header.size()) << "row " << i + 1;
    for (size_t c = 0; c < log.header.size(); ++c) {
      if (kWordColumns.count(log.header[c])) continue;
      const double v = NumberOrNaN(log.rows[i][c]);
      ASSERT_TRUE(std::isfinite(v))
          << "row " << i + 1 << " column " << log.header[c] << ": '" << log.rows[i][c] << "'";
    }
  }
}

// ---------------------------------------------------------------------------------------
// the summary

json ParseJson(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << text.substr(0, 2000);
    return json::object();
  }
}

/// summary.json has the keys the program documents, with their types.
void ExpectSummaryTypes(const json& j) {
  ASSERT_TRUE(j.is_object()) << j;
  for (const char* k : {"scenario", "seed", "seconds", "wall_seconds", "realtime_factor",
                        "contact_fraction", "force_mean_n", "force_rms_n", "force_max_n",
                        "knot_shifts", "freezes", "prototypes", "matched_fraction"})
    ASSERT_TRUE(j.contains(k)) << "no key " << k << " in " << j;
  EXPECT_TRUE(j["scenario"].is_string()) << j;
  EXPECT_TRUE(j["seed"].is_number_integer()) << j;
  for (const char* k : {"seconds", "wall_seconds", "realtime_factor", "contact_fraction",
                        "force_mean_n", "force_rms_n", "force_max_n", "matched_fraction"})
    EXPECT_TRUE(j[k].is_number() && std::isfinite(j[k].get<double>())) << k << ": " << j[k];
  for (const char* k : {"knot_shifts", "freezes", "prototypes"})
    EXPECT_TRUE(j[k].is_number_integer() && j[k].get<long>() >= 0) << k << ": " << j[k];
  for (const char* k : {"contact_fraction", "matched_fraction"})
    EXPECT_TRUE(j[k].get<double>() >= 0 && j[k].get<double>() <= 1) << k << ": " << j[k];
}

// ---------------------------------------------------------------------------------------
// the fixture: a fresh folder per test

class Play : public sticky::testing::ProgramTest {
 protected:
  Play() : ProgramTest("sticky_play_") {}

  /// sticky-hands play args --quiet
  RunResult Run(std::vector<std::string> args, const std::vector<std::string>& env = {}) const {
    args.insert(args.begin(), "play");
    args.push_back("--quiet");
    return sticky::testing::RunProgram(io_, args, env);
  }

  /// A run that must succeed: exit 0, stdout the JSON of out/summary.json; returns it.
  json RunOk(const std::vector<std::string>& args, const std::string& out) const {
    std::vector<std::string> all = args;
    all.insert(all.end(), {"--out", out});
    const RunResult r = Run(all);
    EXPECT_EQ(r.rc, 0) << Describe(r);
    if (r.rc != 0) return json::object();
    EXPECT_EQ(r.out, ReadFile(fs::path(out) / "summary.json")) << "stdout is not summary.json";
    return ParseJson(r.out);
  }

  /// The folder holds neither output nor a temporary file (it may be absent).
  void ExpectNothingWritten(const std::string& out) const {
    EXPECT_FALSE(fs::exists(fs::path(out) / "log.csv")) << out;
    EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json")) << out;
    for (const auto& d : {fs::path(out), dir_}) {
      if (!fs::is_directory(d)) continue;
      for (const auto& e : fs::directory_iterator(d))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
            << "left behind: " << e.path();
    }
  }
};

using sticky::testing::ExpectOneLineError;

/// The shipped file's text with line n (1-based) replaced by `line` ("" and erase: deleted).
std::string WithLine(const std::string& text, size_t n, const std::string& line,
                     bool erase = false) {
  std::stringstream ss(text);
  std::string out, l;
  for (size_t i = 1; std::getline(ss, l); ++i) {
    if (i == n) {
      if (!erase) out += line + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

/// The 1-based number of the first line of text that contains s (0: none).
size_t LineOf(const std::string& text, const std::string& s) {
  std::stringstream ss(text);
  std::string l;
  for (size_t i = 1; std::getline(ss, l); ++i)
    if (l.find(s) != std::string::npos) return i;
  return 0;
}

// =======================================================================================
// a game of the taught circle

TEST_F(Play, CircleWritesTheLogAndSummaryAndKeepsLightContact) {
  const std::string out = P("circle");
  // with the progress line on: it goes to stderr, stdout stays the summary alone
  const RunResult r = sticky::testing::RunProgram(
      io_, {"play", "--scenario", "circle", "--seconds", "20", "--out", out});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.err.find("circle"), std::string::npos) << Describe(r);

  // the log: the header, 200 rows at 10 Hz, every number finite
  const Log log = ParseLog(ReadFile(fs::path(out) / "log.csv"));
  ASSERT_EQ(log.header, kColumns);
  ASSERT_EQ(log.rows.size(), 200u);
  ExpectWellFormed(log);
  for (size_t i = 0; i < log.rows.size(); ++i)
    ASSERT_NEAR(log.At(i, "t"), 0.1 * static_cast<double>(i + 1), 1e-9) << "row " << i + 1;
  double contact = 0;
  for (size_t i = 0; i < log.rows.size(); ++i) {
    EXPECT_EQ(log.Word(i, "partner_mode"), "lead");
    EXPECT_EQ(log.At(i, "frozen"), 0) << "row " << i + 1;
    contact += log.At(i, "contact");
  }
  // the hand goes round the 20 cm wide circle after the first lap
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (size_t i = 60; i < log.rows.size(); ++i) {
    x0 = std::min(x0, log.At(i, "hand_x"));
    x1 = std::max(x1, log.At(i, "hand_x"));
    y0 = std::min(y0, log.At(i, "hand_y"));
    y1 = std::max(y1, log.At(i, "hand_y"));
  }
  EXPECT_GT(x1 - x0, 0.15);
  EXPECT_GT(y1 - y0, 0.15);

  // the summary: stdout is summary.json, the keys and types, totals that agree with the log
  const std::string text = ReadFile(fs::path(out) / "summary.json");
  EXPECT_EQ(r.out, text);
  const json j = ParseJson(text);
  ExpectSummaryTypes(j);
  EXPECT_EQ(j["scenario"], "circle");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 20.0);
  EXPECT_GT(j["wall_seconds"].get<double>(), 0.0);
  EXPECT_GT(j["realtime_factor"].get<double>(), 0.0);
  // each row is the contact fraction of a tenth of the steps
  EXPECT_NEAR(contact / 200.0, j["contact_fraction"].get<double>(), 1e-3);
  EXPECT_EQ(j["prototypes"].get<double>(), log.At(log.rows.size() - 1, "prototypes"));
  EXPECT_LE(j["force_mean_n"].get<double>(), j["force_rms_n"].get<double>());
  EXPECT_LE(j["force_rms_n"].get<double>(), j["force_max_n"].get<double>());

  // the paper's behaviour: the hands stay together with a light force, nothing freezes
  EXPECT_GE(j["contact_fraction"].get<double>(), 0.98);
  EXPECT_GE(j["force_mean_n"].get<double>(), 1.0);
  EXPECT_LE(j["force_mean_n"].get<double>(), 8.0);
  EXPECT_LT(j["force_max_n"].get<double>(), 20.0);
  EXPECT_EQ(j["freezes"], 0);
  EXPECT_GT(j["prototypes"].get<int>(), 0);
}

TEST_F(Play, HelpListsTheShippedScenariosAndControllerParameters) {
  const RunResult r = sticky::testing::RunProgram(io_, {"play", "--help"});
  EXPECT_EQ(r.rc, 0) << Describe(r);
  for (const char* s : {"circle", "figure-eight", "lead-then-follow", "let-go", "paper-session",
                        "recorded", "shove", "offset", "stiffness", "max_joint_speed"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << Describe(r);
}

// =======================================================================================
// determinism

TEST_F(Play, SameSeedGivesTheSameLogAndAnotherSeedAnother) {
  const std::vector<std::string> args = {"--scenario", "circle", "--seconds", "8"};
  json a = RunOk(args, P("a"));
  json b = RunOk(args, P("b"));
  auto seeded = args;
  seeded.insert(seeded.end(), {"--seed", "2"});
  const json c = RunOk(seeded, P("c"));
  const std::string log_a = ReadFile(P("a/log.csv"));
  ASSERT_FALSE(log_a.empty());
  EXPECT_TRUE(log_a == ReadFile(P("b/log.csv"))) << "the same run gave different logs";
  EXPECT_FALSE(log_a == ReadFile(P("c/log.csv"))) << "--seed 2 changed nothing";
  EXPECT_EQ(c["seed"], 2);
  // the summaries agree but for the wall clock
  for (json* j : {&a, &b}) {
    j->erase("wall_seconds");
    j->erase("realtime_factor");
  }
  EXPECT_EQ(a, b);
}

// =======================================================================================
// --set and the scenario's [set]

TEST_F(Play, SetReachesTheControllerAndTheLearner) {
  const std::vector<std::string> args = {"--scenario", "circle", "--seconds", "8"};
  RunOk(args, P("default"));
  const std::string base = ReadFile(P("default/log.csv"));
  ASSERT_FALSE(base.empty());
  // the controller
  auto offset = args;
  offset.insert(offset.end(), {"--set", "offset=0.03"});
  RunOk(offset, P("offset"));
  EXPECT_FALSE(ReadFile(P("offset/log.csv")) == base) << "--set offset=0.03 changed nothing";
  // the learner
  auto gp = args;
  gp.insert(gp.end(), {"--set", "gp=0.01"});
  RunOk(gp, P("gp"));
  EXPECT_FALSE(ReadFile(P("gp/log.csv")) == base) << "--set gp=0.01 changed nothing";
  auto bound = args;
  bound.insert(bound.end(), {"--set", "max_prototypes=5"});
  const json j = RunOk(bound, P("bound"));
  EXPECT_GT(j.value("prototypes", 0), 0);
  EXPECT_LE(j.value("prototypes", 99), 5);
}

TEST_F(Play, ScenarioSetTableActsLikeSetAndSetOverridesIt) {
  // the shipped circle with offset = 0.03 in its [set] table
  std::string text = ReadFile(kAssets + "/scenarios/circle.toml");
  const size_t seg = text.find("[[segment]]");
  ASSERT_NE(seg, std::string::npos);
  text.insert(seg, "[set]\noffset = 0.03\n\n");
  WriteFile(P("circle-offset.toml"), text);
  RunOk({"--scenario", P("circle-offset.toml"), "--seconds", "8"}, P("table"));
  RunOk({"--scenario", "circle", "--seconds", "8", "--set", "offset=0.03"}, P("set"));
  EXPECT_TRUE(ReadFile(P("table/log.csv")) == ReadFile(P("set/log.csv")));
  // --set comes last: back to the default offset
  RunOk({"--scenario", P("circle-offset.toml"), "--seconds", "8", "--set", "offset=0.05"},
        P("over"));
  RunOk({"--scenario", "circle", "--seconds", "8"}, P("default"));
  EXPECT_TRUE(ReadFile(P("over/log.csv")) == ReadFile(P("default/log.csv")));
}

struct BadSet {
  const char* name;
  const char* set;
  const char* named;  // what stderr must name
};

void PrintTo(const BadSet& b, std::ostream* os) {
  *os << "--set " << b.set;
}

class PlayBadSet : public Play, public ::testing::WithParamInterface<BadSet> {};

TEST_P(PlayBadSet, ExitsWithCodeTwoNamingTheParameterAndWritesNothing) {
  const BadSet& b = GetParam();
  // a fresh folder
  const RunResult r =
      Run({"--scenario", "circle", "--seconds", "4", "--out", P("fresh"), "--set", b.set});
  ExpectOneLineError(r, {b.named});
  ExpectNothingWritten(P("fresh"));
  // a folder with an earlier run's log: left as it was
  fs::create_directories(P("earlier"));
  const std::string earlier = "t,hand_x\n0.100,0.5\n";
  WriteFile(P("earlier/log.csv"), earlier);
  const RunResult again =
      Run({"--scenario", "circle", "--seconds", "4", "--out", P("earlier"), "--set", b.set});
  ExpectOneLineError(again, {b.named});
  EXPECT_EQ(ReadFile(P("earlier/log.csv")), earlier);
  EXPECT_FALSE(fs::exists(P("earlier/summary.json")));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlayBadSet,
    ::testing::Values(BadSet{"UnknownName", "no_such_param=1", "no_such_param"},
                      BadSet{"OutOfRange", "offset=5", "offset"},
                      BadSet{"LearnerOutOfRange", "gp=2", "gp"},
                      BadSet{"NotANumber", "stiffness=stiff", "stiffness"},
                      BadSet{"NoValue", "offset", "offset"}, BadSet{"NoName", "=0.03", "=0.03"}),
    [](const ::testing::TestParamInfo<BadSet>& i) { return std::string(i.param.name); });

// =======================================================================================
// scenario files

const char* const kSmallScenario =
    "name = \"small\"\n"  // 1
    "seconds = 10\n"      // 2
    "\n"                  // 3
    "[[segment]]\n"       // 4
    "at = 0\n"            // 5
    "mode = \"lead\"\n"   // 6
    "radius = 0.10\n";    // 7

TEST_F(Play, ScenarioWithAnUnknownKeyNamesTheFileAndLine) {
  WriteFile(P("unknown-key.toml"), WithLine(kSmallScenario, 7, "wobble = 0.10"));
  const RunResult r = Run({"--scenario", P("unknown-key.toml"), "--out", P("out")});
  ExpectOneLineError(r, {P("unknown-key.toml") + ":7:", "wobble"});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, ScenarioWithASyntaxErrorNamesTheFileAndLine) {
  WriteFile(P("syntax.toml"), WithLine(kSmallScenario, 5, "at = = 0"));
  const RunResult r = Run({"--scenario", P("syntax.toml"), "--out", P("out")});
  ExpectOneLineError(r, {P("syntax.toml") + ":5:"});
  ExpectNothingWritten(P("out"));
  // an unterminated string
  WriteFile(P("string.toml"), WithLine(kSmallScenario, 6, "mode = \"lead"));
  const RunResult s = Run({"--scenario", P("string.toml"), "--out", P("out")});
  ExpectOneLineError(s, {P("string.toml") + ":6:"});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, ScenarioSetWithABadValueNamesTheFileLineAndParameter) {
  WriteFile(P("set.toml"), WithLine(kSmallScenario, 3, "[set]\noffset = 7\n"));
  const RunResult r = Run({"--scenario", P("set.toml"), "--out", P("out")});
  ExpectOneLineError(r, {P("set.toml") + ":4:", "offset"});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, MissingScenarioIsNamed) {
  const RunResult r = Run({"--scenario", "no-such-scenario", "--out", P("out")});
  ExpectOneLineError(r, {"no-such-scenario", "circle"});  // and the known ones
  ExpectNothingWritten(P("out"));
  const RunResult f = Run({"--scenario", P("absent.toml"), "--out", P("out")});
  ExpectOneLineError(f, {P("absent.toml")});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, StickyAssetsChoosesTheScenarioFolder) {
  fs::create_directories(P("assets/scenarios"));
  fs::create_directories(P("assets/robots"));
  fs::copy_file(kAssets + "/robots/humanoid.urdf", P("assets/robots/humanoid.urdf"));
  WriteFile(P("assets/scenarios/mine.toml"),
            "name = \"mine\"\nseconds = 3\n[[segment]]\nat = 0\nmode = \"lead\"\n");
  const std::vector<std::string> env = {"STICKY_ASSETS=" + P("assets")};
  // the scenario's own length when --seconds is not given
  const RunResult r = Run({"--scenario", "mine", "--out", P("out")}, env);
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const json j = ParseJson(r.out);
  EXPECT_EQ(j.value("scenario", ""), "mine");
  EXPECT_DOUBLE_EQ(j.value("seconds", 0.0), 3.0);
  EXPECT_EQ(ParseLog(ReadFile(P("out/log.csv"))).rows.size(), 30u);
  // the shipped ones are not there
  const RunResult c = Run({"--scenario", "circle", "--out", P("out2")}, env);
  ExpectOneLineError(c, {"circle", "mine"});
}

// =======================================================================================
// the robot's URDF

TEST_F(Play, UrdfThatIsNotXmlIsNamed) {
  WriteFile(P("robot.urdf"), "this is not a robot {\n");
  const RunResult r = Run({"--scenario", "circle", "--urdf", P("robot.urdf"), "--out", P("out")});
  ExpectOneLineError(r, {P("robot.urdf")});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, UrdfWithABrokenJointNamesTheFileLineAndJoint) {
  const std::string urdf = ReadFile(kAssets + "/robots/humanoid.urdf");
  const size_t n = LineOf(urdf, "<joint name=\"neck_pan\"");
  ASSERT_GT(n, 0u);
  // an unknown joint type: the joint's line
  WriteFile(P("type.urdf"), WithLine(urdf, n, "  <joint name=\"neck_pan\" type=\"wobbly\">"));
  const RunResult r = Run({"--scenario", "circle", "--urdf", P("type.urdf"), "--out", P("out")});
  ExpectOneLineError(r, {P("type.urdf") + ":" + std::to_string(n) + ":", "neck_pan", "wobbly"});
  ExpectNothingWritten(P("out"));
  // no parent link: the program names the file and the joint, not a line
  ASSERT_NE(LineOf(urdf, "<parent link=\"torso\"/>"), 0u);
  WriteFile(P("parent.urdf"), WithLine(urdf, n + 1, "", true));
  const RunResult p = Run({"--scenario", "circle", "--urdf", P("parent.urdf"), "--out", P("out")});
  ExpectOneLineError(p, {P("parent.urdf"), "neck_pan"});
  ExpectNothingWritten(P("out"));
}

// =======================================================================================
// the shove: the safety limits freeze the robot

TEST_F(Play, ShoveFreezesTheRobotJustAfterItStarts) {
  const json j = RunOk({"--scenario", "shove", "--seconds", "21"}, P("out"));
  ExpectSummaryTypes(j);
  ASSERT_GE(j.value("freezes", 0), 1) << j;
  ASSERT_TRUE(j["freeze_events"].is_array() && !j["freeze_events"].empty()) << j;
  const json& first = j["freeze_events"][0];
  const double t = first.value("t", -1.0);
  EXPECT_GE(t, 20.0) << first;
  EXPECT_LE(t, 20.010) << first;
  const std::set<std::string> limits = {"joint_error", "hand_error", "joint_speed", "hand_speed"};
  EXPECT_EQ(limits.count(first.value("limit", "")), 1u) << first;

  const Log log = ParseLog(ReadFile(P("out/log.csv")));
  ASSERT_EQ(log.rows.size(), 210u);
  ExpectWellFormed(log);
  size_t frozen_after = 0;
  for (size_t i = 0; i < log.rows.size(); ++i) {
    const bool frozen = log.At(i, "frozen") == 1;
    EXPECT_EQ(frozen, log.Word(i, "mode") == "frozen") << "row " << i + 1;
    if (log.At(i, "t") <= 20.0 + 1e-9) {
      EXPECT_FALSE(frozen) << "frozen before the shove, row " << i + 1;
    } else if (frozen) {
      ++frozen_after;
    }
  }
  EXPECT_GE(frozen_after, 1u);
  // the first row after the shove's start already shows it
  EXPECT_EQ(log.At(200, "frozen"), 1);
}

// =======================================================================================
// the recorded partner

/// t,x,y,z of a 10 cm circle about (0.18, 0.28, 0.30), 6 s a lap, 12 s at 100 Hz.
std::string RecordedCircle() {
  std::string text = "t,x,y,z\n";
  for (int i = 0; i <= 1200; ++i) {
    const double t = i / 100.0, a = 2 * kPi * t / 6.0;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.2f,%.6f,%.6f,%.6f\n", t, 0.18 + 0.10 * std::cos(a),
                  0.28 + 0.10 * std::sin(a), 0.30);
    text += buf;
  }
  return text;
}

TEST_F(Play, RecordedScenarioNeedsARecording) {
  const RunResult r = Run({"--scenario", "recorded", "--seconds", "10", "--out", P("out")});
  ExpectOneLineError(r, {"recorded.toml", "recording", "--partner-csv"});
  ExpectNothingWritten(P("out"));
}

TEST_F(Play, RecordedScenarioFollowsTheRecording) {
  WriteFile(P("hand.csv"), RecordedCircle());
  const json j = RunOk(
      {"--scenario", "recorded", "--partner-csv", P("hand.csv"), "--seconds", "10"}, P("out"));
  ExpectSummaryTypes(j);
  EXPECT_GT(j.value("contact_fraction", 0.0), 0.9) << j;
  EXPECT_EQ(j.value("freezes", -1), 0) << j;
  const Log log = ParseLog(ReadFile(P("out/log.csv")));
  EXPECT_EQ(log.rows.size(), 100u);
  ExpectWellFormed(log);
}

TEST_F(Play, MalformedRecordingNamesTheFileAndLine) {
  WriteFile(P("hand.csv"), WithLine(RecordedCircle(), 5, "0.03,abc,0.28,0.30"));
  const RunResult r = Run({"--scenario", "recorded", "--partner-csv", P("hand.csv"), "--seconds",
                           "10", "--out", P("out")});
  ExpectOneLineError(r, {P("hand.csv") + ":5"});
  ExpectNothingWritten(P("out"));
  const RunResult m = Run({"--scenario", "recorded", "--partner-csv", P("absent.csv"), "--seconds",
                           "10", "--out", P("out")});
  ExpectOneLineError(m, {P("absent.csv")});
  ExpectNothingWritten(P("out"));
}

// =======================================================================================
// the learner's memory

TEST_F(Play, SavedMemoryCarriesIntoTheNextGame) {
  const std::vector<std::string> args = {"--scenario", "circle", "--seconds", "10"};
  auto save = args;
  save.insert(save.end(), {"--save-memory", P("mem.bin")});
  const json first = RunOk(save, P("first"));
  ASSERT_TRUE(fs::exists(P("mem.bin")));
  EXPECT_GT(fs::file_size(P("mem.bin")), 0u);
  auto load = args;
  load.insert(load.end(), {"--load-memory", P("mem.bin")});
  const json second = RunOk(load, P("second"));
  EXPECT_GE(second.value("prototypes", 0), first.value("prototypes", 1)) << first << second;
  // it knows the circle from the start
  EXPECT_GT(second.value("matched_fraction", 0.0), first.value("matched_fraction", 1.0))
      << first << second;
  // the memory's structure is fixed
  auto voxel = load;
  voxel.insert(voxel.end(), {"--set", "voxel=0.05", "--out", P("voxel")});
  ExpectOneLineError(Run(voxel), {P("mem.bin"), "voxel"});
  ExpectNothingWritten(P("voxel"));
}

TEST_F(Play, CorruptedMemoryIsRefusedAndNothingIsWritten) {
  RunOk({"--scenario", "circle", "--seconds", "4", "--save-memory", P("mem.bin")}, P("first"));
  std::string mem = ReadFile(P("mem.bin"));
  ASSERT_GT(mem.size(), 200u);
  // flipped bytes in the middle
  std::string flipped = mem;
  for (size_t i = 0; i < 8; ++i) flipped[mem.size() / 2 + i] ^= static_cast<char>(0xff);
  WriteFile(P("flipped.bin"), flipped);
  const RunResult r = Run({"--scenario", "circle", "--seconds", "4", "--load-memory",
                           P("flipped.bin"), "--out", P("out")});
  ExpectOneLineError(r, {P("flipped.bin")});
  // named once, not "file: file: ..."
  EXPECT_EQ(r.err.find(P("flipped.bin")), r.err.rfind(P("flipped.bin"))) << Describe(r);
  ExpectNothingWritten(P("out"));
  // cut short
  WriteFile(P("short.bin"), mem.substr(0, mem.size() / 3));
  const RunResult s = Run({"--scenario", "circle", "--seconds", "4", "--load-memory",
                           P("short.bin"), "--out", P("out")});
  ExpectOneLineError(s, {P("short.bin")});
  ExpectNothingWritten(P("out"));
}

// a day of play: a run that started would not end within the runner's 60 s
TEST_F(Play, SaveMemoryIntoAMissingFolderFailsBeforeTheRun) {
  const RunResult r = Run({"--scenario", "circle", "--seconds", "86400", "--save-memory",
                           P("no/such/mem.bin"), "--out", P("out")});
  ExpectOneLineError(r, {P("no/such/mem.bin")});
  EXPECT_FALSE(fs::exists(P("out"))) << "the output folder was created";
  // a folder where the file should go
  fs::create_directories(P("mem.bin"));
  const RunResult f = Run({"--scenario", "circle", "--seconds", "86400", "--save-memory",
                           P("mem.bin"), "--out", P("out")});
  ExpectOneLineError(f, {P("mem.bin")});
  EXPECT_FALSE(fs::exists(P("out"))) << "the output folder was created";
}

// =======================================================================================
// the output folder

TEST_F(Play, OutUnderARegularFileIsRefused) {
  WriteFile(P("file"), "a file, not a folder\n");
  const RunResult r = Run({"--scenario", "circle", "--seconds", "4", "--out", P("file/sub")});
  ExpectOneLineError(r, {P("file/sub"), P("file") + " is a file, not a folder"});
  EXPECT_EQ(ReadFile(P("file")), "a file, not a folder\n");
}

TEST_F(Play, OutputThatIsAFolderIsRefusedBeforeTheRun) {
  fs::create_directories(P("out/log.csv"));
  const RunResult r = Run({"--scenario", "circle", "--seconds", "86400", "--out", P("out")});
  ExpectOneLineError(r, {P("out/log.csv")});
  EXPECT_FALSE(fs::exists(P("out/summary.json")));
}

TEST_F(Play, EmptyOutIsRefused) {
  const RunResult r = Run({"--scenario", "circle", "--seconds", "1", "--out", ""});
  ExpectOneLineError(r, {"--out"});
}

TEST_F(Play, NonFiniteNumbersAreRefused) {
  // CLI11's Range lets NaN through (every comparison with it is false)
  for (const char* v : {"nan", "inf", "-inf", "1e999"}) {
    ExpectOneLineError(Run({"--scenario", "circle", "--seconds", v, "--out", P("out")}),
                       {"--seconds", v});
    EXPECT_FALSE(fs::exists(P("out"))) << v;
  }
}

}  // namespace
