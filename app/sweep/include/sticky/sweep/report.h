// A sweep's results: results.csv (one row per run, in plan order), summary.md (the grid points
// ranked by a metric) and the data of its charts (each metric against each grid parameter).
#pragma once

#include <string>
#include <vector>

#include "sticky/sweep/plan.h"
#include "sticky/sweep/runner.h"

namespace sticky::sweep {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

/// One row per run: run, seed, one column per grid, the summary's fields (MetricColumns),
/// then status (ok, failed) and error. Numbers are written as the summary has them.
Table ResultsTable(const Spec& spec, const std::vector<Run>& runs,
                   const std::vector<RunRecord>& records);

/// The table as CSV (RFC 4180: a field with a comma, a quote or a line break quoted).
std::string Csv(const Table& table);

/// The metric columns of a table (those after the grid columns, before status).
std::vector<std::string> Metrics(const Spec& spec, const Table& table);

/// summary.md: the plan, then the grid points ranked by `rank_by` (the mean over the seeds,
/// best first), each with its spread and the other metrics' means; `charts` are the PNG
/// files' names to list. Throws core::ArgumentError for a metric the table lacks.
std::string SummaryMarkdown(const Spec& spec, const Table& table, const std::string& rank_by,
                            const std::vector<std::string>& charts);

/// One chart: a metric against one grid parameter, one series per combination of the other
/// grids' values, each point the mean over the seeds with their lowest and highest.
struct Chart {
  std::string metric, parameter;
  std::vector<std::string> x_labels;  ///< the parameter's values, in grid order
  std::vector<double> x;  ///< their positions (the values, or 0, 1, ... if not all numbers)
  struct Series {
    std::string label;                 ///< "gs=0.3, gd=0.5", or "" when there is one series
    std::vector<double> mean, lo, hi;  ///< per x; NaN where no run succeeded
  };
  std::vector<Series> series;
};

/// Every chart of the table: each metric against each grid parameter.
std::vector<Chart> Charts(const Spec& spec, const Table& table);

}  // namespace sticky::sweep
