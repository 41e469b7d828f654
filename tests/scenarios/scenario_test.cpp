// Scenario files: every file in assets/scenarios parses to what it says; malformed files fail
// with the file, the line and the problem; csv paths resolve against the file's folder; names
// resolve to files.
#include "sticky/scenarios/scenario.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "eigen_matchers.h"

namespace sticky::scenarios {
namespace {

using sticky::testing::IsNear;

namespace fs = std::filesystem;

const std::string kDir = std::string(STICKY_SOURCE_DIR) + "/assets/scenarios";

Scenario Asset(const std::string& name) {
  return LoadScenario(ResolveScenario(name, kDir));
}

TEST(ScenarioFiles, EveryFileParses) {
  const std::vector<std::string> names = ScenarioNames(kDir);
  const std::vector<std::string> expected = {
      "circle", "figure-eight", "lead-then-follow", "let-go", "paper-session", "recorded", "shove"};
  EXPECT_EQ(names, expected);
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const Scenario s = Asset(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.description.empty());
    EXPECT_EQ(s.source, kDir + "/" + name + ".toml");
    ASSERT_FALSE(s.segments.empty());
    EXPECT_EQ(s.segments.front().at, 0.0);
    EXPECT_GT(s.seconds, s.segments.back().at);
    EXPECT_TRUE(s.set.empty());
    EXPECT_EQ(s.NeedsCsv(), name == "recorded");
  }
}

TEST(ScenarioFiles, Circle) {
  const Scenario s = Asset("circle");
  EXPECT_EQ(s.seconds, 120);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.push, 4.0);
  EXPECT_EQ(s.recenter_gain, 0.5);
  EXPECT_THAT(s.stance.face, IsNear(Eigen::Vector3d(0.05, 0.55, 0.80), 1e-12));
  EXPECT_THAT(s.stance.shoulder, IsNear(Eigen::Vector3d(0.20, 0.42, 0.78), 1e-12));
  ASSERT_EQ(s.segments.size(), 1u);
  const Segment& seg = s.segments[0];
  EXPECT_EQ(seg.mode, PartnerMode::kLead);
  EXPECT_EQ(seg.path.kind, PathKind::kCircle);
  EXPECT_THAT(seg.path.center, IsNear(Eigen::Vector3d(0.18, 0.28, 0.30), 1e-12));
  EXPECT_EQ(seg.path.radius, 0.10);
  EXPECT_EQ(seg.path.period, 6.0);
  EXPECT_EQ(seg.path.speed, 1.0);
  EXPECT_EQ(seg.path.direction, 1);
  EXPECT_FALSE(seg.drift_to);
  EXPECT_EQ(s.PushOf(0), 4.0);
  EXPECT_NE(s.description.find("12 cm"), std::string::npos);
}

TEST(ScenarioFiles, PaperSessionDriftsFromWhereTheLastDriftEnded) {
  const Scenario s = Asset("paper-session");
  EXPECT_EQ(s.seconds, 300);
  ASSERT_EQ(s.segments.size(), 3u);
  for (const auto& seg : s.segments) {
    EXPECT_EQ(seg.mode, PartnerMode::kLead);
    EXPECT_EQ(seg.path.kind, PathKind::kCircle);
    EXPECT_EQ(seg.path.radius, 0.10);
    EXPECT_EQ(seg.path.period, 6.0);
  }
  EXPECT_EQ(s.segments[1].at, 60);
  EXPECT_EQ(s.segments[2].at, 180);
  // the second segment inherits the circle, the third starts where the second's drift ended
  EXPECT_THAT(s.segments[1].path.center, IsNear(Eigen::Vector3d(0.18, 0.28, 0.30), 1e-12));
  EXPECT_THAT(*s.segments[1].drift_to, IsNear(Eigen::Vector3d(0.22, 0.34, 0.30), 1e-12));
  EXPECT_EQ(s.segments[1].drift_seconds, 120);
  EXPECT_THAT(s.segments[2].path.center, IsNear(Eigen::Vector3d(0.22, 0.34, 0.30), 1e-12));
  EXPECT_THAT(*s.segments[2].drift_to, IsNear(Eigen::Vector3d(0.12, 0.30, 0.32), 1e-12));
  // the centre halfway through the first drift, and at the end
  EXPECT_THAT(s.segments[1].CenterAt(120), IsNear(Eigen::Vector3d(0.20, 0.31, 0.30), 1e-15));
  EXPECT_THAT(s.segments[1].CenterAt(0), IsNear(Eigen::Vector3d(0.18, 0.28, 0.30), 1e-12));
  EXPECT_THAT(s.segments[2].CenterAt(1000), IsNear(Eigen::Vector3d(0.12, 0.30, 0.32), 1e-12));
}

TEST(ScenarioFiles, LeadThenFollow) {
  const Scenario s = Asset("lead-then-follow");
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_EQ(s.segments[0].path.kind, PathKind::kTorsionLoop);
  EXPECT_EQ(s.segments[0].path.height, 0.04);
  EXPECT_EQ(s.segments[0].path.radius, 0.10);
  EXPECT_EQ(s.segments[1].mode, PartnerMode::kFollow);
  EXPECT_EQ(s.segments[1].at, 60);
  EXPECT_EQ(s.seconds, 120);
}

TEST(ScenarioFiles, ShoveAndLetGo) {
  const Scenario shove = Asset("shove");
  ASSERT_EQ(shove.segments.size(), 2u);
  EXPECT_EQ(shove.segments[1].mode, PartnerMode::kShove);
  EXPECT_EQ(shove.segments[1].at, 20);
  EXPECT_EQ(shove.segments[1].shove_distance, 0.50);
  EXPECT_EQ(shove.segments[1].blend, 0.0);  // sudden
  EXPECT_EQ(shove.seconds, 30);

  const Scenario let_go = Asset("let-go");
  ASSERT_EQ(let_go.segments.size(), 4u);
  const PartnerMode modes[] = {PartnerMode::kLead, PartnerMode::kAway, PartnerMode::kFollow,
                               PartnerMode::kLead};
  const double at[] = {0, 30, 35, 38}, blend[] = {1.0, 1.0, 1.5, 2.0};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(let_go.segments[i].mode, modes[i]) << i;
    EXPECT_EQ(let_go.segments[i].at, at[i]) << i;
    EXPECT_EQ(let_go.segments[i].blend, blend[i]) << i;
  }
  EXPECT_EQ(let_go.segments[1].away_distance, 0.25);
  // the last lead repeats the first one's circle
  EXPECT_EQ(let_go.segments[3].path.kind, PathKind::kCircle);
  EXPECT_THAT(let_go.segments[3].path.center, IsNear(Eigen::Vector3d(0.18, 0.28, 0.30), 1e-12));
  EXPECT_EQ(let_go.segments[3].path.radius, 0.10);
  EXPECT_EQ(let_go.SegmentAt(-1), 0);
  EXPECT_EQ(let_go.SegmentAt(29.999), 0);
  EXPECT_EQ(let_go.SegmentAt(30), 1);
  EXPECT_EQ(let_go.SegmentAt(37), 2);
  EXPECT_EQ(let_go.SegmentAt(1e6), 3);
  EXPECT_EQ(let_go.seconds, 70);
}

TEST(ScenarioFiles, RecordedNeedsACsv) {
  const Scenario s = Asset("recorded");
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].path.kind, PathKind::kCsv);
  EXPECT_EQ(s.segments[0].path.csv, "");
  EXPECT_TRUE(s.segments[0].path.recenter);
  EXPECT_THAT(s.segments[0].path.center, IsNear(Eigen::Vector3d(0.18, 0.28, 0.30), 1e-12));
  EXPECT_TRUE(s.NeedsCsv());
}

TEST(Scenario, Names) {
  EXPECT_EQ(ModeName(PartnerMode::kLead), "lead");
  EXPECT_EQ(ModeName(PartnerMode::kFollow), "follow");
  EXPECT_EQ(ModeName(PartnerMode::kAway), "away");
  EXPECT_EQ(ModeName(PartnerMode::kShove), "shove");
  EXPECT_EQ(PathKindName(PathKind::kFigureEight), "figure-eight");
  EXPECT_EQ(PathKindName(PathKind::kTorsionLoop), "torsion-loop");
}

TEST(Scenario, DefaultsAndNameFromTheFile) {
  const Scenario s = ParseScenario("[[segment]]\nat = 0\nmode = \"follow\"\n", "dir/quiet.toml");
  EXPECT_EQ(s.name, "quiet");
  EXPECT_EQ(s.source, "dir/quiet.toml");
  EXPECT_EQ(s.seconds, 120);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.push, 4.0);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].line, 1);
  EXPECT_EQ(s.segments[0].blend, 1.0);
  EXPECT_EQ(s.PushOf(0), 4.0);
  EXPECT_FALSE(s.NeedsCsv());
}

TEST(Scenario, FollowerOptionsEllipsesAndTilts) {
  const Scenario s = ParseScenario(
      "[partner]\ndelay = 0.25\ntremor = 0.002\nstance_stiffness = 40\n"
      "[[segment]]\nat = 0\nmode = \"lead\"\npath = \"ellipse\"\nradius = 0.12\n"
      "radius_y = 0.07\ntilt = -0.4\n"
      "[[segment]]\nat = 30\nmode = \"follow\"\n",
      "zoo.toml");
  EXPECT_EQ(s.delay, 0.25);
  EXPECT_EQ(s.tremor, 0.002);
  EXPECT_EQ(s.stance_stiffness, 40);
  const PathSpec& p = s.segments[0].path;
  EXPECT_EQ(p.kind, PathKind::kEllipse);
  EXPECT_EQ(p.radius, 0.12);
  EXPECT_EQ(p.radius_y, 0.07);
  EXPECT_EQ(p.tilt, -0.4);
  // not given: no delay, the session's own tremor, a flat loop
  const Scenario d = ParseScenario("[[segment]]\nat = 0\nmode = \"lead\"\n", "d.toml");
  EXPECT_EQ(d.delay, 0.0);
  EXPECT_LT(d.tremor, 0.0);
  EXPECT_EQ(d.segments[0].path.tilt, 0.0);
}

TEST(Scenario, SetKeepsFileOrderAsText) {
  const Scenario s = ParseScenario(
      "[set]\n"
      "zeta = 1\n"
      "alpha = true\n"
      "\n"
      "mid = 0.25\n"
      "variant = \"paper\"\n"
      "off = false\n"
      "big = 1e-3\n"
      "[[segment]]\nat = 0\nmode = \"follow\"\n",
      "s.toml");
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"zeta", "1"},        {"alpha", "1"}, {"mid", "0.25"},
      {"variant", "paper"}, {"off", "0"},   {"big", "0.001"}};
  EXPECT_EQ(s.set, expected);
  EXPECT_EQ(s.set_lines, (std::vector<int>{2, 3, 5, 6, 7, 8}));
}

TEST(Scenario, LeadPathCarriesOverAndCanChange) {
  const Scenario s = ParseScenario(
      "[[segment]]\nat = 0\nmode = \"lead\"\nradius = 0.05\nperiod = 4\n"
      "drift_to = [0.28, 0.28, 0.30]\ndrift_seconds = 20\n"
      // the drift is cut short at 10 s: halfway
      "[[segment]]\nat = 10\nmode = \"follow\"\npush = 2\n"
      "[[segment]]\nat = 12\nmode = \"lead\"\npath = \"torsion-loop\"\nspeed = 2\n"
      "[[segment]]\nat = 20\nmode = \"lead\"\ncenter = [0, 0.3, 0.3]\ndirection = -1\n",
      "s.toml");
  ASSERT_EQ(s.segments.size(), 4u);
  const PathSpec& a = s.segments[2].path;
  EXPECT_EQ(a.kind, PathKind::kTorsionLoop);
  EXPECT_EQ(a.radius, 0.05);
  EXPECT_EQ(a.period, 4);
  EXPECT_EQ(a.speed, 2);
  EXPECT_THAT(a.center, IsNear(Eigen::Vector3d(0.23, 0.28, 0.30), 1e-15));
  EXPECT_FALSE(s.segments[2].drift_to);  // a drift belongs to its segment
  const PathSpec& b = s.segments[3].path;
  EXPECT_EQ(b.kind, PathKind::kTorsionLoop);
  EXPECT_EQ(b.speed, 2);
  EXPECT_EQ(b.direction, -1);
  EXPECT_THAT(b.center, IsNear(Eigen::Vector3d(0, 0.3, 0.3), 1e-12));
  EXPECT_EQ(s.PushOf(1), 2.0);
  EXPECT_EQ(s.PushOf(2), 4.0);
}

TEST(Scenario, CsvPathsResolveAgainstTheFilesFolder) {
  auto csv = [](const std::string& field, const std::string& source) {
    return ParseScenario(
               "[[segment]]\nat = 0\nmode = \"lead\"\npath = \"csv\"\ncsv = \"" + field + "\"\n",
               source)
        .segments[0]
        .path.csv;
  };
  EXPECT_EQ(csv("rec/hand.csv", "/data/scn/s.toml"), "/data/scn/rec/hand.csv");
  EXPECT_EQ(csv("hand.csv", "scn/s.toml"), "scn/hand.csv");
  EXPECT_EQ(csv("hand.csv", "s.toml"), "hand.csv");
  EXPECT_EQ(csv("/abs/hand.csv", "/data/scn/s.toml"), "/abs/hand.csv");
  EXPECT_EQ(csv("", "/data/scn/s.toml"), "");
}

// a scenario text in a fresh temporary folder, removed at the end
class ScenarioFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_scenario_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    path_ = (dir_ / "bad.toml").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  // the message of the ScenarioError LoadScenario throws for content
  std::string Error(const std::string& content) {
    std::ofstream(path_) << content;
    try {
      LoadScenario(path_);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << content;
    return "";
  }
  fs::path dir_;
  std::string path_;
};

const std::string kLead = "[[segment]]\nat = 0\nmode = \"lead\"\n";  // lines 1-3

struct Bad {
  std::string content;
  int line;           // 0: no line in the message
  std::string words;  // the problem, as the message names it
};

TEST_F(ScenarioFile, MalformedFilesNameFileLineAndProblem) {
  const std::vector<Bad> cases = {
      // unknown keys, with the allowed ones listed
      {"colour = \"red\"\n" + kLead, 1, "unknown key 'colour' in the top level (allowed: name"},
      {"[partner]\npush = 3\nhieght = 1\n" + kLead, 3,
       "unknown key 'hieght' in [partner] (allowed: push, recenter_gain, stance_stiffness, delay, "
       "tremor, face, shoulder)"},
      {kLead + "radios = 0.1\n", 4, "unknown key 'radios' in [[segment]]"},
      {kLead + "radios = 0.1\n", 4, "radius"},
      // types and non-finite numbers
      {kLead + "radius = \"big\"\n", 4, "radius must be a number, not a string"},
      {kLead + "radius = nan\n", 4, "radius must be a finite number"},
      {kLead + "\nperiod = inf\n", 5, "period must be a finite number"},
      {"name = 3\n" + kLead, 1, "name must be a string"},
      {"seed = 1.5\n" + kLead, 1, "seed must be an integer"},
      {"seed = -2\n" + kLead, 1, "seed = -2 must not be negative"},
      {kLead + "recenter = 1\n", 4, "recenter is for path = \"csv\" only"},
      {kLead + "path = \"csv\"\nloop = 1\n", 5, "loop must be true or false"},
      {"[partner]\nface = [1, 2]\n" + kLead, 2, "face must be an array of 3 numbers"},
      {"partner = 3\n" + kLead, 1, "partner must be a table"},
      {"segment = 5\n", 1, "segment must be an array of tables"},
      {"[set]\nlist = [1, 2]\n" + kLead, 2, "set.list must be a number, a boolean or a string"},
      // ranges
      {kLead + "radius = 0.7\n", 4, "radius = 0.7 is out of range (0, 0.5]"},
      {kLead + "radius = 0\n", 4, "radius = 0 is out of range (0, 0.5]"},
      {kLead + "period = 0.1\n", 4, "period = 0.1 is out of range [0.5, 600]"},
      {kLead + "speed = 0\n", 4, "speed = 0 is out of range (0, 10]"},
      {kLead + "speed = 11\n", 4, "speed = 11 is out of range (0, 10]"},
      {kLead + "direction = 2\n", 4, "direction = 2 must be 1 or -1"},
      {kLead + "push = -1\n", 4, "push = -1 is out of range [0, 30]"},
      {"[partner]\npush = 31\n" + kLead, 2, "push = 31 is out of range [0, 30]"},
      {"[partner]\nrecenter_gain = 1.5\n" + kLead, 2, "recenter_gain = 1.5 is out of range [0, 1]"},
      {"[partner]\ndelay = 1.5\n" + kLead, 2, "delay = 1.5 is out of range [0, 1]"},
      {"[partner]\ntremor = -0.1\n" + kLead, 2, "tremor = -0.1 is out of range [0, 0.02]"},
      {kLead + "radius_y = 0.05\n", 4, "radius_y is for path = \"ellipse\" only, not circle"},
      {kLead + "path = \"ellipse\"\nradius_y = 0\n", 5, "radius_y = 0 is out of range (0, 0.5]"},
      {kLead + "tilt = 2\n", 4, "tilt = 2 is out of range [-1.2, 1.2]"},
      {kLead + "path = \"csv\"\ntilt = 0.3\n", 5, "tilt does nothing for a recording"},
      {kLead + "blend = 31\n", 4, "blend = 31 is out of range [0, 30]"},
      {kLead + "center = [0.1, 2.5, 0.3]\n", 4, "center y = 2.5 is out of range [-2, 2]"},
      {"[partner]\nshoulder = [0, 0, -3]\n" + kLead, 2, "shoulder z = -3 is out of range"},
      {"seconds = 0\n" + kLead, 1, "seconds = 0 is out of range (0, 86400]"},
      {"seconds = 9e4\n" + kLead, 1, "seconds = 90000 is out of range (0, 86400]"},
      {kLead + "[[segment]]\nat = 1\nmode = \"away\"\naway_distance = 1.5\n", 7,
       "away_distance = 1.5 is out of range [0, 1]"},
      {kLead + "[[segment]]\nat = 1\nmode = \"shove\"\nshove_distance = -0.1\n", 7,
       "shove_distance = -0.1 is out of range [0, 1]"},
      {kLead + "[[segment]]\nat = 1\nmode = \"shove\"\nshove_seconds = 0\n", 7,
       "shove_seconds = 0 is out of range (0, 30]"},
      {kLead + "drift_to = [0, 0, 0]\ndrift_seconds = 0\n", 5,
       "drift_seconds = 0 is out of range (0, 86400]"},
      // time order
      {"[[segment]]\nat = 1\nmode = \"lead\"\n", 2, "the first segment must start at 0, not 1"},
      {kLead + "[[segment]]\nat = 10\nmode = \"follow\"\n\n[[segment]]\nat = 5\nmode = \"lead\"\n",
       9, "segment 3 starts at 5 s, not after segment 2 (at 10 s)"},
      {kLead + "[[segment]]\nat = 0\nmode = \"follow\"\n", 5, "segment 2 starts at 0 s, not after"},
      {"[[segment]]\nmode = \"lead\"\n", 1, "segment 1 has no start time"},
      {"[[segment]]\nat = 0\n", 1, "segment 1 has no mode"},
      {"[[segment]]\nat = 0\nmode = \"dance\"\n", 3,
       "mode 'dance' is not one of lead, follow, away, shove"},
      {kLead + "path = \"square\"\n", 4,
       "path 'square' is not one of circle, ellipse, figure-eight, torsion-loop, csv"},
      // keys that do nothing for the mode or the path kind
      {kLead + "[[segment]]\nat = 5\nmode = \"follow\"\nradius = 0.1\n", 7,
       "radius is a path key: only lead segments have a path, and this one is follow"},
      {kLead + "[[segment]]\nat = 5\nmode = \"away\"\n\npath = \"circle\"\n", 8,
       "path is a path key: only lead segments have a path, and this one is away"},
      {kLead + "[[segment]]\nat = 5\nmode = \"follow\"\ndrift_to = [0, 0, 0]\n", 7,
       "drift_to is a path key"},
      {kLead + "height = 0.04\n", 4, "height is for path = \"torsion-loop\" only, not circle"},
      {kLead + "csv = \"a.csv\"\n", 4, "csv is for path = \"csv\" only, not circle"},
      {kLead + "path = \"csv\"\nperiod = 6\n", 5, "period does nothing for a recording"},
      {kLead + "away_distance = 0.2\n", 4, "away_distance is for away segments only, not lead"},
      {kLead + "[[segment]]\nat = 5\nmode = \"follow\"\nshove_distance = 0.2\n", 7,
       "shove_distance is for shove segments only, not follow"},
      {kLead + "[[segment]]\nat = 5\nmode = \"away\"\npush = 3\n", 7,
       "push does nothing in an away segment"},
      {kLead + "[[segment]]\nat = 5\nmode = \"shove\"\nblend = 0.5\n", 7,
       "blend is not allowed in a shove segment"},
      {kLead + "drift_to = [0.2, 0.3, 0.3]\n", 4, "drift_to needs drift_seconds"},
      {kLead + "drift_seconds = 10\n", 4, "drift_seconds needs drift_to"},
      // syntax and emptiness
      {"name = \"x\"\nseconds = = 3\n" + kLead, 2, ""},
      {"name = \"x\"\n", 0, "no [[segment]]: a scenario needs at least one"},
      {"segment = []\n", 1, "no [[segment]]"},
  };
  for (const auto& c : cases) {
    const std::string msg = Error(c.content);
    SCOPED_TRACE(c.content);
    const std::string where =
        c.line > 0 ? path_ + ":" + std::to_string(c.line) + ": " : path_ + ": ";
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(c.words), std::string::npos) << msg;
  }
}

TEST_F(ScenarioFile, MissingFileOrFolder) {
  const std::string missing = (dir_ / "nope.toml").string();
  try {
    LoadScenario(missing);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ": cannot open scenario file (No such file or directory)");
  }
  EXPECT_THROW(LoadScenario(dir_.string()), ScenarioError);
}

TEST_F(ScenarioFile, ResolveAndListNames) {
  std::ofstream(dir_ / "b.toml") << kLead;
  std::ofstream(dir_ / "a.toml") << kLead;
  std::ofstream(dir_ / "notes.txt") << "not a scenario";
  fs::create_directories(dir_ / "folder.toml");
  EXPECT_EQ(ScenarioNames(dir_.string()), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(ScenarioNames((dir_ / "absent").string()).empty());
  // a name, a path to an existing file, a path ending in .toml (checked when loaded)
  EXPECT_EQ(ResolveScenario("a", dir_.string()), (dir_ / "a.toml").string());
  EXPECT_EQ(ResolveScenario((dir_ / "notes.txt").string(), "/elsewhere"),
            (dir_ / "notes.txt").string());
  EXPECT_EQ(ResolveScenario("some/where.toml", dir_.string()), "some/where.toml");
  try {
    ResolveScenario("c", dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown scenario 'c'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a, b"), std::string::npos) << msg;
  }
  // the shipped folder
  EXPECT_EQ(ResolveScenario("circle", kDir), kDir + "/circle.toml");
}

}  // namespace
}  // namespace sticky::scenarios
