#include "sticky/app/cli_common.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "sticky/control/params.h"
#include "sticky/io/files.h"

namespace sticky::app {

std::string AssetsDir() {
  if (const char* env = std::getenv("STICKY_ASSETS"); env && *env) return env;
  return STICKY_ASSETS_DIR;
}

learning::LearnerParams AssembleParams(learning::LearnerParams base, const std::string& params_file,
                                       const std::vector<std::string>& sets) {
  if (!params_file.empty()) base = learning::LoadParamsFile(params_file, base);
  const auto pairs = SplitSets(sets);
  // the variant preset first, so that single options set beside it stay
  for (const auto& [n, v] : pairs)
    if (n == "variant") base.Set(n, v);
  for (const auto& [n, v] : pairs)
    if (n != "variant") base.Set(n, v);
  base.Validate();
  return base;
}

std::vector<std::pair<std::string, std::string>> SplitSets(const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set " + s + ": expected NAME=VALUE");
    pairs.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return pairs;
}

namespace {

// one line per parameter: name, what it is, range and default in its unit
template <class Params>
std::string TableText(const std::string& title, const std::vector<core::ParamInfo>& table) {
  std::ostringstream os;
  os << title << "\n";
  const Params defaults;
  for (const auto& p : table) {
    const std::string unit = p.unit.empty() ? "" : " " + p.unit;
    os << "  " << p.name << std::string(p.name.size() < 20 ? 20 - p.name.size() : 1, ' ') << p.doc
       << "; " << p.range << unit << ", default " << defaults.Get(p.name) << unit << "\n";
  }
  return os.str();
}

}  // namespace

std::string ParamHelp() {
  return TableText<learning::LearnerParams>(
      "Learner parameters (--set NAME=VALUE, or NAME = VALUE lines in a TOML --params file):",
      learning::ParamTable());
}

std::string ControlParamHelp() {
  return TableText<control::ControlParams>(
      "Controller parameters of play (--set NAME=VALUE, or a scenario's [set] table):",
      control::ControlParamTable());
}

void CheckOutputFile(const std::string& path, const std::string& option) {
  io::OutputPlan plan;
  plan.Add(path, option);
  plan.Check();
}

CLI::Validator FiniteRange(double lo, double hi) {
  std::ostringstream desc;
  desc << "FLOAT in [" << lo << " - " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "\"" + text + "\" is not a number";
        }
        if (used != text.size() || !std::isfinite(v))
          return "\"" + text + "\" is not a finite number";
        if (v < lo || v > hi) {
          std::ostringstream os;
          os << "Value " << text << " not in range " << lo << " to " << hi;
          return os.str();
        }
        return std::string();
      },
      desc.str());
}

}  // namespace sticky::app
