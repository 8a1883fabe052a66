#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace pipegrasp::cli::bench {
namespace {

// Okabe–Ito colour-blind-safe colours (its yellow, faint on white, replaced by brown), then greys.
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                "#56B4E9", "#000000", "#8C564B", "#666666", "#999999"};

constexpr double kWidth = 720, kHeight = 440;
constexpr double kLeft = 72, kRight = 190, kTop = 44, kBottom = 58;

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

const char* colour_of(const PlotSeries& s, std::size_t position) {
  const std::size_t index = s.colour >= 0 ? static_cast<std::size_t>(s.colour) : position;
  return kColours[index % (sizeof kColours / sizeof kColours[0])];
}

std::string coordinate(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::string tick_label(double v, bool percent) {
  char text[32];
  if (percent)
    std::snprintf(text, sizeof text, "%g%%", std::round(v * 1000) / 10);
  else
    std::snprintf(text, sizeof text, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return text;
}

struct Axis {
  double lo = 0, hi = 1, step = 1;
};

// Round tick spacing (1, 2 or 5 × 10^k) giving about `target` intervals; the range is widened
// to whole steps unless an end is fixed.
Axis nice_axis(double lo, double hi, std::optional<double> fixed_lo, std::optional<double> fixed_hi, int target = 6) {
  if (fixed_lo) lo = *fixed_lo;
  if (fixed_hi) hi = *fixed_hi;
  if (!(hi > lo)) {
    const double pad = std::abs(lo) > 0 ? 0.05 * std::abs(lo) : 1.0;
    if (!fixed_lo) lo -= pad;
    if (!fixed_hi) hi += pad;
    if (!(hi > lo)) hi = lo + 1;
  }
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * magnitude;
  Axis axis{lo, hi, step};
  if (!fixed_lo) axis.lo = std::floor(lo / step + 1e-9) * step;
  if (!fixed_hi) axis.hi = std::ceil(hi / step - 1e-9) * step;
  return axis;
}

}  // namespace

std::string render_svg(const LinePlot& plot) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
      if (!s.y_low.empty() && std::isfinite(s.y_low[i]) && std::isfinite(s.y_high[i])) {
        y_lo = std::min(y_lo, s.y_low[i]);
        y_hi = std::max(y_hi, s.y_high[i]);
      }
    }
  }
  if (!std::isfinite(x_lo)) {  // no data: an empty frame
    x_lo = y_lo = 0;
    x_hi = y_hi = 1;
  }
  const Axis xa = nice_axis(x_lo, x_hi, plot.x_min, plot.x_max);
  const Axis ya = nice_axis(y_lo, y_hi, plot.y_min, plot.y_max);
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + (x - xa.lo) / (xa.hi - xa.lo) * plot_w; };
  auto py = [&](double y) { return kTop + plot_h - (y - ya.lo) / (ya.hi - ya.lo) * plot_h; };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << coordinate(kLeft + plot_w / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">"
      << escape(plot.title) << "</text>\n";

  // Grid lines and tick labels.
  svg << "<g stroke=\"#e0e0e0\" stroke-width=\"1\">\n";
  for (double v = xa.lo; v <= xa.hi + 1e-9 * xa.step; v += xa.step) {
    svg << "<line x1=\"" << coordinate(px(v)) << "\" y1=\"" << coordinate(kTop) << "\" x2=\"" << coordinate(px(v))
        << "\" y2=\"" << coordinate(kTop + plot_h) << "\"/>\n";
  }
  for (double v = ya.lo; v <= ya.hi + 1e-9 * ya.step; v += ya.step) {
    svg << "<line x1=\"" << coordinate(kLeft) << "\" y1=\"" << coordinate(py(v)) << "\" x2=\""
        << coordinate(kLeft + plot_w) << "\" y2=\"" << coordinate(py(v)) << "\"/>\n";
  }
  svg << "</g>\n<g fill=\"#333\">\n";
  for (double v = xa.lo; v <= xa.hi + 1e-9 * xa.step; v += xa.step) {
    svg << "<text x=\"" << coordinate(px(v)) << "\" y=\"" << coordinate(kTop + plot_h + 16)
        << "\" text-anchor=\"middle\">" << tick_label(v, false) << "</text>\n";
  }
  for (double v = ya.lo; v <= ya.hi + 1e-9 * ya.step; v += ya.step) {
    svg << "<text x=\"" << coordinate(kLeft - 6) << "\" y=\"" << coordinate(py(v) + 4) << "\" text-anchor=\"end\">"
        << tick_label(v, plot.y_percent) << "</text>\n";
  }
  svg << "</g>\n";
  svg << "<rect x=\"" << coordinate(kLeft) << "\" y=\"" << coordinate(kTop) << "\" width=\"" << coordinate(plot_w)
      << "\" height=\"" << coordinate(plot_h) << "\" fill=\"none\" stroke=\"#333\"/>\n";
  svg << "<text x=\"" << coordinate(kLeft + plot_w / 2) << "\" y=\"" << coordinate(kHeight - 16)
      << "\" text-anchor=\"middle\">" << escape(plot.x_label) << "</text>\n";
  svg << "<text transform=\"translate(18 " << coordinate(kTop + plot_h / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
      << escape(plot.y_label) << "</text>\n";

  // Series: bands first, so that every line stays visible.
  svg << "<defs><clipPath id=\"plot-area\"><rect x=\"" << coordinate(kLeft) << "\" y=\"" << coordinate(kTop)
      << "\" width=\"" << coordinate(plot_w) << "\" height=\"" << coordinate(plot_h)
      << "\"/></clipPath></defs>\n<g clip-path=\"url(#plot-area)\">\n";
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    if (s.y_low.empty()) continue;
    // One polygon per run of points with a finite band.
    for (std::size_t begin = 0; begin < s.x.size();) {
      std::size_t end = begin;
      while (end < s.x.size() && std::isfinite(s.y_low[end]) && std::isfinite(s.y_high[end])) ++end;
      if (end > begin) {
        svg << "<polygon fill=\"" << colour_of(s, k) << "\" fill-opacity=\"0.15\" stroke=\"none\" points=\"";
        for (std::size_t i = begin; i < end; ++i)
          svg << coordinate(px(s.x[i])) << ',' << coordinate(py(s.y_high[i])) << ' ';
        for (std::size_t i = end; i-- > begin;)
          svg << coordinate(px(s.x[i])) << ',' << coordinate(py(s.y_low[i])) << ' ';
        svg << "\"/>\n";
      }
      begin = end + 1;
    }
  }
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    for (std::size_t begin = 0; begin < s.x.size();) {
      std::size_t end = begin;
      while (end < s.x.size() && std::isfinite(s.y[end])) ++end;
      if (end > begin) {
        svg << "<polyline fill=\"none\" stroke=\"" << colour_of(s, k) << "\" stroke-width=\"2\""
            << (s.dashed ? " stroke-dasharray=\"6 3\"" : "") << " points=\"";
        for (std::size_t i = begin; i < end; ++i) svg << coordinate(px(s.x[i])) << ',' << coordinate(py(s.y[i])) << ' ';
        svg << "\"/>\n";
      }
      begin = end + 1;
    }
  }
  svg << "</g>\n";

  // Legend to the right of the plot.
  const double legend_x = kLeft + plot_w + 14;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const double y = kTop + 8 + 20.0 * static_cast<double>(k);
    svg << "<line x1=\"" << coordinate(legend_x) << "\" y1=\"" << coordinate(y) << "\" x2=\""
        << coordinate(legend_x + 24) << "\" y2=\"" << coordinate(y) << "\" stroke=\"" << colour_of(plot.series[k], k)
        << "\" stroke-width=\"2\"" << (plot.series[k].dashed ? " stroke-dasharray=\"6 3\"" : "") << "/>\n"
        << "<text x=\"" << coordinate(legend_x + 30) << "\" y=\"" << coordinate(y + 4) << "\">"
        << escape(plot.series[k].name) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace pipegrasp::cli::bench
