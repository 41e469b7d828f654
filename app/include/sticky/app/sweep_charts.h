// The sweep's charts as PNGs, drawn by the project's renderer (offscreen, EGL) as `render`
// draws Fig. 6: axes, one line per series, the seeds' spread as bars.
#pragma once

#include <string>
#include <vector>

#include "sticky/sweep/report.h"

namespace sticky::app {

/// Draws each chart into folder/METRIC-vs-PARAMETER.png; returns the files' names (relative
/// to folder's parent). Throws render::RenderError when there is no GL context to draw with.
std::vector<std::string> DrawSweepCharts(const std::vector<sweep::Chart>& charts,
                                         const std::string& folder);

}  // namespace sticky::app
