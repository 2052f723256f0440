#include "dqlcs/app/figures/charts.hpp"

#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dqlcs::app {
namespace {

/// A tick step of 1, 2 or 5 × 10^k giving about `target` intervals over `span`.
double nice_step(double span, int target) {
  if (span <= 0.0) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  if (step >= 1.0) return fmt::format("{:.0f}", v);
  const int decimals = static_cast<int>(std::ceil(-std::log10(step)));
  return fmt::format("{:.{}f}", v, decimals);
}

/// The title's font size: 15 px, or smaller (down to 7 px) so that a long title (about 0.56 em a
/// character in a sans-serif face) fits in `width_px` rather than running off the canvas.
double title_font_px(const std::string& title, double width_px) {
  std::size_t chars = 0; // UTF-8: count the characters, not the bytes
  for (const unsigned char c : title) chars += (c & 0xC0) != 0x80 ? 1 : 0;
  const double fit = width_px / (0.56 * static_cast<double>(std::max<std::size_t>(chars, 1)));
  return std::clamp(std::floor(fit * 10.0) / 10.0, 7.0, 15.0); // to the tenth the SVG prints, rounded down
}

} // namespace

std::string line_chart(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<Series>& series, const std::vector<std::pair<double, std::string>>& dividers,
                       bool log_x, const std::vector<std::pair<double, std::string>>& levels) {
  // On a log axis every x is placed by its logarithm (x > 0), and ticks stand at 1, 2 and 5 × 10^k.
  const auto fx = [log_x](double x) { return log_x ? std::log10(x) : x; };
  // The legend sits right of the plot; a long series name widens the picture rather than being cut.
  std::size_t longest = 0;
  for (const auto& s : series) longest = std::max(longest, s.name.size());
  const double right = std::max(190.0, 50.0 + 7.0 * static_cast<double>(longest));
  const double h = 420, left = 70, top = 40, bottom = 55, w = 530 + right;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool any = false;
  const auto extend = [&](double x, double y) {
    if (!any) {
      x0 = x1 = x;
      y0 = y1 = y;
      any = true;
    }
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const double x = fx(s.points[i].first);
      extend(x, s.points[i].second);
      if (i < s.band.size()) {
        extend(x, s.band[i].first);
        extend(x, s.band[i].second);
      }
    }
  for (const auto& [y, label] : levels) {
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  y0 = std::min(y0, 0.0);
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double xs = nice_step(x1 - x0, 8), ys = nice_step(y1 - y0, 6);
  const double highest = y1;
  // x ticks, as (position on the axis, label).
  std::vector<std::pair<double, std::string>> x_ticks;
  if (log_x) {
    const double pad = 0.04 * (x1 - x0);
    x0 -= pad;
    x1 += pad;
    for (int k = static_cast<int>(std::floor(x0)); k <= static_cast<int>(std::ceil(x1)); ++k)
      for (const double mant : {1.0, 2.0, 5.0}) {
        const double v = mant * std::pow(10.0, k);
        if (std::log10(v) >= x0 && std::log10(v) <= x1) x_ticks.emplace_back(std::log10(v), fmt::format("{:g}", v));
      }
  } else {
    x0 = std::floor(x0 / xs) * xs;
    x1 = std::ceil(x1 / xs) * xs;
    for (double x = x0; x <= x1 + xs / 2; x += xs) x_ticks.emplace_back(x, tick_label(x, xs));
  }
  y1 = std::ceil(y1 / ys) * ys;
  if (y1 - highest < 0.03 * (y1 - y0)) y1 += ys; // a value at the top tick would lie on the frame
  const double pw = w - left - right, ph = h - top - bottom;
  auto pxl = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; }; // from an axis position
  auto px = [&](double x) { return pxl(fx(x)); };                        // from a data value
  auto py = [&](double y) { return top + ph - (y - y0) / (y1 - y0) * ph; };

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"12\" y=\"22\" font-size=\"{2:.1f}\">{3}</text>\n",
      w, h, title_font_px(title, w - 24), xml_escape(title));
  for (const auto& [x, label] : x_ticks)
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4}</text>\n",
                       pxl(x), top, top + ph, top + ph + 16, label);
  for (double y = y0; y <= y1 + ys / 2; y += ys)
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                       left, py(y), left + pw, left - 6, py(y) + 4, tick_label(y, ys));
  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n", left, top,
                     pw, ph);
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, h - 12,
                     xml_escape(x_label));
  svg += fmt::format(
      "<text x=\"18\" y=\"{0:.1f}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {0:.1f})\">{1}</text>\n",
      top + ph / 2, xml_escape(y_label));
  // Divider labels go on the first row where they do not run into an earlier label (about 7 px a character).
  std::vector<double> row_end;
  for (const auto& [x, label] : dividers) {
    const double start = px(x) + 4;
    std::size_t row = 0;
    while (row < row_end.size() && start < row_end[row]) ++row;
    if (row == row_end.size()) row_end.push_back(0.0);
    row_end[row] = start + 7.0 * static_cast<double>(label.size()) + 6;
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>"
        "<text x=\"{3:.1f}\" y=\"{4:.1f}\" fill=\"#555\">{5}</text>\n",
        px(x), top, top + ph, start, top + 12 + 14 * static_cast<double>(row), xml_escape(label));
  }
  for (const auto& [y, label] : levels)
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#888\" "
                       "stroke-dasharray=\"6 3\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\" "
                       "fill=\"#555\">{5}</text>\n",
                       left, py(y), left + pw, left + pw - 4, py(y) - 4, xml_escape(label));
  for (const Series& s : series) {
    if (s.band.size() != s.points.size() || s.points.size() < 2) continue;
    svg += "<polygon fill=\"" + s.color + "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
    for (std::size_t k = 0; k < s.points.size(); ++k)
      svg += fmt::format("{:.1f},{:.1f} ", px(s.points[k].first), py(s.band[k].second));
    for (std::size_t k = s.points.size(); k-- > 0;)
      svg += fmt::format("{:.1f},{:.1f} ", px(s.points[k].first), py(s.band[k].first));
    svg += "\"/>\n";
  }
  std::size_t entry = 0; // the legend's rows so far
  for (const Series& s : series) {
    if (!s.id.empty()) {
      svg += fmt::format("<g data-series=\"{}\" data-y=\"", xml_escape(s.id));
      for (std::size_t k = 0; k < s.points.size(); ++k)
        svg += fmt::format("{}{}", k == 0 ? "" : " ", s.points[k].second);
      svg += "\">\n";
    }
    if (s.line && s.points.size() > 1) {
      svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}{} points=\"", s.color, s.width,
                         s.dashed ? " stroke-dasharray=\"5 3\"" : "",
                         s.opacity < 1.0 ? fmt::format(" stroke-opacity=\"{}\"", s.opacity) : "");
      for (const auto& [x, y] : s.points) svg += fmt::format("{:.1f},{:.1f} ", px(x), py(y));
      svg += "\"/>\n";
    }
    if (s.markers)
      for (const auto& [x, y] : s.points)
        svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.6\" fill=\"{}\"/>\n", px(x), py(y), s.color);
    if (!s.id.empty()) svg += "</g>\n";
    // The legend's swatch is what the plot draws: a line, a band behind it, or a dot.
    if (s.name.empty()) continue;
    const double ly = top + 14 + 20.0 * static_cast<double>(entry++);
    if (!s.band.empty())
      svg +=
          fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"20\" height=\"10\" fill=\"{}\" fill-opacity=\"0.18\"/>",
                      left + pw + 12, ly - 5, s.color);
    if (s.line)
      svg += fmt::format(
          "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>",
          left + pw + 12, ly, left + pw + 32, s.color,
          s.opacity < 1.0 ? fmt::format(" stroke-opacity=\"{}\"", s.opacity) : "");
    if (s.markers)
      svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.2\" fill=\"{}\"/>", left + pw + 22, ly, s.color);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", left + pw + 38, ly + 4, xml_escape(s.name));
  }
  return svg + "</svg>\n";
}

std::string stack_charts(const std::vector<std::string>& charts) {
  const int w = 720, h = 420;
  std::string out =
      fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n",
                  w, h * static_cast<int>(charts.size()));
  for (std::size_t i = 0; i < charts.size(); ++i) {
    // Each chart is a complete <svg> element: nest it at its offset.
    std::string c = charts[i];
    const auto p = c.find("<svg ");
    if (p != std::string::npos) c.insert(p + 5, fmt::format("y=\"{}\" ", h * static_cast<int>(i)));
    out += c;
  }
  return out + "</svg>\n";
}

} // namespace dqlcs::app
