// Reading input files within bounds, and quoting their content in one-line messages.
//
// Every file the program reads goes through ReadInputFile with its kind's size cap, and every
// text format is checked for nesting before its parsing library (toml++, TinyXML) recurses
// into it. The caps are generous for real files; docs/program.md ("Inputs") lists them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "sticky/core/error.h"

namespace sticky::io {

/// A malformed input: the message names the file, the line and the problem.
class InputError : public core::Error {
 public:
  using core::Error::Error;
};

// size caps, bytes
inline constexpr size_t kMaxCsvBytes = size_t{256} << 20;      // a trajectory CSV
inline constexpr size_t kMaxTomlBytes = size_t{4} << 20;       // a scenario or params file
inline constexpr size_t kMaxUrdfBytes = size_t{16} << 20;      // a robot model
inline constexpr size_t kMaxMemoryBytes = size_t{2048} << 20;  // a saved learner memory
// nesting caps: TOML arrays and inline tables, TOML dotted key parts, XML elements
inline constexpr int kMaxTomlNesting = 32;
inline constexpr int kMaxTomlKeyParts = 32;
inline constexpr int kMaxXmlDepth = 64;

/// The whole of a regular file of at most `cap` bytes. Throws InputError naming the file for
/// one that is missing, a folder, not a regular file (a device or a pipe would never end), or
/// larger than the cap; `what` names the kind ("trajectory CSV") in the message.
std::string ReadInputFile(const std::string& path, size_t cap, std::string_view what);

/// At most `max` bytes of `text` as printable text on one line: control bytes and bytes over
/// 126 are written \xNN (\n, \r and \t as such), and a cut is marked with "...".
std::string Excerpt(std::string_view text, size_t max = 40);

/// Throws InputError (name:line: ...) where TOML text nests arrays or inline tables deeper
/// than kMaxTomlNesting or a key has more than kMaxTomlKeyParts dotted parts.
void CheckTomlNesting(std::string_view text, const std::string& name);

/// Throws InputError (name:line: ...) where XML text nests elements deeper than kMaxXmlDepth.
void CheckXmlNesting(std::string_view text, const std::string& name);

}  // namespace sticky::io
