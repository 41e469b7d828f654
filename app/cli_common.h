// Helpers shared by the subcommands: parameter assembly, errors, JSON numbers.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "sticky/learning/params.h"

namespace sticky::app {

/// Bad input from the user (a file, a value): reported in one line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// base, then the --params file, then the --set NAME=VALUE pairs (variant first), validated.
learning::LearnerParams AssembleParams(learning::LearnerParams base, const std::string& params_file,
                                       const std::vector<std::string>& sets);

/// --set arguments split into (NAME, VALUE); throws UsageError for one without NAME=.
std::vector<std::pair<std::string, std::string>> SplitSets(const std::vector<std::string>& sets);

/// A file the command will write: refused (UsageError) when it is a folder or its folder does
/// not exist, before any work is done.
void CheckOutputFile(const std::string& path);

/// A number within [lo, hi]: CLI::Range lets "nan" through (every comparison with NaN is
/// false), this does not, nor "inf".
CLI::Validator FiniteRange(double lo, double hi);

/// The learner's parameter table as text for --help.
std::string ParamHelp();
/// The controller's parameter table as text for --help.
std::string ControlParamHelp();

}  // namespace sticky::app
