// End-to-end tests of the program as a whole: its help, `params`, the demo, a save that
// fails, and hostile inputs refused before any output.
#include "cli_support.h"
#include "test_support.h"

namespace {

using namespace sticky::testing;

// =======================================================================================
// help, params, demo

/// Parameter names listed as the first word of an indented line.
std::set<std::string> ListedNames(const std::string& text) {
  std::set<std::string> names;
  const std::regex re(R"(^\s+([a-z_]+)\s)");
  for (const auto& line : SplitLines(text)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) names.insert(m[1]);
  }
  return names;
}

TEST_F(Cli, LearnHelpListsTheParameterNames) {
  const RunResult r = Sticky({"learn", "--help"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const auto names = ListedNames(r.out);
  for (const char* n : {"variant", "gp", "gv", "gd", "mp", "ma", "mp_merge", "ma_merge", "am", "ag",
                        "dm", "dg", "dp", "voxel", "grid", "smoothing", "delay", "max_prototypes"})
    EXPECT_TRUE(names.count(n)) << n << " is not listed in\n" << r.out;
  for (const auto& p : sticky::learning::ParamTable())
    EXPECT_TRUE(names.count(p.name)) << p.name << " is not listed";
  for (const char* opt : {"--input", "--horizon", "--predictions", "--set", "--params", "--rate",
                          "--load-memory", "--save-memory", "--generate", "--generated"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

// the learner's and the controller's parameters, each with its own default
template <class Params>
void ExpectListedWithDefaults(const std::string& out, const std::set<std::string>& names,
                              const std::vector<sticky::core::ParamInfo>& table) {
  const Params defaults;
  for (const auto& p : table) {
    EXPECT_TRUE(names.count(p.name)) << p.name << " is not listed in\n" << out;
    for (const auto& line : SplitLines(out))
      if (std::regex_search(line, std::regex("^\\s+" + p.name + "\\s"))) {
        EXPECT_NE(line.find("default " + defaults.Get(p.name)), std::string::npos) << line;
        // a field with a unit shows it after its range and its default
        if (!p.unit.empty()) {
          EXPECT_NE(line.find(p.range + " " + p.unit + ", default " + defaults.Get(p.name) + " " +
                              p.unit),
                    std::string::npos)
              << line;
        }
      }
  }
}

TEST_F(Cli, ParamsListsEveryParameterWithItsDefault) {
  const RunResult r = Sticky({"params"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const auto names = ListedNames(r.out);
  ExpectListedWithDefaults<sticky::learning::LearnerParams>(r.out, names,
                                                            sticky::learning::ParamTable());
  ExpectListedWithDefaults<sticky::control::ControlParams>(r.out, names,
                                                           sticky::control::ControlParamTable());
  EXPECT_GE(names.size(), 25u + 30u);
}

TEST_F(Cli, TopLevelHelpListsTheSubcommands) {
  const RunResult r = Sticky({"--help"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  for (const char* sub : {"learn", "demo", "params", "play", "gui"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  // no subcommand runs gui: with no display, refused in one line (gui_test has the rest)
  const RunResult none = RunProgram(io_, {}, {"DISPLAY="});
  EXPECT_EQ(none.rc, 2) << "no subcommand, no display\n" << Describe(none);
}

TEST_F(Cli, DemoRunsBothVariants) {
  const RunResult r = Sticky({"demo", "--seconds", "30", "--generate", "10"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.out.find("paper"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("improved"), std::string::npos) << r.out;
  const RunResult bad = Sticky({"demo", "--seconds", "5"});
  EXPECT_EQ(bad.rc, 2) << Describe(bad);
}

// a failed write of one output (here the memory file) leaves none of the others behind
TEST_F(Cli, FailedSaveMemoryLeavesNoOutputsBehind) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 40));
  WriteFile(P("pred.csv"), "earlier run\n");
  const std::string mem = P("no/such/dir/mem.bin");
  const RunResult r =
      Sticky({"learn", "--input", P("loop.csv"), "--predictions", P("pred.csv"), "--generate", "1",
              "--generated", P("gen.csv"), "--save-memory", mem});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_TRUE(r.out.empty()) << Describe(r);
  EXPECT_NE(r.err.find(mem), std::string::npos) << Describe(r);
  EXPECT_EQ(ReadFile(P("pred.csv")), "earlier run\n");
  EXPECT_FALSE(fs::exists(P("gen.csv")));
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

// inputs a careless or hostile user gives: each refused in one line with exit code 2, before
// any output is made, and none read without end
TEST_F(Cli, HostileInputsAreRefusedInOneLineBeforeAnyOutput) {
  const std::string fifo = P("fifo.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  WriteFile(P("far.csv"), "t,x,y,z\n0,0,0.4,0.6\n1e9,0,0.4,0.6\n2e9,0,0.4,0.6\n");
  std::string key = "a";
  for (int i = 0; i < 31000; ++i) key += ".a";
  WriteFile(P("dotted.toml"), "seconds = 10\n" + key + " = 1\n");
  std::string deep = "<robot name=\"r\">\n";
  for (int i = 0; i < 37500; ++i) deep += "<a>";
  for (int i = 0; i < 37500; ++i) deep += "</a>";
  WriteFile(P("deep.urdf"), deep + "</robot>\n");
  const std::string humanoid = ReadFile(sticky::testing::HumanoidUrdf());
  std::string axis = humanoid;
  const size_t a = axis.find("<axis xyz=\"");
  axis.replace(a, axis.find('"', a + 11) - a, "<axis xyz=\"1e308 1e308 1e308");
  WriteFile(P("axis.urdf"), axis);
  std::string palm = humanoid;
  for (size_t at = palm.find("\"l_palm\""); at != std::string::npos; at = palm.find("\"l_palm\""))
    palm.replace(at, 8, "\"l_palmx\"");
  WriteFile(P("palm.urdf"), palm);
  const std::string out = P("out");
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> mention;
  } cases[] = {
      {{"learn", "--input", "/dev/zero"}, {"/dev/zero", "not a regular file"}},
      {{"learn", "--input", fifo}, {fifo, "not a regular file"}},
      {{"learn", "--input", P("far.csv"), "--params", "/dev/zero"}, {"/dev/zero", "params file"}},
      {{"learn", "--input", P("far.csv")}, {P("far.csv"), "over the cap of 10000000"}},
      {{"play", "--scenario", P("dotted.toml"), "--out", out},
       {P("dotted.toml") + ":2:", "dotted"}},
      {{"play", "--scenario", "circle", "--urdf", P("deep.urdf"), "--out", out},
       {P("deep.urdf") + ":2:", "nested more than 64 deep"}},
      {{"play", "--scenario", "circle", "--urdf", P("axis.urdf"), "--out", out},
       {P("axis.urdf") + ":", "1e308 is outside"}},
      {{"play", "--scenario", "circle", "--urdf", P("palm.urdf"), "--out", out},
       {P("palm.urdf") + ":", "no link 'l_palm'"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args[2] + (c.args.size() > 4 ? " " + c.args[4] : ""));
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = Sticky(c.args);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
    ExpectOneLineError(r, c.mention);
    EXPECT_FALSE(fs::exists(out)) << "the --out folder was made before the input was checked";
  }
}

// an input that is a folder says so
TEST_F(Cli, InputFolderIsNamedAsSuch) {
  const RunResult r = Sticky({"learn", "--input", dir_.string()});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << Describe(r);
}

}  // namespace
