// Learner parameters: Table 1 of the paper plus the improvements of EQUATIONS.md section 9.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sticky::learning {

/// Thrown for a parameter name that does not exist or a value out of its range.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which method the learner runs: the paper as written, or the fixed default.
enum class Variant { kPaper, kImproved };

/// All learner parameters in one place. Lengths in metres, angles in radians,
/// counts in samples (the learner runs at one sample per call to Observe).
struct LearnerParams {
  // prediction blending (eqs 6-7) and the velocity damping of section 9.5
  double gp = 0.0025;  ///< positional gravity g_p
  double gv = 0.0025;  ///< speed blending g_v
  double gd = 0.1;     ///< direction damping g_d (section 9.5; 0 in the paper variant)
  double gs = 0.04;    ///< speed damping g_s toward the stored speed (9.5; 0 in the paper)
  // metric bounds (eqs 8-11)
  double mp = 0.15;                          ///< prediction match bound M_p (m)
  double ma = 0.78539816339744830962;        ///< prediction match bound M_a (rad)
  double mp_merge = 0.02;                    ///< merge bound M*_p (m)
  double ma_merge = 0.39269908169872415481;  ///< merge bound M*_a (rad)
  // non-linear averaging (eq 13) and retention (eq 14)
  double am = 10.0;
  double ag = 0.1;
  double dm = 20000.0;
  double dg = 0.05;
  double dp = 2.0;
  /// Retention at most retention_cap x max_prototypes samples past the last blend (0: eq 14
  /// alone, the paper). Binds only when the bound is small: 10 x 20000 exceeds D_M.
  double retention_cap = 10.0;
  // voxel array: grid^3 cubes of side voxel, centred at (center_x, center_y, center_z)
  double voxel = 0.04;
  int grid = 50;
  double center_x = 0.0;
  double center_y = 0.4;
  double center_z = 0.6;
  // buffers and bounds
  int smoothing = 5;           ///< cyclic smoothing buffer length
  int delay = 50;              ///< delay buffer length (samples before memory)
  int max_prototypes = 20000;  ///< memory bound
  int search_budget = 0;       ///< voxels visited per search, 0 = unlimited (time bound)

  Variant variant = Variant::kImproved;
  // improvements (EQUATIONS.md section 9); each can be switched alone
  bool vector_average = true;       ///< 9.1 average v_in, v_out as vectors, rebuild a and T
  bool const_extrapolation = true;  ///< 9.2 extrapolate at constant speed with the last bend
  bool tracker = true;              ///< 9.3 alpha-beta tracker as query and rollout start
  double tracker_alpha = 0.5;       ///< tracker position gain
  double tracker_beta = 0.15;       ///< tracker velocity gain
  double extrap_alpha = 1.0;        ///< tracker position gain when the prediction extrapolated
  double extrap_beta = 0.3;         ///< tracker velocity gain when the prediction extrapolated
  bool arbiter = true;              ///< fall back to extrapolation while memory predicts worse
  double arbiter_rate = 0.05;       ///< arbiter's running-mean rate per sample
  bool bend_scale = true;           ///< 9.4 scale the bend angle by s_j / |v_i|
  double bend_scale_max = 1.5;      ///< the largest bend scale (near stops the ratio explodes)
  bool sg_smoothing = true;    ///< quadratic (Savitzky-Golay) smoothing weights: no chord shrink
  bool literal_match = false;  ///< the paper's literal query P'_{j-1} against outgoing velocity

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

/// One row of the parameter table, for --help and the UI.
struct ParamInfo {
  std::string name;
  std::string kind;   ///< "real", "int", "bool" or "enum"
  std::string range;  ///< human-readable range
  std::string doc;
};

/// Every parameter name, in a stable order.
const std::vector<ParamInfo>& ParamTable();

/// The D(n) denominator of eq 13.
double BlendDenominator(const LearnerParams& p, double n);
/// The retention period R(n) of eq 14, in samples.
double RetentionPeriod(const LearnerParams& p, double n);

/// Parses a params file (TOML, `name = value`, one table-free key per parameter).
/// Throws ParamError with "file:line: problem".
LearnerParams LoadParamsFile(const std::string& path, LearnerParams base = {});
/// The same from the file's text; `path` names it in messages.
LearnerParams ParseParams(const std::string& text, const std::string& path,
                          LearnerParams base = {});

}  // namespace sticky::learning
