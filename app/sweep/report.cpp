#include "sticky/sweep/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sticky::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// a learn summary's field under its column name
nlohmann::json LearnField(const nlohmann::json& s, const std::string& c) {
  auto at = [&](const char* a, const std::string& b) -> nlohmann::json {
    return s.contains(a) && s[a].is_object() && s[a].contains(b) ? s[a][b] : nlohmann::json();
  };
  if (c.rfind("error_m_", 0) == 0) return at("error_m", c.substr(8));
  if (c.rfind("us_per_sample_", 0) == 0) return at("us_per_sample", c.substr(14));
  if (c.rfind("generated_", 0) == 0) return at("generated", c.substr(10));
  return s.contains(c) ? s[c] : nlohmann::json();
}

// a cell as a number: NaN when empty or not one
double Number(const std::string& s) {
  if (s == "true") return 1;
  if (s == "false") return 0;
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? v : kNaN;
}

std::string Format(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  const double a = std::fabs(v);
  if (a != 0 && (a < 0.01 || a >= 1e5))
    std::snprintf(b, sizeof b, "%.3g", v);
  else
    std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// a cell of a markdown table: its bars escaped
std::string Escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

size_t Column(const Table& t, const std::string& name) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), name);
  return it == t.columns.end() ? std::string::npos : static_cast<size_t>(it - t.columns.begin());
}

// the rows of each grid point (its values), in plan order
struct Point {
  std::vector<std::string> values;
  std::vector<size_t> rows;
};

std::vector<Point> Points(const Spec& spec, const Table& t) {
  std::vector<Point> points;
  std::map<std::vector<std::string>, size_t> at;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    std::vector<std::string> v(t.rows[r].begin() + 2, t.rows[r].begin() + 2 + spec.grids.size());
    const auto [it, fresh] = at.emplace(v, points.size());
    if (fresh) points.push_back({v, {}});
    points[it->second].rows.push_back(r);
  }
  return points;
}

struct Stats {
  double mean = kNaN, lo = kNaN, hi = kNaN;
  int n = 0;
};

// over the point's successful runs
Stats Over(const Table& t, const Point& p, size_t col) {
  Stats s;
  const size_t status = Column(t, "status");
  double sum = 0;
  for (const size_t r : p.rows) {
    if (t.rows[r][status] != "ok") continue;
    const double v = Number(t.rows[r][col]);
    if (!std::isfinite(v)) continue;
    sum += v;
    s.lo = s.n == 0 ? v : std::min(s.lo, v);
    s.hi = s.n == 0 ? v : std::max(s.hi, v);
    ++s.n;
  }
  if (s.n > 0) s.mean = sum / s.n;
  return s;
}

}  // namespace

Table ResultsTable(const Spec& spec, const std::vector<Run>& runs,
                   const std::vector<RunRecord>& records) {
  std::set<int> horizons;
  bool generated = false;
  for (const RunRecord& r : records) {
    if (!r.ok) continue;
    if (r.summary.contains("error_m") && r.summary["error_m"].is_object())
      for (const auto& [k, v] : r.summary["error_m"].items()) horizons.insert(std::atoi(k.c_str()));
    generated = generated || r.summary.contains("generated");
  }
  const std::vector<std::string> metrics =
      MetricColumns(spec.mode, std::vector<int>(horizons.begin(), horizons.end()),
                    generated || spec.generate > 0);
  Table t;
  t.columns = {"run", "seed"};
  for (const Grid& g : spec.grids) t.columns.push_back(g.name);
  t.columns.insert(t.columns.end(), metrics.begin(), metrics.end());
  t.columns.insert(t.columns.end(), {"status", "error"});
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    const RunRecord& rec = records[i];
    std::vector<std::string> row = {run.id, run.seed >= 0 ? std::to_string(run.seed) : ""};
    row.insert(row.end(), run.values.begin(), run.values.end());
    for (const std::string& m : metrics)
      row.push_back(!rec.ok ? ""
                    : spec.mode == Mode::kPlay
                        ? Cell(rec.summary.contains(m) ? rec.summary[m] : nlohmann::json())
                        : Cell(LearnField(rec.summary, m)));
    row.push_back(!rec.recorded ? "missing" : rec.ok ? "ok" : "failed");
    row.push_back(rec.error);
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string Csv(const Table& table) {
  std::string out;
  auto field = [&](const std::string& f) {
    if (f.find_first_of(",\"\r\n") == std::string::npos) {
      out += f;
      return;
    }
    out += '"';
    for (const char c : f) {
      if (c == '"') out += '"';
      out += c;
    }
    out += '"';
  };
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i) out += ',';
      field(cells[i]);
    }
    out += '\n';
  };
  line(table.columns);
  for (const auto& r : table.rows) line(r);
  return out;
}

std::vector<std::string> Metrics(const Spec& spec, const Table& table) {
  const size_t from = 2 + spec.grids.size();
  const size_t to = Column(table, "status");
  return std::vector<std::string>(table.columns.begin() + static_cast<long>(from),
                                  table.columns.begin() + static_cast<long>(to));
}

std::string SummaryMarkdown(const Spec& spec, const Table& table, const std::string& rank_by,
                            const std::vector<std::string>& charts) {
  const std::vector<std::string> metrics = Metrics(spec, table);
  CheckMetric(rank_by, metrics);
  const size_t rank_col = Column(table, rank_by);
  std::vector<Point> points = Points(spec, table);
  const int better = Better(rank_by);
  std::vector<Stats> rank(points.size());
  for (size_t i = 0; i < points.size(); ++i) rank[i] = Over(table, points[i], rank_col);
  std::vector<size_t> order(points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  // best first, the points whose every run succeeded before the others (a failed seed must
  // not flatter its point's mean); ties keep plan order
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const bool whole_a = rank[a].n == static_cast<int>(points[a].rows.size());
    const bool whole_b = rank[b].n == static_cast<int>(points[b].rows.size());
    if (whole_a != whole_b) return whole_a;
    const double x = rank[a].mean, y = rank[b].mean;
    if (std::isnan(x) || std::isnan(y)) return !std::isnan(x) && std::isnan(y);
    return better < 0 ? x < y : x > y;
  });

  std::ostringstream md;
  const size_t status = Column(table, "status");
  size_t ok = 0, failed = 0;
  for (const auto& r : table.rows) (r[status] == "ok" ? ok : failed) += r[status] != "missing";
  md << "# Sweep: " << (spec.mode == Mode::kPlay ? "play " + spec.scenario : "learn " + spec.input)
     << "\n\n";
  md << "- runs: " << table.rows.size() << " (" << ok << " ok, " << failed << " failed)\n";
  if (spec.mode == Mode::kPlay)
    md << "- seconds: " << (spec.seconds > 0 ? Format(spec.seconds) : "the scenario's") << "\n";
  if (!spec.seeds.empty()) {
    md << "- seeds:";
    for (const auto s : spec.seeds) md << " " << s;
    md << "\n";
  }
  for (const Grid& g : spec.grids) {
    md << "- grid " << g.name << ":";
    for (const auto& v : g.values) md << " " << v;
    md << "\n";
  }
  for (const auto& s : spec.sets) md << "- set " << s << "\n";
  md << "\nRanked by the mean of `" << rank_by << "` over the seeds ("
     << (better > 0 ? "higher" : "lower") << " is better); [lowest, highest] over the seeds; "
     << "the other columns are means.\n\n";
  md << "| rank |";
  for (const Grid& g : spec.grids) md << " " << g.name << " |";
  md << " " << rank_by << " | runs ok |";
  for (const auto& m : metrics)
    if (m != rank_by) md << " " << m << " |";
  md << "\n|---|";
  for (size_t k = 0; k < spec.grids.size() + 2; ++k) md << "---|";
  for (const auto& m : metrics)
    if (m != rank_by) md << "---|";
  md << "\n";
  for (size_t k = 0; k < order.size(); ++k) {
    const Point& p = points[order[k]];
    const Stats& s = rank[order[k]];
    md << "| " << k + 1 << " |";
    for (const auto& v : p.values) md << " " << Escaped(v) << " |";
    md << " " << Format(s.mean);
    if (s.n > 1) md << " [" << Format(s.lo) << ", " << Format(s.hi) << "]";
    md << " | " << s.n << "/" << p.rows.size() << " |";
    for (const auto& m : metrics)
      if (m != rank_by) md << " " << Format(Over(table, p, Column(table, m)).mean) << " |";
    md << "\n";
  }
  if (failed > 0) {
    md << "\n## Failed runs\n\n| run | error |\n|---|---|\n";
    const size_t err = Column(table, "error");
    for (const auto& r : table.rows)
      if (r[status] == "failed") md << "| " << r[0] << " | " << Escaped(r[err]) << " |\n";
  }
  if (!charts.empty()) {
    md << "\n## Charts\n\n";
    for (const auto& c : charts) md << "![" << c << "](" << c << ")\n";
  }
  return md.str();
}

std::vector<Chart> Charts(const Spec& spec, const Table& table) {
  std::vector<Chart> out;
  if (spec.grids.empty()) return out;
  const std::vector<Point> points = Points(spec, table);
  for (const std::string& metric : Metrics(spec, table)) {
    const size_t col = Column(table, metric);
    for (size_t g = 0; g < spec.grids.size(); ++g) {
      Chart c;
      c.metric = metric;
      c.parameter = spec.grids[g].name;
      c.x_labels = spec.grids[g].values;
      bool numeric = true;
      for (const auto& v : c.x_labels) numeric = numeric && std::isfinite(Number(v));
      for (size_t i = 0; i < c.x_labels.size(); ++i)
        c.x.push_back(numeric ? Number(c.x_labels[i]) : static_cast<double>(i));
      // one series per combination of the other grids' values, in plan order
      std::map<std::vector<std::string>, size_t> series_of;
      for (const Point& p : points) {
        std::vector<std::string> others;
        std::string label;
        for (size_t k = 0; k < spec.grids.size(); ++k) {
          if (k == g) continue;
          others.push_back(p.values[k]);
          label += (label.empty() ? "" : ", ") + spec.grids[k].name + "=" + p.values[k];
        }
        const auto [it, fresh] = series_of.emplace(others, c.series.size());
        if (fresh) {
          Chart::Series s;
          s.label = label;
          s.mean.assign(c.x.size(), kNaN);
          s.lo = s.hi = s.mean;
          c.series.push_back(std::move(s));
        }
        Chart::Series& s = c.series[it->second];
        const size_t xi = static_cast<size_t>(
            std::find(c.x_labels.begin(), c.x_labels.end(), p.values[g]) - c.x_labels.begin());
        const Stats st = Over(table, p, col);
        s.mean[xi] = st.mean;
        s.lo[xi] = st.lo;
        s.hi[xi] = st.hi;
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace sticky::sweep
