// The one error hierarchy of the engine and the app. Every error they throw derives from
// core::Error; its message is one line that names what was wrong (a file and its line, a
// parameter, an option, a value). The app catches core::Error in one place and reports it
// (exit code 2); anything else reaching there is a fault of the program (exit code 1).
#pragma once

#include <stdexcept>

namespace sticky::core {

/// The base of every error the engine and the app throw.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument outside what a function takes: a value out of its range, a name that does not
/// exist, a call the object's state does not allow.
class ArgumentError : public Error {
 public:
  using Error::Error;
};

/// A parameter name that does not exist, a value out of its range, or an unusable combination.
class ParamError : public Error {
 public:
  using Error::Error;
};

}  // namespace sticky::core
