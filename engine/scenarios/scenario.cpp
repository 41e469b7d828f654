#include "sticky/scenarios/scenario.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "sticky/io/files.h"

namespace sticky::scenarios {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxCoord = 2.0;   // m, any centre, face or shoulder coordinate
constexpr double kMaxTime = 86400;  // s

// the keys each table allows, in the order the messages list them
constexpr const char* kTopKeys[] = {"name",    "description", "seconds", "seed",
                                    "partner", "set",         "segment"};
constexpr const char* kPartnerKeys[] = {"push",   "recenter_gain", "stance_stiffness", "delay",
                                        "tremor", "face",          "shoulder"};
constexpr const char* kCommonKeys[] = {"at", "mode", "blend", "push"};
constexpr const char* kLeadKeys[] = {
    "path",      "center",   "radius",        "height", "radius_y", "tilt",  "period",     "speed",
    "direction", "drift_to", "drift_seconds", "csv",    "recenter", "scale", "time_scale", "loop"};
constexpr const char* kAwayKeys[] = {"away_distance"};
constexpr const char* kShoveKeys[] = {"shove_distance", "shove_seconds"};
constexpr const char* kCsvOnlyKeys[] = {"csv", "recenter", "scale", "time_scale", "loop"};
constexpr double kMaxTilt = 1.2;  // rad

template <size_t N>
bool Contains(const char* const (&keys)[N], std::string_view k) {
  return std::find(std::begin(keys), std::end(keys), k) != std::end(keys);
}

template <size_t N>
std::string Join(const char* const (&keys)[N]) {
  std::string out;
  for (const char* k : keys) out += (out.empty() ? "" : ", ") + std::string(k);
  return out;
}

std::string Num(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, ptr);
}

// an interval of allowed values, open or closed at each end
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool Holds(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string Text() const {
    return (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + (hi_open ? ")" : "]");
  }
};

// reads one scenario text, failing with "source:line: problem"
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(int line, const std::string& why) const {
    if (line > 0) throw ScenarioError(source_ + ":" + std::to_string(line) + ": " + why);
    throw ScenarioError(source_ + ": " + why);
  }
  [[noreturn]] void Fail(const toml::node& n, const std::string& why) const {
    Fail(static_cast<int>(n.source().begin.line), why);
  }

  template <size_t N>
  void CheckKeys(const toml::table& t, const char* const (&allowed)[N],
                 const std::string& where) const {
    for (auto&& [key, node] : t)
      if (!Contains(allowed, key.str()))
        Fail(static_cast<int>(key.source().begin.line), "unknown key '" + std::string(key.str()) +
                                                            "' in " + where +
                                                            " (allowed: " + Join(allowed) + ")");
  }

  double Real(const toml::node& n, const std::string& key, const Range& r) const {
    double v = 0;
    if (auto i = n.value_exact<int64_t>()) {
      v = static_cast<double>(*i);
    } else if (auto d = n.value_exact<double>()) {
      v = *d;
    } else {
      Fail(n, key + " must be a number, not " + TypeName(n));
    }
    if (!std::isfinite(v)) Fail(n, key + " must be a finite number, not " + Num(v));
    if (!r.Holds(v)) Fail(n, key + " = " + Num(v) + " is out of range " + r.Text());
    return v;
  }

  int64_t Integer(const toml::node& n, const std::string& key) const {
    auto i = n.value_exact<int64_t>();
    if (!i) Fail(n, key + " must be an integer, not " + TypeName(n));
    return *i;
  }

  bool Bool(const toml::node& n, const std::string& key) const {
    auto b = n.value_exact<bool>();
    if (!b) Fail(n, key + " must be true or false, not " + TypeName(n));
    return *b;
  }

  std::string String(const toml::node& n, const std::string& key) const {
    auto s = n.value_exact<std::string>();
    if (!s) Fail(n, key + " must be a string, not " + TypeName(n));
    return *s;
  }

  Eigen::Vector3d Point(const toml::node& n, const std::string& key) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) Fail(n, key + " must be an array of 3 numbers [x, y, z] (m)");
    Eigen::Vector3d p;
    const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      p[k] = Real(*a->get(static_cast<size_t>(k)), key + " " + axis[k], {-kMaxCoord, kMaxCoord});
    return p;
  }

  std::string ResolveCsv(const std::string& csv) const {
    if (csv.empty() || fs::path(csv).is_absolute()) return csv;
    const fs::path dir = fs::path(source_).parent_path();
    return dir.empty() ? csv : (dir / csv).string();
  }

  const std::string& Source() const { return source_; }

 private:
  static std::string TypeName(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a number";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::table:
        return "a table";
      default:
        return "a date or time";
    }
  }
  std::string source_;
};

PartnerMode ParseMode(const Reader& rd, const toml::node& n) {
  const std::string s = rd.String(n, "mode");
  for (PartnerMode m :
       {PartnerMode::kLead, PartnerMode::kFollow, PartnerMode::kAway, PartnerMode::kShove})
    if (s == ModeName(m)) return m;
  rd.Fail(n, "mode '" + s + "' is not one of lead, follow, away, shove");
}

PathKind ParseKind(const Reader& rd, const toml::node& n) {
  const std::string s = rd.String(n, "path");
  for (PathKind k : {PathKind::kCircle, PathKind::kEllipse, PathKind::kFigureEight,
                     PathKind::kTorsionLoop, PathKind::kCsv})
    if (s == PathKindName(k)) return k;
  rd.Fail(n, "path '" + s + "' is not one of circle, ellipse, figure-eight, torsion-loop, csv");
}

void ReadPartner(const Reader& rd, const toml::node& node, Scenario& s) {
  const toml::table* t = node.as_table();
  if (!t) rd.Fail(node, "partner must be a table [partner]");
  rd.CheckKeys(*t, kPartnerKeys, "[partner]");
  if (auto* n = t->get("push")) s.push = rd.Real(*n, "push", {0, 30});
  if (auto* n = t->get("recenter_gain")) s.recenter_gain = rd.Real(*n, "recenter_gain", {0, 1});
  if (auto* n = t->get("stance_stiffness"))
    s.stance_stiffness = rd.Real(*n, "stance_stiffness", {0, 1000});
  if (auto* n = t->get("delay")) s.delay = rd.Real(*n, "delay", {0, Scenario::kMaxDelay});
  if (auto* n = t->get("tremor")) s.tremor = rd.Real(*n, "tremor", {0, Scenario::kMaxTremor});
  if (auto* n = t->get("face")) s.stance.face = rd.Point(*n, "face");
  if (auto* n = t->get("shoulder")) s.stance.shoulder = rd.Point(*n, "shoulder");
}

void ReadSet(const Reader& rd, const toml::node& node, Scenario& s) {
  const toml::table* t = node.as_table();
  if (!t) rd.Fail(node, "set must be a table [set]");
  // toml++ keeps keys sorted: put them back in file order
  std::vector<std::pair<toml::source_position, std::pair<std::string, std::string>>> entries;
  for (auto&& [key, n] : *t) {
    const std::string name(key.str());
    std::string text;
    if (auto b = n.value_exact<bool>()) {
      text = *b ? "1" : "0";
    } else if (auto i = n.value_exact<int64_t>()) {
      text = std::to_string(*i);
    } else if (auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) rd.Fail(n, "set." + name + " must be a finite number");
      text = Num(*d);
    } else if (auto str = n.value_exact<std::string>()) {
      text = *str;
    } else {
      rd.Fail(n, "set." + name + " must be a number, a boolean or a string");
    }
    entries.push_back({key.source().begin, {name, text}});
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line
                                        : a.first.column < b.first.column;
  });
  for (auto& [pos, entry] : entries) {
    s.set.push_back(std::move(entry));
    s.set_lines.push_back(static_cast<int>(pos.line));
  }
}

// one [[segment]]; `prev_lead` is the last lead segment before it (or null); when it is not
// the previous segment, it ended at `lead_end`
Segment ReadSegment(const Reader& rd, const toml::table& t, int index, const Segment* prev,
                    const Segment* prev_lead, double lead_end) {
  Segment seg;
  seg.line = static_cast<int>(t.source().begin.line);
  const std::string name = "segment " + std::to_string(index + 1);
  for (auto&& [key, node] : t) {
    const std::string_view k = key.str();
    if (!Contains(kCommonKeys, k) && !Contains(kLeadKeys, k) && !Contains(kAwayKeys, k) &&
        !Contains(kShoveKeys, k))
      rd.Fail(static_cast<int>(key.source().begin.line),
              "unknown key '" + std::string(k) + "' in [[segment]] (allowed: " + Join(kCommonKeys) +
                  ", " + Join(kLeadKeys) + ", " + Join(kAwayKeys) + ", " + Join(kShoveKeys) + ")");
  }
  const toml::node* at = t.get("at");
  if (!at) rd.Fail(seg.line, name + " has no start time (at = seconds)");
  seg.at = rd.Real(*at, "at", {0, kMaxTime});
  if (!prev && seg.at != 0) rd.Fail(*at, "the first segment must start at 0, not " + Num(seg.at));
  if (prev && !(seg.at > prev->at))
    rd.Fail(*at, name + " starts at " + Num(seg.at) + " s, not after segment " +
                     std::to_string(index) + " (at " + Num(prev->at) +
                     " s): segments must be in time order");
  const toml::node* mode = t.get("mode");
  if (!mode) rd.Fail(seg.line, name + " has no mode (lead, follow, away or shove)");
  seg.mode = ParseMode(rd, *mode);
  const std::string mode_name(ModeName(seg.mode));

  // keys that do nothing for this mode are errors
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    const int line = static_cast<int>(key.source().begin.line);
    if (Contains(kLeadKeys, k) && seg.mode != PartnerMode::kLead)
      rd.Fail(line,
              k + " is a path key: only lead segments have a path, and this one is " + mode_name);
    if (Contains(kAwayKeys, k) && seg.mode != PartnerMode::kAway)
      rd.Fail(line, k + " is for away segments only, not " + mode_name);
    if (Contains(kShoveKeys, k) && seg.mode != PartnerMode::kShove)
      rd.Fail(line, k + " is for shove segments only, not " + mode_name);
    if (k == "push" && seg.mode == PartnerMode::kAway)
      rd.Fail(line, "push does nothing in an away segment (the hand is off the palm)");
    if (k == "blend" && seg.mode == PartnerMode::kShove)
      rd.Fail(line, "a shove starts at once: blend is not allowed in a shove segment");
  }
  if (auto* n = t.get("blend")) seg.blend = rd.Real(*n, "blend", {0, 30});
  if (seg.mode == PartnerMode::kShove) seg.blend = 0;
  if (auto* n = t.get("push")) seg.push = rd.Real(*n, "push", {0, 30});
  if (auto* n = t.get("away_distance")) seg.away_distance = rd.Real(*n, "away_distance", {0, 1});
  if (auto* n = t.get("shove_distance")) seg.shove_distance = rd.Real(*n, "shove_distance", {0, 1});
  if (auto* n = t.get("shove_seconds"))
    seg.shove_seconds = rd.Real(*n, "shove_seconds", {0, 30, true});
  if (seg.mode != PartnerMode::kLead) return seg;

  // the path: the previous lead segment's, its centre where that segment left it
  PathSpec& p = seg.path;
  if (prev_lead) {
    p = prev_lead->path;
    p.center = prev_lead->CenterAt(prev_lead == prev ? seg.at : lead_end);
  }
  if (auto* n = t.get("path")) p.kind = ParseKind(rd, *n);
  const std::string kind_name(PathKindName(p.kind));
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    const int line = static_cast<int>(key.source().begin.line);
    if (Contains(kCsvOnlyKeys, k) && p.kind != PathKind::kCsv)
      rd.Fail(line, k + " is for path = \"csv\" only, not " + kind_name);
    if (k == "height" && p.kind != PathKind::kTorsionLoop)
      rd.Fail(line, "height is for path = \"torsion-loop\" only, not " + kind_name);
    if (k == "radius_y" && p.kind != PathKind::kEllipse)
      rd.Fail(line, "radius_y is for path = \"ellipse\" only, not " + kind_name);
    if (k == "tilt" && p.kind == PathKind::kCsv)
      rd.Fail(line, "tilt does nothing for a recording (tilt the recording itself)");
    if ((k == "radius" || k == "period") && p.kind == PathKind::kCsv)
      rd.Fail(line, k + " does nothing for a recording (use scale and time_scale)");
  }
  if (auto* n = t.get("center")) p.center = rd.Point(*n, "center");
  if (auto* n = t.get("radius")) p.radius = rd.Real(*n, "radius", {0, 0.5, true});
  if (auto* n = t.get("height")) p.height = rd.Real(*n, "height", {0, 0.5});
  if (auto* n = t.get("radius_y")) p.radius_y = rd.Real(*n, "radius_y", {0, 0.5, true});
  if (auto* n = t.get("tilt")) p.tilt = rd.Real(*n, "tilt", {-kMaxTilt, kMaxTilt});
  if (auto* n = t.get("period")) p.period = rd.Real(*n, "period", {0.5, 600});
  if (auto* n = t.get("speed")) p.speed = rd.Real(*n, "speed", {0, 10, true});
  if (auto* n = t.get("direction")) {
    const int64_t d = rd.Integer(*n, "direction");
    if (d != 1 && d != -1) rd.Fail(*n, "direction = " + std::to_string(d) + " must be 1 or -1");
    p.direction = static_cast<int>(d);
  }
  if (auto* n = t.get("csv")) p.csv = rd.ResolveCsv(rd.String(*n, "csv"));
  if (auto* n = t.get("recenter")) p.recenter = rd.Bool(*n, "recenter");
  if (auto* n = t.get("scale")) p.scale = rd.Real(*n, "scale", {0, 1000, true});
  if (auto* n = t.get("time_scale")) p.time_scale = rd.Real(*n, "time_scale", {0, 100, true});
  if (auto* n = t.get("loop")) p.loop = rd.Bool(*n, "loop");
  const toml::node* drift_to = t.get("drift_to");
  const toml::node* drift_seconds = t.get("drift_seconds");
  if (drift_to && !drift_seconds)
    rd.Fail(*drift_to, "drift_to needs drift_seconds (how long the drift takes)");
  if (drift_seconds && !drift_to)
    rd.Fail(*drift_seconds, "drift_seconds needs drift_to (where the centre drifts)");
  if (drift_to) {
    seg.drift_to = rd.Point(*drift_to, "drift_to");
    seg.drift_seconds = rd.Real(*drift_seconds, "drift_seconds", {0, kMaxTime, true});
  }
  return seg;
}

}  // namespace

std::string_view ModeName(PartnerMode mode) {
  switch (mode) {
    case PartnerMode::kLead:
      return "lead";
    case PartnerMode::kFollow:
      return "follow";
    case PartnerMode::kAway:
      return "away";
    case PartnerMode::kShove:
      return "shove";
  }
  return "?";
}

std::string_view PathKindName(PathKind kind) {
  switch (kind) {
    case PathKind::kCircle:
      return "circle";
    case PathKind::kEllipse:
      return "ellipse";
    case PathKind::kFigureEight:
      return "figure-eight";
    case PathKind::kTorsionLoop:
      return "torsion-loop";
    case PathKind::kCsv:
      return "csv";
  }
  return "?";
}

Eigen::Vector3d Segment::CenterAt(double t) const {
  if (!drift_to || !(drift_seconds > 0)) return path.center;
  const double f = std::clamp((t - at) / drift_seconds, 0.0, 1.0);
  return path.center + f * (*drift_to - path.center);
}

bool Scenario::NeedsCsv() const {
  for (const auto& s : segments)
    if (s.mode == PartnerMode::kLead && s.path.kind == PathKind::kCsv && s.path.csv.empty())
      return true;
  return false;
}

int Scenario::SegmentAt(double t) const {
  const auto it = std::upper_bound(segments.begin(), segments.end(), t,
                                   [](double v, const Segment& s) { return v < s.at; });
  return std::max(0, static_cast<int>(it - segments.begin()) - 1);
}

double Scenario::PushOf(int i) const {
  const double p = segments.at(static_cast<size_t>(i)).push;
  return p < 0 ? push : p;
}

Scenario ParseScenario(const std::string& text, const std::string& source) {
  const Reader rd(source);
  toml::table tbl;
  try {
    io::CheckTomlNesting(text, source);
  } catch (const io::InputError& e) {
    throw ScenarioError(e.what());
  }
  try {
    tbl = toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& err) {
    rd.Fail(static_cast<int>(err.source().begin.line), std::string(err.description()));
  }
  rd.CheckKeys(tbl, kTopKeys, "the top level");
  Scenario s;
  s.source = source;
  s.name = fs::path(source).stem().string();
  if (auto* n = tbl.get("name")) {
    s.name = rd.String(*n, "name");
    if (s.name.empty()) rd.Fail(*n, "name must not be empty");
  }
  if (auto* n = tbl.get("description")) s.description = rd.String(*n, "description");
  if (auto* n = tbl.get("seconds")) s.seconds = rd.Real(*n, "seconds", {0, kMaxTime, true});
  if (auto* n = tbl.get("seed")) {
    const int64_t seed = rd.Integer(*n, "seed");
    if (seed < 0) rd.Fail(*n, "seed = " + std::to_string(seed) + " must not be negative");
    s.seed = static_cast<uint64_t>(seed);
  }
  if (auto* n = tbl.get("partner")) ReadPartner(rd, *n, s);
  if (auto* n = tbl.get("set")) ReadSet(rd, *n, s);
  const toml::node* segs = tbl.get("segment");
  if (!segs) rd.Fail(0, "no [[segment]]: a scenario needs at least one");
  const toml::array* arr = segs->as_array();
  if (!arr) rd.Fail(*segs, "segment must be an array of tables: write [[segment]]");
  if (arr->empty()) rd.Fail(*segs, "no [[segment]]: a scenario needs at least one");
  int prev_lead = -1;
  for (size_t i = 0; i < arr->size(); ++i) {
    const toml::node& node = *arr->get(i);
    const toml::table* t = node.as_table();
    if (!t) rd.Fail(node, "each segment must be a table: write [[segment]]");
    const int index = static_cast<int>(i);
    const Segment* lead = prev_lead >= 0 ? &s.segments[static_cast<size_t>(prev_lead)] : nullptr;
    // the last lead ended where the segment after it began
    const size_t after = static_cast<size_t>(prev_lead + 1);
    const double lead_end = after < s.segments.size() ? s.segments[after].at : 0;
    s.segments.push_back(
        ReadSegment(rd, *t, index, i ? &s.segments.back() : nullptr, lead, lead_end));
    if (s.segments.back().mode == PartnerMode::kLead) prev_lead = index;
  }
  return s;
}

Scenario LoadScenario(const std::string& path) {
  std::string text;
  try {
    text = io::ReadInputFile(path, io::kMaxTomlBytes, "scenario file");
  } catch (const io::InputError& e) {
    throw ScenarioError(e.what());
  }
  return ParseScenario(text, path);
}

std::string ResolveScenario(const std::string& name_or_path, const std::string& scenarios_dir) {
  std::error_code ec;
  if (name_or_path.ends_with(".toml") || fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const fs::path candidate = fs::path(scenarios_dir) / (name_or_path + ".toml");
  if (fs::is_regular_file(candidate, ec)) return candidate.string();
  std::string known;
  for (const auto& n : ScenarioNames(scenarios_dir)) known += (known.empty() ? "" : ", ") + n;
  throw ScenarioError("unknown scenario '" + name_or_path + "' (" + scenarios_dir + " has " +
                      (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> ScenarioNames(const std::string& scenarios_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(scenarios_dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".toml" && it->is_regular_file(ec))
      names.push_back(it->path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace sticky::scenarios
