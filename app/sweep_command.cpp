#include "sticky/app/sweep_command.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <set>
#include <string_view>
#include <thread>

#include "sticky/app/cli_common.h"
#include "sticky/app/game_setup.h"
#include "sticky/app/sweep_charts.h"
#include "sticky/core/error.h"
#include "sticky/io/files.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/evaluate.h"
#include "sticky/render/offscreen.h"
#include "sticky/sweep/plan.h"
#include "sticky/sweep/report.h"
#include "sticky/sweep/runner.h"
#include "sticky/sweep/slurm.h"

namespace sticky::app {
namespace {

namespace fs = std::filesystem;

std::string Absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

std::string Program() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw core::Error("cannot find the program's own file: " + ec.message());
  return p.string();
}

sweep::Spec SpecOf(const SweepOptions& opt) {
  sweep::Spec s;
  s.mode = opt.learn ? sweep::Mode::kLearn : sweep::Mode::kPlay;
  if (opt.learn) {
    if (opt.input.empty()) throw UsageError("sweep --learn needs --input CSV");
    if (!opt.scenario.empty()) throw UsageError("--scenario: sweep --learn plays no scenario");
    if (opt.seconds > 0) throw UsageError("--seconds: sweep --learn reads its --input whole");
    s.input = Absolute(opt.input);
    s.generate = opt.generate;
  } else {
    if (opt.scenario.empty()) throw UsageError("sweep needs --scenario NAME|FILE (or --learn)");
    if (!opt.input.empty()) throw UsageError("--input: only with --learn");
    if (opt.generate > 0) throw UsageError("--generate: only with --learn");
    // a file is named absolutely, so the plan holds wherever its runs start
    std::error_code ec;
    s.scenario = fs::is_regular_file(opt.scenario, ec) ? Absolute(opt.scenario) : opt.scenario;
    s.seconds = opt.seconds;
  }
  s.sets = opt.sets;
  for (const std::string& g : opt.grids) s.grids.push_back(sweep::ParseGrid(g));
  if (!opt.seeds.empty()) s.seeds = sweep::ParseSeeds(opt.seeds);
  sweep::CheckSpec(s);
  return s;
}

// every grid point's settings, checked as the run would check them, before any run starts:
// the --set values alone, each grid's values with them (so a message names its grid), then
// every combination
void CheckSettings(const sweep::Spec& spec, const std::vector<sweep::Run>& runs) {
  if (spec.mode == sweep::Mode::kLearn) {
    io::ReadTrajectoryCsv(spec.input);
  }
  auto check = [&](const std::vector<std::string>& sets, int64_t seed) {
    if (spec.mode == sweep::Mode::kLearn) {
      AssembleParams({}, "", sets);
      return;
    }
    GameOptions g;
    g.scenario = spec.scenario;
    g.seed = seed;
    g.sets = sets;
    PrepareGame(g);
  };
  const int64_t seed = spec.seeds.empty() ? -1 : spec.seeds.front();
  check(spec.sets, seed);
  for (const sweep::Grid& g : spec.grids)
    for (const std::string& v : g.values) {
      std::vector<std::string> sets = spec.sets;
      sets.push_back(g.name + "=" + v);
      // the message names the grid's value, not the --set it became
      try {
        check(sets, seed);
      } catch (const core::Error& e) {
        std::string why = e.what();
        if (why.rfind("--set: ", 0) == 0) why = why.substr(7);
        throw UsageError("--grid " + g.name + "=" + v + ": " + why);
      }
    }
  std::set<std::vector<std::string>> seen;
  for (const sweep::Run& r : runs)
    if (spec.grids.size() > 1 && seen.insert(r.values).second)
      check(sweep::RunSets(spec, r), r.seed);
}

void Shard(const std::string& text, int* shard, int* shards) {
  const size_t slash = text.find('/');
  auto whole = [](std::string_view s, int* out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  const std::string_view t = text;
  if (slash == std::string::npos || !whole(t.substr(0, slash), shard) ||
      !whole(t.substr(slash + 1), shards) || *shards < 1 || *shard < 0 || *shard >= *shards)
    throw UsageError("--shard " + io::Excerpt(text, 40) + ": expected I/N with 0 <= I < N");
}

// plan.json: written by the first process of the sweep, the same for every later one
void KeepPlan(const std::string& dir, const nlohmann::ordered_json& plan) {
  const std::string path = dir + "/plan.json";
  std::error_code ec;
  if (fs::exists(path, ec)) {
    nlohmann::json old;
    try {
      old = nlohmann::json::parse(io::ReadInputFile(path, sweep::kMaxPlanBytes, "plan.json"));
    } catch (const std::exception&) {
      throw UsageError("--out " + dir +
                       ": its plan.json is not a sweep's plan; use another folder");
    }
    if (old != nlohmann::json::parse(plan.dump()))
      throw UsageError("--out " + dir + " holds another sweep (its plan.json differs); use " +
                       "another folder, or the same command as before");
    return;
  }
  io::WriteFileAtomic(path, plan.dump(2) + "\n");
}

sweep::Spec LoadPlan(const std::string& dir) {
  const std::string path = dir + "/plan.json";
  try {
    const auto j =
        nlohmann::json::parse(io::ReadInputFile(path, sweep::kMaxPlanBytes, "plan.json"));
    return sweep::SpecFromPlan(j);
  } catch (const io::InputError& e) {
    throw UsageError("--collect " + dir + ": " + e.what());
  } catch (const std::exception& e) {
    throw UsageError("--collect " + dir + ": plan.json: " + io::Excerpt(e.what(), 200));
  }
}

std::string DefaultRank(const sweep::Spec& spec, const sweep::Table& t) {
  if (spec.mode == sweep::Mode::kPlay) return "contact_fraction";
  for (const auto& m : sweep::Metrics(spec, t))
    if (m.rfind("error_m_", 0) == 0) return m;
  return "prototypes";
}

// results.csv, summary.md and the charts, once every run is recorded; false (and nothing
// written) while some are not
bool Collect(const sweep::Spec& spec, const std::vector<sweep::Run>& runs, const std::string& dir,
             const std::string& rank_by, size_t* missing) {
  std::vector<sweep::RunRecord> records;
  *missing = 0;
  for (const sweep::Run& r : runs) {
    records.push_back(sweep::ReadRun(dir, r));
    if (!records.back().recorded) ++*missing;
  }
  if (*missing > 0) return false;
  const sweep::Table table = sweep::ResultsTable(spec, runs, records);
  const std::string rank = rank_by.empty() ? DefaultRank(spec, table) : rank_by;
  // the rank's name checked before anything is written
  sweep::CheckMetric(rank, sweep::Metrics(spec, table));
  io::WriteFileAtomic(dir + "/results.csv", sweep::Csv(table));
  std::vector<std::string> charts;
  try {
    charts = DrawSweepCharts(sweep::Charts(spec, table), dir + "/charts");
  } catch (const render::RenderError& e) {
    std::cerr << "sweep: no charts: " << io::Excerpt(e.what(), 200) << "\n";
  }
  io::WriteFileAtomic(dir + "/summary.md", sweep::SummaryMarkdown(spec, table, rank, charts));
  size_t failed = 0;
  for (const auto& r : records) failed += r.ok ? 0 : 1;
  std::cout << "sweep: " << runs.size() << " runs (" << failed << " failed): " << dir
            << "/results.csv, " << dir << "/summary.md, " << charts.size() << " charts\n";
  return true;
}

}  // namespace

void AddSweepCommand(CLI::App& app, SweepOptions& opt) {
  auto* cmd = app.add_subcommand(
      "sweep", "Play a grid of parameters over seeds: locally in parallel, in shards or on Slurm");
  cmd->add_option("--scenario", opt.scenario, "the scenario every run plays: " + ScenarioList());
  cmd->add_flag("--learn", opt.learn, "each run is `learn --input CSV` instead of `play`");
  cmd->add_option("--input", opt.input, "with --learn: the CSV every run learns");
  cmd->add_option("--out", opt.out, "the sweep's folder: plan.json, runs/, results.csv");
  cmd->add_option("--grid", opt.grids,
                  "NAME=V1,V2,...: a learner or controller parameter's values (repeatable)");
  cmd->add_option("--seeds", opt.seeds, "seeds, as 1-5 or 1,3,7 (default: the scenario's)");
  cmd->add_option("--seconds", opt.seconds,
                  "simulated seconds of each run (default: the scenario's)")
      ->check(FiniteRange(0, 1e6));
  cmd->add_option("--generate", opt.generate, "with --learn: seconds generated after the input")
      ->check(FiniteRange(0, 1e5));
  cmd->add_option("--set", opt.sets, "NAME=VALUE for every run (repeatable)");
  cmd->add_option("--jobs", opt.jobs, "runs at once (default: the machine's cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", opt.shard, "I/N: play only the runs whose index mod N is I");
  cmd->add_flag("--retry-failed", opt.retry_failed, "play again the runs recorded as failed");
  cmd->add_flag("--no-collect", opt.no_collect, "do not write results.csv when the runs are done");
  cmd->add_flag("--quiet", opt.quiet, "no progress line");
  cmd->add_option("--collect", opt.collect,
                  "write results.csv, summary.md and charts of the sweep in DIR");
  cmd->add_option(
      "--rank-by", opt.rank_by,
      "the metric summary.md ranks by (default: contact_fraction; learn: the first error)");
  cmd->add_flag("--slurm", opt.slurm, "submit the sweep as a Slurm job array and a collecting job");
  cmd->add_flag("--wait", opt.wait, "with --slurm: return when the sweep is done");
  cmd->add_option("--partition", opt.partition, "with --slurm: the partition");
  cmd->add_option("--time", opt.time, "with --slurm: each task's time limit (sbatch --time)");
  cmd->add_option("--slurm-arg", opt.slurm_args,
                  "with --slurm: one more sbatch option (repeatable)");
  cmd->add_option("--slurm-tasks", opt.slurm_tasks,
                  "with --slurm: the array's tasks (default: one per run, at most 1000)")
      ->check(CLI::Range(1, 100000));
}

int RunSweep(const SweepOptions& opt) {
  if (!opt.collect.empty()) {
    if (!opt.out.empty()) throw UsageError("--collect DIR takes no --out");
    const std::string dir = Absolute(opt.collect);
    const sweep::Spec spec = LoadPlan(dir);
    const std::vector<sweep::Run> runs = sweep::Expand(spec);
    size_t missing = 0;
    if (!Collect(spec, runs, dir, opt.rank_by, &missing))
      throw UsageError("--collect " + dir + ": " + std::to_string(missing) + " of " +
                       std::to_string(runs.size()) +
                       " runs have no result yet; play the sweep again to finish them");
    return 0;
  }
  if (opt.out.empty()) throw UsageError("sweep needs --out DIR");
  if (!opt.slurm && (opt.wait || !opt.partition.empty() || !opt.time.empty() ||
                     !opt.slurm_args.empty() || opt.slurm_tasks > 0))
    throw UsageError("--wait, --partition, --time, --slurm-arg and --slurm-tasks go with --slurm");
  if (opt.slurm && !opt.shard.empty()) throw UsageError("--shard: --slurm makes its own shards");
  int shard = 0, shards = 1;
  if (!opt.shard.empty()) Shard(opt.shard, &shard, &shards);
  const sweep::Spec spec = SpecOf(opt);
  const std::vector<sweep::Run> runs = sweep::Expand(spec);
  CheckSettings(spec, runs);
  // a misspelt --rank-by said now, not once every run has played
  if (!opt.rank_by.empty()) {
    // the metrics its runs will report: learn scores the stream's default horizons
    sweep::CheckMetric(
        opt.rank_by,
        sweep::MetricColumns(spec.mode, learning::StreamOptions{}.scored, spec.generate > 0));
  }
  const std::string dir = Absolute(opt.out);
  {
    io::OutputPlan plan;
    plan.Add(dir, "--out", io::OutputPlan::Kind::kFolder);
    plan.Check();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("--out " + dir + ": cannot create the folder: " + ec.message());
  KeepPlan(dir, sweep::PlanJson(spec, runs));

  if (opt.slurm) {
    sweep::SlurmOptions so;
    so.program = Program();
    so.dir = dir;
    so.tasks = static_cast<int>(std::min<size_t>(
        runs.size(), opt.slurm_tasks > 0 ? static_cast<size_t>(opt.slurm_tasks) : 1000));
    so.partition = opt.partition;
    so.time = opt.time;
    so.extra = opt.slurm_args;
    so.rank_by = opt.rank_by;
    sweep::Submit(spec, so, opt.wait, [&](const std::string& array, const std::string& collect) {
      std::cout << "sweep: submitted job array " << array << " (" << so.tasks
                << " tasks) and collecting job " << collect << "; logs in " << dir << "/slurm\n";
      std::cout.flush();
    });
    if (!opt.wait) return 0;
    size_t missing = 0;
    for (const sweep::Run& r : runs) missing += sweep::ReadRun(dir, r).recorded ? 0 : 1;
    if (missing > 0 || !fs::exists(dir + "/results.csv", ec)) {
      std::cerr << "sweep: the jobs ended with " << missing << " of " << runs.size()
                << " runs unrecorded and no results.csv; see " << dir << "/slurm\n";
      return 1;
    }
    std::cout << "sweep: done: " << dir << "/results.csv\n";
    return 0;
  }

  sweep::ShardOptions so;
  so.program = Program();
  so.dir = dir;
  so.jobs =
      opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  so.shard = shard;
  so.shards = shards;
  so.retry_failed = opt.retry_failed;
  so.quiet = opt.quiet;
  const sweep::ShardOutcome o = sweep::RunShard(spec, runs, so);
  if (opt.no_collect) return 0;
  size_t missing = 0;
  if (!Collect(spec, runs, dir, opt.rank_by, &missing))
    std::cout << "sweep: " << (so.shards > 1 ? "shard " + opt.shard + " done; " : "") << missing
              << " of " << runs.size()
              << " runs are still to play (another process or shard has them); the last to "
                 "finish writes results.csv\n";
  return o.stopped > 0 ? 1 : 0;
}

}  // namespace sticky::app
