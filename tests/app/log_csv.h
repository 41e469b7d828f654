// A log.csv read back (play's and the window's --log): the header's names and each row's
// cells as text, with numbers parsed whole or NaN.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sticky::testing {

inline std::vector<std::string> SplitLogRow(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// The number in s, all of it, or NaN.
inline double NumberOrNaN(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return (!s.empty() && end == s.c_str() + s.size()) ? v : std::nan("");
}

struct Log {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  size_t Col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<size_t>(it - header.begin());
  }
  double At(size_t row, const std::string& name) const { return NumberOrNaN(rows[row][Col(name)]); }
  const std::string& Word(size_t row, const std::string& name) const {
    return rows[row][Col(name)];
  }
};

inline Log ParseLog(const std::string& text) {
  Log log;
  std::stringstream ss(text);
  std::string line;
  if (std::getline(ss, line)) log.header = SplitLogRow(line);
  while (std::getline(ss, line)) log.rows.push_back(SplitLogRow(line));
  return log;
}

}  // namespace sticky::testing
