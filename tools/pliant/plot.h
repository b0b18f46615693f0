// plot.h — PNG plots: a Pareto sweep (length vs deformation, path classes labelled) and general
// x/y plots with points, lines and a legend (calibration scatter and per-waypoint plots).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pliant/core/image.h"
#include "pliant/planners/sweep.h"

namespace pliant::tools {

core::Image plot_pareto(const planners::SweepResult& sweep, const std::string& title);

/// @brief One data series of an x/y plot.
struct PlotSeries {
  std::string label;  ///< legend text, empty = not in the legend
  std::vector<double> x, y;
  std::array<std::uint8_t, 3> colour{0, 0, 0};
  bool line = false;  ///< join consecutive points
  int marker = 1;     ///< 0 none, 1 filled disc, 2 hollow square
};

/// @brief An x/y plot; axes start at 0 (or the smallest x when it is negative).
struct XYPlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

core::Image plot_xy(const XYPlot& plot);

}  // namespace pliant::tools
