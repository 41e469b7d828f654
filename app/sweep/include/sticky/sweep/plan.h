// A sweep's plan: every combination of the grids' values with every seed, in one fixed order,
// each run the `play` or `learn` command line it stands for.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sticky::sweep {

/// One parameter swept: its name and values, as given (each becomes `--set NAME=VALUE`).
struct Grid {
  std::string name;
  std::vector<std::string> values;
};

enum class Mode { kPlay, kLearn };

/// What the sweep plays: the command, its fixed settings, the grids and the seeds.
struct Spec {
  Mode mode = Mode::kPlay;
  std::string scenario;           ///< play: a name in assets/scenarios or a TOML file
  std::string input;              ///< learn: the CSV
  double seconds = 0;             ///< play: 0 = the scenario's
  double generate = 0;            ///< learn: seconds generated after the input, 0 = none
  std::vector<std::string> sets;  ///< NAME=VALUE for every run
  std::vector<Grid> grids;
  std::vector<int64_t> seeds;  ///< play: empty = the scenario's own seed
};

/// One run of the plan: its place, its folder's name, its seed (-1: none) and one value per
/// grid.
struct Run {
  size_t index = 0;
  std::string id;
  int64_t seed = -1;
  std::vector<std::string> values;
};

/// "1-5", "1,3,7" or a mix ("1-3,8"), in the order given, no repeats; throws
/// core::ArgumentError with the reason.
std::vector<int64_t> ParseSeeds(const std::string& text);
/// "NAME=V1,V2,..."; throws core::ArgumentError with the reason.
Grid ParseGrid(const std::string& text);

/// Checks the spec (a name in two grids or in a grid and a --set, a grid without values);
/// throws core::ArgumentError.
void CheckSpec(const Spec& spec);

/// The runs: the first grid outermost, the seeds innermost.
std::vector<Run> Expand(const Spec& spec);

/// The `--set` arguments of a run: the spec's, then one per grid.
std::vector<std::string> RunSets(const Spec& spec, const Run& run);

/// The command line of a run after the program's name; its outputs go into `folder`.
std::vector<std::string> RunArgs(const Spec& spec, const Run& run, const std::string& folder);

/// The plan as DIR/plan.json holds it: the spec and every run. Two sweeps are the same plan
/// exactly when these are equal.
nlohmann::ordered_json PlanJson(const Spec& spec, const std::vector<Run>& runs);

/// The spec a plan.json holds (its runs re-expanded must equal the file's); throws
/// core::ArgumentError when it is not a plan.
Spec SpecFromPlan(const nlohmann::json& plan);

/// The `sweep` command line that plays the spec into `dir` (for a batch script), after the
/// program's name.
std::vector<std::string> SweepArgs(const Spec& spec, const std::string& dir);

/// The summary's fields results.csv has a column for, in order (learn's error_m columns are
/// one per horizon, named error_m_H).
std::vector<std::string> MetricColumns(Mode mode, const std::vector<int>& horizons, bool generated);

/// Throws core::ArgumentError naming the metrics when `metric` is not one of them.
void CheckMetric(const std::string& metric, const std::vector<std::string>& metrics);

/// The largest plan.json read back (a plan of the most runs allowed, of a few grids, fits many
/// times over).
inline constexpr size_t kMaxPlanBytes = size_t{64} << 20;

/// +1 when more of the metric is better, -1 when less is, 0 when neither (seeds, counts).
int Better(const std::string& metric);

}  // namespace sticky::sweep
