// A table of named numeric fields of a parameter struct: set and read them by name from text,
// check their ranges, describe them. The learner's and the controller's parameters both use
// it, so `--set NAME=VALUE`, the TOML files and the app's panels treat them alike.
#pragma once

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sticky/learning/params.h"

namespace sticky::learning {

/// One field of P: exactly one of real, integer, flag is set.
template <class P>
struct ParamField {
  const char* name;
  const char* kind;  ///< "real", "int" or "bool"
  double lo, hi;     ///< the range, [lo, hi] or (lo, hi] when lo_open
  bool lo_open;
  const char* doc;
  double P::*real = nullptr;
  int P::*integer = nullptr;
  bool P::*flag = nullptr;
};

namespace param_fields {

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
  if (std::string_view(e.kind) == "bool") return "0 or 1";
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

template <class P>
void AppendInfo(const std::vector<ParamField<P>>& fields, std::vector<ParamInfo>* out) {
  for (const auto& e : fields) out->push_back({e.name, e.kind, RangeText(e), e.doc});
}

}  // namespace param_fields
}  // namespace sticky::learning
