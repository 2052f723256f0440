#pragma once
// Small, dependency-free SVG charts for the output directory: a picture of a learning curve or a
// what-if sweep that opens in any browser. Deterministic text (fixed number formats).
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::app {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points; ///< (x, y), drawn in order
  std::string color = "#1f77b4";
  bool line = true;     ///< join the points
  bool markers = false; ///< a dot at each point
  /// When not empty: (low, high) at each point's x, drawn as a translucent band (e.g. the IQR).
  std::vector<std::pair<double, double>> band = {};
  double width = 1.6; ///< line width, px
  /// When set, the line carries data-series="id" and its exact y values in data-y, so a script
  /// (or a test) can read the numbers a figure shows.
  std::string id = {};
  bool dashed = false;
  double opacity = 1.0; ///< the line's
};

/// A line chart with axes, "nice" ticks, axis labels and a legend (a series without a name has
/// no entry); `dividers` are labelled vertical lines at the given x (e.g. where a session begins),
/// `levels` labelled horizontal ones at the given y (e.g. the cycle cap). The y axis always
/// reaches past the highest value, so that nothing drawn lies on the frame. With `log_x` the x
/// axis is logarithmic (every x must then be > 0).
std::string line_chart(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<Series>& series,
                       const std::vector<std::pair<double, std::string>>& dividers = {}, bool log_x = false,
                       const std::vector<std::pair<double, std::string>>& levels = {});

/// Several charts of line_chart's size in one SVG document, one above the other.
std::string stack_charts(const std::vector<std::string>& charts);

} // namespace dqlcs::app
