// A sweep as a Slurm job array: one task per shard, each playing its shard with one process,
// and a collecting job that runs once the array has ended well (afterok).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sticky/sweep/plan.h"

namespace sticky::sweep {

struct SlurmOptions {
  std::string program;  ///< the sticky-hands executable, absolute
  std::string dir;      ///< the sweep's folder, absolute
  int tasks = 1;        ///< the array's tasks (shards)
  std::string partition, time;
  std::vector<std::string> extra;  ///< more sbatch options, one per #SBATCH line
  std::string rank_by;             ///< passed to the collecting job ("" its default)
};

/// The array's batch script (DIR/slurm/array.sh).
std::string ArrayScript(const Spec& spec, const SlurmOptions& opt);
/// The collecting job's script (DIR/slurm/collect.sh).
std::string CollectScript(const SlurmOptions& opt);

/// Writes both scripts, submits the array and then the collecting job with sbatch; returns
/// their ids, told to `submitted` as soon as both are known. With `wait`, returns once the
/// collecting job has ended. Throws core::Error when sbatch cannot be run or refuses
/// (its message in one line).
std::pair<std::string, std::string> Submit(
    const Spec& spec, const SlurmOptions& opt, bool wait,
    const std::function<void(const std::string&, const std::string&)>& submitted);

/// A word quoted for the shell.
std::string ShellQuote(const std::string& word);

}  // namespace sticky::sweep
