#include "sticky/learning/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include <toml++/toml.h>

#include "sticky/io/files.h"

namespace sticky::learning {
namespace pt = core::param_table;

void LearnerParams::ApplyVariant(Variant v) {
  variant = v;
  const bool improved = v == Variant::kImproved;
  vector_average = improved;
  const_extrapolation = improved;
  tracker = improved;
  bend_scale = improved;
  sg_smoothing = improved;
  arbiter = improved;
  gd = improved ? 0.1 : 0.0;
  gs = improved ? 0.04 : 0.0;
  retention_cap = improved ? 10.0 : 0.0;
}

void LearnerParams::Set(std::string_view name, std::string_view value) {
  if (name == "variant") {
    if (value == "paper") {
      ApplyVariant(Variant::kPaper);
    } else if (value == "improved") {
      ApplyVariant(Variant::kImproved);
    } else {
      throw ParamError("parameter variant = " + std::string(value) + " must be paper or improved");
    }
    return;
  }
  pt::Set(pt::Named(LearnerFields(), name), *this, value);
}

std::string LearnerParams::Get(std::string_view name) const {
  if (name == "variant") return variant == Variant::kPaper ? "paper" : "improved";
  return pt::Get(pt::Named(LearnerFields(), name), *this);
}

void LearnerParams::Validate() const {
  pt::Validate(LearnerFields(), *this);
  // the sorted offset list grows with (mp / voxel)^3: keep it to a sane size
  // (the message names the bound that is too wide, mp_merge when it is the wider)
  const bool merge = mp_merge > mp;
  const double bound = merge ? mp_merge : mp;
  if (std::ceil(bound / voxel) + 1 > 40)
    throw ParamError(std::string("parameters ") + (merge ? "mp_merge" : "mp") +
                     " / voxel = " + std::to_string(bound / voxel) +
                     " give too large a search neighbourhood (at most 39 voxels)");
}

const std::vector<ParamInfo>& ParamTable() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> t = pt::Info(LearnerFields());
    t.insert(t.begin(), {"variant", "enum", "", "paper or improved",
                         "preset of all improvement options (applied first)"});
    return t;
  }();
  return table;
}

double BlendDenominator(const LearnerParams& p, double n) {
  return 1.0 + p.am - p.am / (1.0 + n * p.ag);
}

double RetentionPeriod(const LearnerParams& p, double n) {
  return p.dm - p.dm / (1.0 + p.dg * std::pow(n, p.dp));
}

LearnerParams LoadParamsFile(const std::string& path, LearnerParams base) {
  return ParseParams(io::ReadInputFile(path, io::kMaxTomlBytes, "params file"), path,
                     std::move(base));
}

LearnerParams ParseParams(const std::string& text, const std::string& path, LearnerParams base) {
  toml::table tbl;
  io::CheckTomlNesting(text, path);
  try {
    tbl = toml::parse(text, std::string_view(path));
  } catch (const toml::parse_error& err) {
    std::ostringstream os;
    os << path << ":" << err.source().begin.line << ": " << err.description();
    throw ParamError(os.str());
  }
  auto where = [&](const toml::node& n) {
    return path + ":" + std::to_string(n.source().begin.line) + ": ";
  };
  // the variant preset first, whatever its place in the file
  if (auto* v = tbl.get("variant")) {
    auto s = v->value<std::string>();
    if (!s) throw ParamError(where(*v) + "variant must be a string, paper or improved");
    try {
      base.Set("variant", *s);
    } catch (const ParamError& e) {
      throw ParamError(where(*v) + e.what());
    }
  }
  for (auto&& [key, node] : tbl) {
    if (key.str() == "variant") continue;
    std::string text;
    if (auto b = node.value_exact<bool>()) {
      text.push_back(*b ? '1' : '0');
    } else if (auto i = node.value_exact<int64_t>()) {
      text = std::to_string(*i);
    } else if (auto d = node.value_exact<double>()) {
      char buf[64];
      auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, *d);
      (void)ec;
      text.assign(buf, ptr);
    } else {
      throw ParamError(where(node) + "parameter " + std::string(key.str()) +
                       " must be a number or a boolean");
    }
    try {
      base.Set(key.str(), text);
    } catch (const ParamError& e) {
      throw ParamError(where(node) + e.what());
    }
  }
  base.Validate();
  return base;
}

}  // namespace sticky::learning
