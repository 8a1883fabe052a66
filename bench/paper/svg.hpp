#pragma once
// A small line chart written as SVG text, for the benchmark's figures: axes with round ticks,
// axis labels, a title, one polyline per series (broken where a value is missing), an optional
// shaded band per series (such as ± one standard error) and a legend.

#include <optional>
#include <string>
#include <vector>

namespace pipegrasp::cli::bench {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  ///< same size; a non-finite y leaves a gap
  /// Empty, or the same size as x: the band from y_low to y_high is shaded.
  std::vector<double> y_low, y_high;
  bool dashed = false;
  int colour = -1;  ///< index into the palette; −1: the series' position
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  /// Axis ranges; unset ends follow the data, widened to round tick values.
  std::optional<double> x_min, x_max, y_min, y_max;
  bool y_percent = false;  ///< y values are fractions, labelled as percentages
};

std::string render_svg(const LinePlot& plot);

}  // namespace pipegrasp::cli::bench
