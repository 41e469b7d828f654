// Playing a sweep's runs on this machine: each run a child process of the program, at most
// `jobs` at once, each into a temporary folder renamed into place when it ends, so a run's
// folder exists exactly when the run is recorded (done, or failed with its reason).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sticky/sweep/plan.h"

namespace sticky::sweep {

struct ShardOptions {
  std::string program;  ///< the sticky-hands executable the runs are played by
  std::string dir;      ///< the sweep's folder (plan.json, runs/)
  int jobs = 1;
  int shard = 0, shards = 1;  ///< plays the runs with index mod shards == shard
  bool retry_failed = false;  ///< play again the runs recorded as failed
  bool quiet = false;         ///< no progress line
};

struct ShardOutcome {
  size_t mine = 0;       ///< the shard's runs
  size_t played = 0;     ///< played now (failed ones included)
  size_t failed = 0;     ///< of those played now, how many failed
  size_t recorded = 0;   ///< found recorded already (skipped)
  size_t elsewhere = 0;  ///< being played by another process of the sweep
  size_t stopped = 0;    ///< stopped by a signal from outside, to be played again
};

/// Plays the shard's runs not yet recorded. A run another process holds (its lock in
/// DIR/.lock) is left to it; a dead run's temporary folder is removed before the run is
/// played again. An interrupt stops the children and removes their folders.
ShardOutcome RunShard(const Spec& spec, const std::vector<Run>& runs, const ShardOptions& opt);

/// What one run's folder holds.
struct RunRecord {
  bool recorded = false;  ///< the folder exists
  bool ok = false;        ///< it holds a summary
  std::string error;      ///< a failed run's reason, one line
  nlohmann::json summary;
};

/// DIR/runs/ID as recorded.
RunRecord ReadRun(const std::string& dir, const Run& run);

/// The folder of a run: DIR/runs/ID.
std::string RunFolder(const std::string& dir, const Run& run);

}  // namespace sticky::sweep
