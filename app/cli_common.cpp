#include "cli_common.h"

#include <sstream>

namespace sticky::app {

learning::LearnerParams AssembleParams(learning::LearnerParams base, const std::string& params_file,
                                       const std::vector<std::string>& sets) {
  try {
    if (!params_file.empty()) base = learning::LoadParamsFile(params_file, base);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("--set " + s + ": expected NAME=VALUE");
      pairs.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    // the variant preset first, so that single options set beside it stay
    for (const auto& [n, v] : pairs)
      if (n == "variant") base.Set(n, v);
    for (const auto& [n, v] : pairs)
      if (n != "variant") base.Set(n, v);
    base.Validate();
  } catch (const learning::ParamError& e) {
    throw UsageError(e.what());
  }
  return base;
}

std::string ParamHelp() {
  std::ostringstream os;
  os << "Learner parameters (--set NAME=VALUE, or NAME = VALUE lines in a TOML --params file):\n";
  const learning::LearnerParams defaults;
  for (const auto& p : learning::ParamTable()) {
    std::string def = defaults.Get(p.name);
    os << "  " << p.name << std::string(p.name.size() < 20 ? 20 - p.name.size() : 1, ' ') << p.doc
       << "; " << p.range << ", default " << def << "\n";
  }
  return os.str();
}

}  // namespace sticky::app
