// `sticky-hands sweep`: a grid of parameters over seeds, each run a `play` (or `learn`),
// locally in parallel, in shards, or as a Slurm job array; results.csv, summary.md, charts.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sticky::app {

struct SweepOptions {
  std::string scenario;
  bool learn = false;
  std::string input;
  std::string out;
  std::vector<std::string> grids;
  std::string seeds;
  double seconds = 0;
  double generate = 0;
  std::vector<std::string> sets;
  int jobs = 0;       ///< 0: the machine's cores
  std::string shard;  ///< "I/N"
  bool retry_failed = false;
  bool no_collect = false;
  bool quiet = false;
  std::string collect;  ///< a sweep's folder: write its results
  std::string rank_by;
  bool slurm = false, wait = false;
  std::string partition, time;
  std::vector<std::string> slurm_args;
  int slurm_tasks = 0;  ///< 0: one per run, up to the command's cap
};

void AddSweepCommand(CLI::App& app, SweepOptions& opt);
/// Runs the sweep; returns the exit code (0 when every run of this process is recorded,
/// failed runs included; 2 for bad input).
int RunSweep(const SweepOptions& opt);

}  // namespace sticky::app
