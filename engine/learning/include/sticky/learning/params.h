// Learner parameters: Table 1 of the paper plus the improvements of EQUATIONS.md section 9.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sticky/core/error.h"
#include "sticky/core/param_table.h"

namespace sticky::learning {

using core::ParamError;
using core::ParamInfo;

/// Which method the learner runs: the paper as written, or the fixed default.
enum class Variant { kPaper, kImproved };

/// All learner parameters in one place. Lengths in metres, angles in radians, counts in
/// samples (the learner runs at one sample per call to Observe). Each field's meaning, unit
/// and range: its row in LearnerFields() below.
struct LearnerParams {
  // prediction blending (eqs 6-7) and the velocity damping of section 9.5
  double gp = 0.0025;
  double gv = 0.0025;
  double gd = 0.1;
  double gs = 0.04;
  // metric bounds (eqs 8-11)
  double mp = 0.15;
  double ma = 0.78539816339744830962;
  double mp_merge = 0.02;
  double ma_merge = 0.39269908169872415481;
  // non-linear averaging (eq 13) and retention (eq 14)
  double am = 10.0;
  double ag = 0.1;
  double dm = 20000.0;
  double dg = 0.05;
  double dp = 2.0;
  double retention_cap = 10.0;
  // the voxel array: grid^3 cubes of side voxel about the centre
  double voxel = 0.04;
  int grid = 50;
  double center_x = 0.0;
  double center_y = 0.4;
  double center_z = 0.6;
  // buffers and bounds
  int smoothing = 5;
  int delay = 50;
  int max_prototypes = 20000;
  int search_budget = 0;
  // the method, then its improvements (EQUATIONS.md section 9), each switchable alone
  Variant variant = Variant::kImproved;
  bool vector_average = true;
  bool const_extrapolation = true;
  bool tracker = true;
  double tracker_alpha = 0.5;
  double tracker_beta = 0.15;
  double extrap_alpha = 1.0;
  double extrap_beta = 0.3;
  bool arbiter = true;
  double arbiter_rate = 0.05;
  bool bend_scale = true;
  double bend_scale_max = 1.5;
  bool sg_smoothing = true;
  bool literal_match = false;

  /// Applies the preset of a variant: every improvement option at its paper or improved value
  /// (literal_match, which shapes the memory, is left alone).
  void ApplyVariant(Variant v);

  /// Sets one parameter by name from text; throws ParamError naming the parameter and range.
  /// `variant` applies its preset (so set it before individual options).
  void Set(std::string_view name, std::string_view value);
  /// The value of one parameter as text (round-trips through Set).
  std::string Get(std::string_view name) const;
  /// Throws ParamError if any value is out of range or the combination is unusable.
  void Validate() const;

  bool operator==(const LearnerParams&) const = default;
};

/// Every numeric field of LearnerParams, once: name, unit, range, meaning, member.
inline const std::vector<core::ParamField<LearnerParams>>& LearnerFields() {
  using P = LearnerParams;
  constexpr double kPi = 3.14159265358979323846;
  static const std::vector<core::ParamField<P>> fields = {
      {.name = "gp", .lo = 0, .hi = 1, .doc = "positional gravity g_p (eq 6)", .real = &P::gp},
      {.name = "gv", .lo = 0, .hi = 1, .doc = "speed blending g_v (eq 7)", .real = &P::gv},
      {.name = "gd",
       .lo = 0,
       .hi = 1,
       .doc = "direction damping g_d (section 9.5; paper 0)",
       .real = &P::gd},
      {.name = "gs",
       .lo = 0,
       .hi = 1,
       .doc = "speed damping g_s toward the stored speed (section 9.5; paper 0)",
       .real = &P::gs},
      {.name = "mp",
       .unit = "m",
       .lo = 0,
       .hi = 2,
       .lo_open = true,
       .doc = "prediction match bound M_p",
       .real = &P::mp},
      {.name = "ma",
       .unit = "rad",
       .lo = 0,
       .hi = kPi,
       .lo_open = true,
       .doc = "prediction match bound M_a",
       .real = &P::ma},
      {.name = "mp_merge",
       .unit = "m",
       .lo = 0,
       .hi = 2,
       .lo_open = true,
       .doc = "merge bound M*_p",
       .real = &P::mp_merge},
      {.name = "ma_merge",
       .unit = "rad",
       .lo = 0,
       .hi = kPi,
       .lo_open = true,
       .doc = "merge bound M*_a",
       .real = &P::ma_merge},
      {.name = "am",
       .lo = 0,
       .hi = 1000,
       .doc = "non-linear averaging A_M (eq 13)",
       .real = &P::am},
      {.name = "ag", .lo = 0, .hi = 100, .doc = "non-linear averaging A_G (eq 13)", .real = &P::ag},
      {.name = "dm",
       .unit = "samples",
       .lo = 0,
       .hi = 1e9,
       .doc = "retention asymptote D_M of eq 14",
       .real = &P::dm},
      {.name = "dg", .lo = 0, .hi = 100, .doc = "retention rate D_G (eq 14)", .real = &P::dg},
      {.name = "dp", .lo = 0, .hi = 10, .doc = "retention power D_P (eq 14)", .real = &P::dp},
      {.name = "retention_cap",
       .lo = 0,
       .hi = 1e6,
       .doc = "retention at most this x max_prototypes samples past the last blend (0: eq 14 "
              "alone, the paper)",
       .real = &P::retention_cap},
      {.name = "voxel", .unit = "m", .lo = 0.005, .hi = 1, .doc = "voxel side", .real = &P::voxel},
      {.name = "grid",
       .lo = 1,
       .hi = 256,
       .doc = "voxels per side of the cube",
       .integer = &P::grid},
      {.name = "center_x",
       .unit = "m",
       .lo = -10,
       .hi = 10,
       .doc = "cube centre x, in the robot frame",
       .real = &P::center_x},
      {.name = "center_y",
       .unit = "m",
       .lo = -10,
       .hi = 10,
       .doc = "cube centre y",
       .real = &P::center_y},
      {.name = "center_z",
       .unit = "m",
       .lo = -10,
       .hi = 10,
       .doc = "cube centre z",
       .real = &P::center_z},
      {.name = "smoothing",
       .unit = "samples",
       .lo = 1,
       .hi = 32,
       .doc = "cyclic smoothing buffer length",
       .integer = &P::smoothing},
      {.name = "delay",
       .unit = "samples",
       .lo = 0,
       .hi = 100000,
       .doc = "delay buffer length, the samples held before memory",
       .integer = &P::delay},
      {.name = "max_prototypes",
       .unit = "prototypes",
       .lo = 1,
       .hi = 10000000,
       .doc = "memory bound",
       .integer = &P::max_prototypes},
      {.name = "search_budget",
       .unit = "voxels",
       .lo = 0,
       .hi = 1000000,
       .doc = "voxels visited per search, the time bound, or 0 for no bound",
       .integer = &P::search_budget},
      {.name = "vector_average",
       .doc = "9.1 average velocity vectors, rebuild a and T",
       .flag = &P::vector_average},
      {.name = "const_extrapolation",
       .doc = "9.2 extrapolate at constant speed with the last bend",
       .flag = &P::const_extrapolation},
      {.name = "tracker",
       .doc = "9.3 alpha-beta tracker starts query and rollout",
       .flag = &P::tracker},
      {.name = "tracker_alpha",
       .lo = 0,
       .hi = 1,
       .lo_open = true,
       .doc = "tracker position gain",
       .real = &P::tracker_alpha},
      {.name = "tracker_beta",
       .lo = 0,
       .hi = 1,
       .doc = "tracker velocity gain",
       .real = &P::tracker_beta},
      {.name = "extrap_alpha",
       .lo = 0,
       .hi = 1,
       .lo_open = true,
       .doc = "tracker position gain after an extrapolation",
       .real = &P::extrap_alpha},
      {.name = "extrap_beta",
       .lo = 0,
       .hi = 1,
       .doc = "tracker velocity gain after an extrapolation",
       .real = &P::extrap_beta},
      {.name = "arbiter",
       .doc = "use extrapolation while memory has predicted worse",
       .flag = &P::arbiter},
      {.name = "arbiter_rate",
       .unit = "1/sample",
       .lo = 0,
       .hi = 1,
       .lo_open = true,
       .doc = "arbiter running-mean rate",
       .real = &P::arbiter_rate},
      {.name = "bend_scale",
       .doc = "9.4 scale the bend by s_j/|v_i| (keeps curvature)",
       .flag = &P::bend_scale},
      {.name = "bend_scale_max",
       .lo = 1,
       .hi = 10,
       .doc = "largest bend scale factor (near stops the ratio explodes)",
       .real = &P::bend_scale_max},
      {.name = "sg_smoothing",
       .doc = "quadratic (Savitzky-Golay) smoothing weights (no chord shrink)",
       .flag = &P::sg_smoothing},
      {.name = "literal_match",
       .doc = "paper's literal query P'_{j-1} against outgoing velocity",
       .flag = &P::literal_match},
  };
  return fields;
}

/// Every parameter as text, `variant` first, in a stable order (the help, the app's panels).
const std::vector<core::ParamInfo>& ParamTable();

/// The D(n) denominator of eq 13.
double BlendDenominator(const LearnerParams& p, double n);
/// The retention period R(n) of eq 14, in samples.
double RetentionPeriod(const LearnerParams& p, double n);

/// Parses a params file (TOML, `name = value`, one table-free key per parameter).
/// Throws ParamError (a bad value) or io::InputError (a file that cannot be read or parsed
/// safely), with "file:line: problem".
LearnerParams LoadParamsFile(const std::string& path, LearnerParams base = {});
/// The same from the file's text; `path` names it in messages.
LearnerParams ParseParams(const std::string& text, const std::string& path,
                          LearnerParams base = {});

}  // namespace sticky::learning
