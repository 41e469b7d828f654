// The sweep's plan and reports without running anything: seeds and grids parsed, the runs'
// fixed order, the plan's file read back, results.csv's rows and quoting, summary.md's
// ranking, the charts' series and the Slurm scripts.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sticky/core/error.h"
#include "sticky/sweep/plan.h"
#include "sticky/sweep/report.h"
#include "sticky/sweep/slurm.h"

namespace sticky::sweep {
namespace {

TEST(SweepPlan, SeedsAreRangesAndListsInTheOrderGiven) {
  EXPECT_EQ(ParseSeeds("1-5"), (std::vector<int64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(ParseSeeds("1,3,7"), (std::vector<int64_t>{1, 3, 7}));
  EXPECT_EQ(ParseSeeds("9,1-3"), (std::vector<int64_t>{9, 1, 2, 3}));
  EXPECT_EQ(ParseSeeds("0"), (std::vector<int64_t>{0}));
  for (const char* bad : {"", "x", "1,", "3-1", "-1", "1-", "1,1", "1-3,2", "1.5", "0-100000"})
    EXPECT_THROW(ParseSeeds(bad), sticky::core::ArgumentError) << bad;
}

TEST(SweepPlan, AGridIsANameAndDistinctValues) {
  const Grid g = ParseGrid("gp=0.05,0.1,0.2");
  EXPECT_EQ(g.name, "gp");
  EXPECT_EQ(g.values, (std::vector<std::string>{"0.05", "0.1", "0.2"}));
  for (const char* bad : {"gp", "=1", "gp=", "gp=1,,2", "gp=1,1"})
    EXPECT_THROW(ParseGrid(bad), sticky::core::ArgumentError) << bad;
}

Spec TwoGrids() {
  Spec s;
  s.scenario = "circle";
  s.seconds = 20;
  s.sets = {"gd=0.5"};
  s.grids = {ParseGrid("gp=0.05,0.1,0.2"), ParseGrid("stiffness=80,120")};
  s.seeds = {1, 2};
  return s;
}

TEST(SweepPlan, TheFirstGridIsOutermostAndTheSeedsInnermost) {
  const std::vector<sweep::Run> runs = Expand(TwoGrids());
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].id, "0000");
  EXPECT_EQ(runs[11].id, "0011");
  // run 7: gp's second value, stiffness's second, seed 2
  EXPECT_EQ(runs[7].values, (std::vector<std::string>{"0.1", "120"}));
  EXPECT_EQ(runs[7].seed, 2);
  EXPECT_EQ(runs[4].values, (std::vector<std::string>{"0.1", "80"}));
  EXPECT_EQ(runs[4].seed, 1);
  EXPECT_EQ(RunSets(TwoGrids(), runs[7]),
            (std::vector<std::string>{"gd=0.5", "gp=0.1", "stiffness=120"}));
  const std::vector<std::string> args = RunArgs(TwoGrids(), runs[7], "/d/runs/0007.tmp-1");
  EXPECT_EQ(args,
            (std::vector<std::string>{"play", "--scenario", "circle", "--out", "/d/runs/0007.tmp-1",
                                      "--quiet", "--seed", "2", "--seconds", "20.0", "--set",
                                      "gd=0.5", "--set", "gp=0.1", "--set", "stiffness=120"}));
}

TEST(SweepPlan, ConflictsAreRefused) {
  Spec s = TwoGrids();
  s.sets.push_back("gp=0.3");
  EXPECT_THROW(CheckSpec(s), sticky::core::ArgumentError);
  s = TwoGrids();
  s.grids.push_back(ParseGrid("gp=1,2"));
  EXPECT_THROW(CheckSpec(s), sticky::core::ArgumentError);
  s = TwoGrids();
  s.mode = Mode::kLearn;
  EXPECT_THROW(CheckSpec(s), sticky::core::ArgumentError);  // learn has no seed
  // a plan of more than 100000 runs
  s = TwoGrids();
  s.seeds = ParseSeeds("1-99999");
  EXPECT_THROW(CheckSpec(s), sticky::core::ArgumentError);
}

TEST(SweepPlan, ThePlanFileReadsBackAsTheSameSpec) {
  const Spec s = TwoGrids();
  const auto j = nlohmann::json::parse(PlanJson(s, Expand(s)).dump());
  const Spec back = SpecFromPlan(j);
  EXPECT_EQ(PlanJson(back, Expand(back)).dump(), PlanJson(s, Expand(s)).dump());
  // a plan whose runs were edited is not one
  auto edited = j;
  edited["runs"][3]["gp"] = "0.07";
  EXPECT_THROW(SpecFromPlan(edited), sticky::core::ArgumentError);
  EXPECT_THROW(SpecFromPlan(nlohmann::json::object()), sticky::core::ArgumentError);
  // the batch script's command line is the same plan
  const std::vector<std::string> a = SweepArgs(s, "/d");
  EXPECT_EQ(a, (std::vector<std::string>{"sweep", "--scenario", "circle", "--seconds", "20.0",
                                         "--out", "/d", "--grid", "gp=0.05,0.1,0.2", "--grid",
                                         "stiffness=80,120", "--seeds", "1,2", "--set", "gd=0.5"}));
}

// records as the runs' folders would give them: contact falls with gp, one run failed
std::vector<RunRecord> Records(const std::vector<sweep::Run>& runs) {
  std::vector<RunRecord> out;
  for (const sweep::Run& r : runs) {
    RunRecord rec;
    rec.recorded = true;
    const double gp = std::stod(r.values[0]);
    const double k = std::stod(r.values[1]);
    if (r.index == 5) {
      rec.error = "exit code 1: state became \"non-finite\", at 3 s";
      out.push_back(rec);
      continue;
    }
    rec.ok = true;
    rec.summary = {{"contact_fraction", 1.0 - gp - 0.001 * r.seed},
                   {"force_mean_n", k / 20.0 + r.seed},
                   {"finite", true},
                   {"wall_seconds", 0.25}};
    out.push_back(rec);
  }
  return out;
}

TEST(SweepReport, ResultsHaveOneRowPerRunInPlanOrderAndQuoteTheirErrors) {
  const Spec s = TwoGrids();
  const std::vector<sweep::Run> runs = Expand(s);
  const Table t = ResultsTable(s, runs, Records(runs));
  ASSERT_EQ(t.rows.size(), 12u);
  const std::vector<std::string> head = {"run", "seed", "gp", "stiffness", "contact_fraction"};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), t.columns.begin()));
  EXPECT_EQ(t.columns.back(), "error");
  EXPECT_EQ(t.rows[7][0], "0007");
  EXPECT_EQ(t.rows[7][1], "2");
  EXPECT_EQ(t.rows[7][2], "0.1");
  EXPECT_EQ(t.rows[7][3], "120");
  // the number exactly as the summary's JSON has it; a field the summary lacks is empty
  EXPECT_EQ(t.rows[7][4], nlohmann::json(1.0 - 0.1 - 0.002).dump());
  EXPECT_EQ(t.rows[7][7], "");  // force_max_n
  const std::string csv = Csv(t);
  EXPECT_NE(csv.find("0005,2,0.1,80,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",failed,\"exit code 1: state became \"\"non-finite\"\", at 3 s\"\n"),
            std::string::npos)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
}

TEST(SweepReport, TheSummaryRanksTheGridPointsByTheMetric) {
  const Spec s = TwoGrids();
  const std::vector<sweep::Run> runs = Expand(s);
  const Table t = ResultsTable(s, runs, Records(runs));
  const std::string md = SummaryMarkdown(s, t, "contact_fraction", {"charts/a.png"});
  // more contact is better: gp 0.05 first; the ties keep plan order (stiffness 80 first)
  const size_t first = md.find("| 1 | 0.05 | 80 |"), second = md.find("| 2 | 0.05 | 120 |");
  const size_t last = md.find("| 6 | 0.2 | 120 |");
  EXPECT_NE(first, std::string::npos) << md;
  EXPECT_LT(first, second) << md;
  EXPECT_LT(second, last) << md;
  // gp 0.1, stiffness 80 lost its seed 2: one run of two, and the failure is listed
  EXPECT_NE(md.find("| 0.1 | 80 | 0.899 | 1/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0005 | exit code 1"), std::string::npos) << md;
  EXPECT_NE(md.find("![charts/a.png](charts/a.png)"), std::string::npos);
  // less force is better: stiffness 80 first; the point with a failed run ranks after every
  // point whose runs all succeeded, though its one run has the least force
  const std::string by_force = SummaryMarkdown(s, t, "force_mean_n", {});
  EXPECT_NE(by_force.find("| 1 | 0.05 | 80 | 5.5 [5, 6] | 2/2 |"), std::string::npos) << by_force;
  EXPECT_NE(by_force.find("| 2 | 0.2 | 80 | 5.5 [5, 6] | 2/2 |"), std::string::npos) << by_force;
  EXPECT_NE(by_force.find("| 6 | 0.1 | 80 | 5 | 1/2 |"), std::string::npos) << by_force;
  EXPECT_THROW(SummaryMarkdown(s, t, "nosuch", {}), sticky::core::ArgumentError);
}

TEST(SweepReport, AChartHasOneSeriesPerOtherGridValueWithTheSeedsSpread) {
  const Spec s = TwoGrids();
  const std::vector<sweep::Run> runs = Expand(s);
  const std::vector<Chart> charts = Charts(s, ResultsTable(s, runs, Records(runs)));
  // every metric column against each of the two grids
  ASSERT_EQ(charts.size() % 2, 0u);
  const Chart* c = nullptr;
  for (const Chart& x : charts)
    if (x.metric == "force_mean_n" && x.parameter == "gp") c = &x;
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->x, (std::vector<double>{0.05, 0.1, 0.2}));
  ASSERT_EQ(c->series.size(), 2u);
  EXPECT_EQ(c->series[0].label, "stiffness=80");
  EXPECT_EQ(c->series[1].label, "stiffness=120");
  // stiffness 120: 6 + seed, over seeds 1 and 2
  EXPECT_DOUBLE_EQ(c->series[1].mean[0], 7.5);
  EXPECT_DOUBLE_EQ(c->series[1].lo[0], 7.0);
  EXPECT_DOUBLE_EQ(c->series[1].hi[0], 8.0);
  // the failed run leaves one seed at gp 0.1, stiffness 80
  EXPECT_DOUBLE_EQ(c->series[0].mean[1], 5.0);
  EXPECT_DOUBLE_EQ(c->series[0].lo[1], c->series[0].hi[1]);
}

TEST(SweepSlurm, TheArrayPlaysOneShardPerTaskAndTheCollectorTheResults) {
  SlurmOptions o;
  o.program = "/opt/sticky hands/sticky-hands";
  o.dir = "/scratch/it's";
  o.tasks = 6;
  o.partition = "short";
  o.time = "00:10:00";
  o.extra = {"--mem=2G"};
  const std::string a = ArrayScript(TwoGrids(), o);
  for (const char* line :
       {"#SBATCH --array=0-5\n", "#SBATCH --partition=short\n", "#SBATCH --time=00:10:00\n",
        "#SBATCH --mem=2G\n", "#SBATCH --output=/scratch/it's/slurm/shard-%a.out\n",
        "exec '/opt/sticky hands/sticky-hands' 'sweep' '--scenario' 'circle'",
        "'--out' '/scratch/it'\\''s'",
        " --shard \"$SLURM_ARRAY_TASK_ID/6\" --jobs 1 --no-collect\n"})
    EXPECT_NE(a.find(line), std::string::npos) << line << "\n" << a;
  const std::string c = CollectScript(o);
  EXPECT_NE(c.find("exec '/opt/sticky hands/sticky-hands' sweep --collect '/scratch/it'\\''s'\n"),
            std::string::npos)
      << c;
  EXPECT_EQ(ShellQuote("a'b"), "'a'\\''b'");
}

}  // namespace
}  // namespace sticky::sweep
