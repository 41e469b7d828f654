// A parameter table: each numeric field of a parameter struct declared once, as a row that
// gives its name, unit, range, meaning and member. The rows set and read the fields by name
// from text, check their ranges and describe them, so `--set NAME=VALUE`, the TOML files, the
// help text and the app's panels treat the learner's and the controller's parameters alike.
#pragma once

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sticky/core/error.h"

namespace sticky::core {

/// One field of P, written with designated initialisers; exactly one member pointer is set.
template <class P>
struct ParamField {
  const char* name = "";
  const char* unit = "";  ///< "m", "N", "s", "rad", ... ("" for a count, a gain or a flag)
  double lo = 0, hi = 0;  ///< the range, [lo, hi] or (lo, hi] when lo_open
  bool lo_open = false;
  const char* doc = "";  ///< what the field means, in words
  double P::*real = nullptr;
  int P::*integer = nullptr;
  bool P::*flag = nullptr;

  /// "real", "int" or "bool".
  const char* Kind() const { return flag ? "bool" : integer ? "int" : "real"; }
};

/// One row of a table as text, for the help and the app's panels.
struct ParamInfo {
  std::string name;
  std::string kind;   ///< "real", "int", "bool" or "enum"
  std::string unit;   ///< as ParamField::unit
  std::string range;  ///< the range as text: "[0, 1]", "(0, 2]", "0 or 1", ...
  std::string doc;
};

namespace param_table {

/// A whole decimal number, spaces around it allowed; false for anything else.
inline bool ParseDouble(std::string_view s, double& out) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+' && s.size() > 1 && s[1] != '-') ++b;
  auto [ptr, ec] = std::from_chars(b, s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

template <class P>
std::string RangeText(const ParamField<P>& e) {
  if (e.flag) return "0 or 1";
  std::ostringstream os;
  os << (e.lo_open ? "(" : "[") << e.lo << ", " << e.hi << "]";
  return os.str();
}

template <class P>
const ParamField<P>* Find(const std::vector<ParamField<P>>& fields, std::string_view name) {
  for (const auto& e : fields)
    if (name == e.name) return &e;
  return nullptr;
}

/// The row named `name`; ParamError "unknown parameter 'name'" when there is none.
template <class P>
const ParamField<P>& Named(const std::vector<ParamField<P>>& fields, std::string_view name) {
  if (const ParamField<P>* e = Find(fields, name)) return *e;
  throw ParamError("unknown parameter '" + std::string(name) + "'");
}

template <class P>
void CheckRange(const ParamField<P>& e, double v) {
  const bool ok = std::isfinite(v) && (e.lo_open ? v > e.lo : v >= e.lo) && v <= e.hi;
  if (!ok) {
    std::ostringstream os;
    os << "parameter " << e.name << " = " << v << " is out of range " << RangeText(e);
    throw ParamError(os.str());
  }
}

/// Sets field `e` of p from text; throws ParamError naming the parameter and its range.
template <class P>
void Set(const ParamField<P>& e, P& p, std::string_view value) {
  const std::string name = e.name;
  if (e.flag) {
    if (value == "1" || value == "true" || value == "on") {
      p.*(e.flag) = true;
    } else if (value == "0" || value == "false" || value == "off") {
      p.*(e.flag) = false;
    } else {
      throw ParamError("parameter " + name + " = " + std::string(value) + " must be 0 or 1");
    }
    return;
  }
  double v = 0;
  if (!ParseDouble(value, v))
    throw ParamError("parameter " + name + " = '" + std::string(value) + "' is not a number");
  CheckRange(e, v);
  if (e.integer) {
    if (v != std::floor(v))
      throw ParamError("parameter " + name + " = " + std::string(value) + " must be an integer");
    p.*(e.integer) = static_cast<int>(v);
  } else {
    p.*(e.real) = v;
  }
}

/// The value of field `e` as text that Set() reads back exactly.
template <class P>
std::string Get(const ParamField<P>& e, const P& p) {
  if (e.flag) return p.*(e.flag) ? "1" : "0";
  if (e.integer) return std::to_string(p.*(e.integer));
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, p.*(e.real));
  (void)ec;
  return std::string(buf, ptr);
}

/// Checks the range of every numeric field.
template <class P>
void Validate(const std::vector<ParamField<P>>& fields, const P& p) {
  for (const auto& e : fields) {
    if (e.real) CheckRange(e, p.*(e.real));
    if (e.integer) CheckRange(e, p.*(e.integer));
  }
}

/// The rows as text, in their order.
template <class P>
std::vector<ParamInfo> Info(const std::vector<ParamField<P>>& fields) {
  std::vector<ParamInfo> out;
  for (const auto& e : fields) out.push_back({e.name, e.Kind(), e.unit, RangeText(e), e.doc});
  return out;
}

}  // namespace param_table
}  // namespace sticky::core
