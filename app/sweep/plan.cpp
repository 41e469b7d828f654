#include "sticky/sweep/plan.h"
#include "sticky/core/error.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace sticky::sweep {
namespace {

int64_t ParseSeed(const std::string& s, const std::string& whole) {
  int64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end || v < 0)
    throw core::ArgumentError("--seeds " + whole + ": '" + s +
                              "' is not a seed (a whole number from 0)");
  return v;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t from = 0;
  for (;;) {
    const size_t at = s.find(sep, from);
    out.push_back(s.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return out;
    from = at + 1;
  }
}

// at most this many runs in a plan: a typo in a range must not plan a billion sessions
constexpr size_t kMaxRuns = 100000;

}  // namespace

std::vector<int64_t> ParseSeeds(const std::string& text) {
  std::vector<int64_t> out;
  std::set<int64_t> seen;
  for (const std::string& part : Split(text, ',')) {
    const size_t dash = part.find('-', 1);
    const int64_t lo = ParseSeed(dash == std::string::npos ? part : part.substr(0, dash), text);
    const int64_t hi = dash == std::string::npos ? lo : ParseSeed(part.substr(dash + 1), text);
    if (hi < lo) throw core::ArgumentError("--seeds " + text + ": the range " + part + " is empty");
    if (hi - lo >= static_cast<int64_t>(kMaxRuns))
      throw core::ArgumentError("--seeds " + text + ": more than " + std::to_string(kMaxRuns) +
                                " seeds");
    if (out.size() + static_cast<size_t>(hi - lo) >= kMaxRuns)
      throw core::ArgumentError("--seeds " + text + ": more than " + std::to_string(kMaxRuns) +
                                " seeds");
    for (int64_t s = lo; s <= hi; ++s) {
      if (!seen.insert(s).second)
        throw core::ArgumentError("--seeds " + text + ": seed " + std::to_string(s) +
                                  " is given twice");
      out.push_back(s);
    }
  }
  return out;
}

Grid ParseGrid(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw core::ArgumentError("--grid " + text + ": expected NAME=V1,V2,...");
  Grid g{text.substr(0, eq), Split(text.substr(eq + 1), ',')};
  for (const std::string& v : g.values)
    if (v.empty()) throw core::ArgumentError("--grid " + text + ": an empty value");
  for (size_t i = 0; i < g.values.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (g.values[i] == g.values[j])
        throw core::ArgumentError("--grid " + text + ": " + g.values[i] + " is given twice");
  return g;
}

void CheckSpec(const Spec& spec) {
  size_t runs = std::max<size_t>(spec.seeds.size(), 1);
  for (size_t i = 0; i < spec.grids.size(); ++i) {
    const Grid& g = spec.grids[i];
    if (g.values.empty()) throw core::ArgumentError("--grid " + g.name + ": no values");
    for (size_t j = 0; j < i; ++j)
      if (spec.grids[j].name == g.name)
        throw core::ArgumentError("--grid " + g.name + " is given twice");
    for (const std::string& s : spec.sets)
      if (s.compare(0, g.name.size() + 1, g.name + "=") == 0)
        throw core::ArgumentError("--set " + s + " and --grid " + g.name +
                                  " set the same parameter");
    runs *= g.values.size();
    if (runs > kMaxRuns)
      throw core::ArgumentError("the plan has more than " + std::to_string(kMaxRuns) + " runs");
  }
  if (spec.mode == Mode::kLearn && !spec.seeds.empty())
    throw core::ArgumentError("--seeds: learn has no seed (it is deterministic)");
}

std::vector<Run> Expand(const Spec& spec) {
  CheckSpec(spec);
  std::vector<int64_t> seeds = spec.seeds;
  if (seeds.empty()) seeds.push_back(-1);
  size_t total = seeds.size();
  for (const Grid& g : spec.grids) total *= g.values.size();
  const size_t width = std::max<size_t>(4, std::to_string(total - 1).size());
  std::vector<Run> runs;
  runs.reserve(total);
  std::vector<size_t> at(spec.grids.size(), 0);  // an odometer over the grids, last fastest
  for (size_t i = 0; i < total; ++i) {
    Run r;
    r.index = i;
    const std::string n = std::to_string(i);
    r.id = std::string(width - std::min(n.size(), width), '0') + n;
    r.seed = seeds[i % seeds.size()];
    size_t rest = i / seeds.size();
    for (size_t k = spec.grids.size(); k-- > 0;) {
      at[k] = rest % spec.grids[k].values.size();
      rest /= spec.grids[k].values.size();
    }
    for (size_t k = 0; k < spec.grids.size(); ++k) r.values.push_back(spec.grids[k].values[at[k]]);
    runs.push_back(std::move(r));
  }
  return runs;
}

std::vector<std::string> RunSets(const Spec& spec, const Run& run) {
  std::vector<std::string> sets = spec.sets;
  for (size_t k = 0; k < spec.grids.size(); ++k)
    sets.push_back(spec.grids[k].name + "=" + run.values[k]);
  return sets;
}

std::vector<std::string> RunArgs(const Spec& spec, const Run& run, const std::string& folder) {
  std::vector<std::string> a;
  if (spec.mode == Mode::kPlay) {
    a = {"play", "--scenario", spec.scenario, "--out", folder, "--quiet"};
    if (run.seed >= 0) a.insert(a.end(), {"--seed", std::to_string(run.seed)});
    if (spec.seconds > 0) a.insert(a.end(), {"--seconds", nlohmann::json(spec.seconds).dump()});
  } else {
    a = {"learn", "--input", spec.input};
    if (spec.generate > 0)
      a.insert(a.end(), {"--generate", nlohmann::json(spec.generate).dump(), "--generated",
                         folder + "/generated.csv"});
  }
  for (const std::string& s : RunSets(spec, run)) a.insert(a.end(), {"--set", s});
  return a;
}

nlohmann::ordered_json PlanJson(const Spec& spec, const std::vector<Run>& runs) {
  nlohmann::ordered_json j;
  j["command"] = spec.mode == Mode::kPlay ? "play" : "learn";
  if (spec.mode == Mode::kPlay) {
    j["scenario"] = spec.scenario;
    j["seconds"] = spec.seconds;
  } else {
    j["input"] = spec.input;
    j["generate"] = spec.generate;
  }
  j["set"] = spec.sets;
  auto& grids = j["grid"] = nlohmann::ordered_json::array();
  for (const Grid& g : spec.grids) grids.push_back({{"name", g.name}, {"values", g.values}});
  j["seeds"] = spec.seeds;
  auto& list = j["runs"] = nlohmann::ordered_json::array();
  for (const Run& r : runs) {
    nlohmann::ordered_json e;
    e["run"] = r.id;
    if (r.seed >= 0) e["seed"] = r.seed;
    for (size_t k = 0; k < spec.grids.size(); ++k) e[spec.grids[k].name] = r.values[k];
    list.push_back(std::move(e));
  }
  return j;
}

Spec SpecFromPlan(const nlohmann::json& j) {
  Spec s;
  try {
    const std::string command = j.at("command").get<std::string>();
    if (command != "play" && command != "learn") throw core::ArgumentError("command " + command);
    s.mode = command == "play" ? Mode::kPlay : Mode::kLearn;
    if (s.mode == Mode::kPlay) {
      s.scenario = j.at("scenario").get<std::string>();
      s.seconds = j.at("seconds").get<double>();
    } else {
      s.input = j.at("input").get<std::string>();
      s.generate = j.at("generate").get<double>();
    }
    s.sets = j.at("set").get<std::vector<std::string>>();
    for (const auto& g : j.at("grid"))
      s.grids.push_back(
          {g.at("name").get<std::string>(), g.at("values").get<std::vector<std::string>>()});
    s.seeds = j.at("seeds").get<std::vector<int64_t>>();
  } catch (const nlohmann::json::exception& e) {
    throw core::ArgumentError(std::string("not a sweep's plan: ") + e.what());
  }
  if (nlohmann::json::parse(PlanJson(s, Expand(s)).dump()) != j)
    throw core::ArgumentError("not a sweep's plan: its runs are not its grids' and seeds'");
  return s;
}

std::vector<std::string> SweepArgs(const Spec& spec, const std::string& dir) {
  std::vector<std::string> a = {"sweep"};
  if (spec.mode == Mode::kPlay) {
    a.insert(a.end(), {"--scenario", spec.scenario});
    if (spec.seconds > 0) a.insert(a.end(), {"--seconds", nlohmann::json(spec.seconds).dump()});
  } else {
    a.insert(a.end(), {"--learn", "--input", spec.input});
    if (spec.generate > 0) a.insert(a.end(), {"--generate", nlohmann::json(spec.generate).dump()});
  }
  a.insert(a.end(), {"--out", dir});
  for (const Grid& g : spec.grids) {
    std::string values;
    for (const std::string& v : g.values) {
      if (!values.empty()) values += ',';
      values += v;
    }
    a.insert(a.end(), {"--grid", g.name + "=" + values});
  }
  if (!spec.seeds.empty()) {
    std::string seeds;
    for (const int64_t s : spec.seeds) {
      if (!seeds.empty()) seeds += ',';
      seeds += std::to_string(s);
    }
    a.insert(a.end(), {"--seeds", seeds});
  }
  for (const std::string& s : spec.sets) a.insert(a.end(), {"--set", s});
  return a;
}

std::vector<std::string> MetricColumns(Mode mode, const std::vector<int>& horizons,
                                       bool generated) {
  if (mode == Mode::kPlay)
    return {"contact_fraction", "force_mean_n", "force_rms_n",     "force_max_n",
            "knot_shifts",      "freezes",      "partner_lost",    "prototypes",
            "matched_fraction", "finite",       "realtime_factor", "wall_seconds"};
  std::vector<std::string> c;
  for (const int h : horizons) c.push_back("error_m_" + std::to_string(h));
  c.insert(c.end(),
           {"prototypes", "matched_fraction", "us_per_sample_median", "us_per_sample_p99"});
  if (generated)
    c.insert(c.end(),
             {"generated_median_distance_m", "generated_max_distance_m", "generated_speed_ratio"});
  return c;
}

void CheckMetric(const std::string& metric, const std::vector<std::string>& metrics) {
  if (std::find(metrics.begin(), metrics.end(), metric) != metrics.end()) return;
  std::string names;
  for (const auto& m : metrics) names += (names.empty() ? "" : ", ") + m;
  throw core::ArgumentError("--rank-by " + metric + ": not a metric of this sweep (" + names + ")");
}

int Better(const std::string& m) {
  if (m == "contact_fraction" || m == "matched_fraction" || m == "finite" || m == "realtime_factor")
    return 1;
  if (m == "prototypes" || m == "generated_speed_ratio") return 0;
  return -1;
}

}  // namespace sticky::sweep
