// Helpers shared by the subcommands: parameter assembly, errors, JSON numbers.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "sticky/core/error.h"
#include "sticky/io/outputs.h"
#include "sticky/learning/params.h"

namespace sticky::app {

/// A command line that cannot be run as given (a missing option, two that conflict).
class UsageError : public core::Error {
 public:
  using core::Error::Error;
};

/// The folder of the shipped assets: $STICKY_ASSETS, else the source tree's assets/.
std::string AssetsDir();

/// base, then the --params file, then the --set NAME=VALUE pairs (variant first), validated.
learning::LearnerParams AssembleParams(learning::LearnerParams base, const std::string& params_file,
                                       const std::vector<std::string>& sets);

/// --set arguments split into (NAME, VALUE); throws UsageError for one without NAME=.
std::vector<std::pair<std::string, std::string>> SplitSets(const std::vector<std::string>& sets);

/// One output file checked before any work (io::OutputPlan::Check: io::InputError);
/// `option` names it in the message ("--screenshot").
void CheckOutputFile(const std::string& path, const std::string& option);

/// A number within [lo, hi]: CLI::Range lets "nan" through (every comparison with NaN is
/// false), this does not, nor "inf".
CLI::Validator FiniteRange(double lo, double hi);

/// The learner's parameter table as text for --help.
std::string ParamHelp();
/// The controller's parameter table as text for --help.
std::string ControlParamHelp();

}  // namespace sticky::app
