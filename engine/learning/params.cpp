#include "sticky/learning/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include <toml++/toml.h>

#include "sticky/io/files.h"
#include "sticky/learning/param_fields.h"

namespace sticky::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Entry = ParamField<LearnerParams>;

const std::vector<Entry>& Entries() {
  using P = LearnerParams;
  static const std::vector<Entry> entries = {
      {"gp", "real", 0, 1, false, "positional gravity g_p (eq 6)", &P::gp},
      {"gv", "real", 0, 1, false, "speed blending g_v (eq 7)", &P::gv},
      {"gd", "real", 0, 1, false, "direction damping g_d (section 9.5; paper 0)", &P::gd},
      {"gs", "real", 0, 1, false, "speed damping g_s (section 9.5; paper 0)", &P::gs},
      {"mp", "real", 0, 2, true, "prediction match bound M_p, m", &P::mp},
      {"ma", "real", 0, kPi, true, "prediction match bound M_a, rad", &P::ma},
      {"mp_merge", "real", 0, 2, true, "merge bound M*_p, m", &P::mp_merge},
      {"ma_merge", "real", 0, kPi, true, "merge bound M*_a, rad", &P::ma_merge},
      {"am", "real", 0, 1000, false, "non-linear averaging A_M (eq 13)", &P::am},
      {"ag", "real", 0, 100, false, "non-linear averaging A_G (eq 13)", &P::ag},
      {"dm", "real", 0, 1e9, false, "retention asymptote D_M, samples (eq 14)", &P::dm},
      {"dg", "real", 0, 100, false, "retention rate D_G (eq 14)", &P::dg},
      {"dp", "real", 0, 10, false, "retention power D_P (eq 14)", &P::dp},
      {"retention_cap", "real", 0, 1e6, false,
       "retention at most this x max_prototypes samples (0: eq 14 alone, the paper)",
       &P::retention_cap},
      {"voxel", "real", 0.005, 1, false, "voxel side, m", &P::voxel},
      {"grid", "int", 1, 256, false, "voxels per side of the cube", nullptr, &P::grid},
      {"center_x", "real", -10, 10, false, "cube centre x, m (robot frame)", &P::center_x},
      {"center_y", "real", -10, 10, false, "cube centre y, m", &P::center_y},
      {"center_z", "real", -10, 10, false, "cube centre z, m", &P::center_z},
      {"smoothing", "int", 1, 32, false, "cyclic smoothing buffer, samples", nullptr,
       &P::smoothing},
      {"delay", "int", 0, 100000, false, "delay buffer, samples", nullptr, &P::delay},
      {"max_prototypes", "int", 1, 10000000, false, "memory bound, prototypes", nullptr,
       &P::max_prototypes},
      {"search_budget", "int", 0, 1000000, false, "voxels visited per search, 0 = unlimited",
       nullptr, &P::search_budget},
      {"vector_average", "bool", 0, 1, false, "9.1 average velocity vectors, rebuild a and T",
       nullptr, nullptr, &P::vector_average},
      {"const_extrapolation", "bool", 0, 1, false, "9.2 extrapolate at constant speed", nullptr,
       nullptr, &P::const_extrapolation},
      {"tracker", "bool", 0, 1, false, "9.3 alpha-beta tracker starts query and rollout", nullptr,
       nullptr, &P::tracker},
      {"tracker_alpha", "real", 0, 1, true, "tracker position gain", &P::tracker_alpha},
      {"tracker_beta", "real", 0, 1, false, "tracker velocity gain", &P::tracker_beta},
      {"extrap_alpha", "real", 0, 1, true, "tracker position gain after an extrapolation",
       &P::extrap_alpha},
      {"extrap_beta", "real", 0, 1, false, "tracker velocity gain after an extrapolation",
       &P::extrap_beta},
      {"arbiter", "bool", 0, 1, false, "use extrapolation while memory has predicted worse",
       nullptr, nullptr, &P::arbiter},
      {"arbiter_rate", "real", 0, 1, true, "arbiter running-mean rate per sample",
       &P::arbiter_rate},
      {"bend_scale", "bool", 0, 1, false, "9.4 scale the bend by s_j/|v_i| (keeps curvature)",
       nullptr, nullptr, &P::bend_scale},
      {"bend_scale_max", "real", 1, 10, false, "largest bend scale factor", &P::bend_scale_max},
      {"sg_smoothing", "bool", 0, 1, false, "quadratic smoothing weights (no chord shrink)",
       nullptr, nullptr, &P::sg_smoothing},
      {"literal_match", "bool", 0, 1, false, "paper's literal query P'_{j-1}, outgoing velocity",
       nullptr, nullptr, &P::literal_match},
  };
  return entries;
}

const Entry* Find(std::string_view name) {
  return param_fields::Find(Entries(), name);
}

}  // namespace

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
  const Entry* e = Find(name);
  if (!e) throw ParamError("unknown parameter '" + std::string(name) + "'");
  param_fields::Set(*e, *this, value);
}

std::string LearnerParams::Get(std::string_view name) const {
  if (name == "variant") return variant == Variant::kPaper ? "paper" : "improved";
  const Entry* e = Find(name);
  if (!e) throw ParamError("unknown parameter '" + std::string(name) + "'");
  return param_fields::Get(*e, *this);
}

void LearnerParams::Validate() const {
  param_fields::Validate(Entries(), *this);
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
    std::vector<ParamInfo> t;
    t.push_back({"variant", "enum", "paper or improved",
                 "preset of all improvement options (applied first)"});
    param_fields::AppendInfo(Entries(), &t);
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
  std::string text;
  try {
    text = io::ReadInputFile(path, io::kMaxTomlBytes, "params file");
  } catch (const io::InputError& e) {
    throw ParamError(e.what());
  }
  return ParseParams(text, path, std::move(base));
}

LearnerParams ParseParams(const std::string& text, const std::string& path, LearnerParams base) {
  toml::table tbl;
  try {
    io::CheckTomlNesting(text, path);
  } catch (const io::InputError& e) {
    throw ParamError(e.what());
  }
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
