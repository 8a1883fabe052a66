#include "export/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace pipegrasp::exporter {
namespace {

// snprintf in the C locale (pipegrasp never calls setlocale), so output is locale-independent.
std::string number(double value, const char* format = "%.6g") {
  if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "nan");
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}
std::string fixed(double value, int decimals) {
  char format[8];
  std::snprintf(format, sizeof format, "%%.%df", decimals);
  return number(value, format);
}


struct Series {
  std::vector<double> x, y;
};

// A line plot with markers, its axes labelled with the data range.
std::string line_plot(const std::string& id, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const Series& series, bool steps) {
  constexpr double W = 520, H = 260, L = 70, R = 20, T = 30, B = 45;
  std::ostringstream svg;
  svg << "<svg id=\"" << id << "\" class=\"plot\" width=\"" << W
      << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\">\n"
      << "<title>" << html_escape(title) << "</title>\n"
      << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\" class=\"t\">" << html_escape(title) << "</text>\n";
  if (series.x.empty()) {
    svg << "<text x=\"" << W / 2 << "\" y=\"" << H / 2 << "\" text-anchor=\"middle\">no data</text>\n</svg>\n";
    return svg.str();
  }
  double x0 = *std::min_element(series.x.begin(), series.x.end());
  double x1 = *std::max_element(series.x.begin(), series.x.end());
  double y0 = *std::min_element(series.y.begin(), series.y.end());
  double y1 = *std::max_element(series.y.begin(), series.y.end());
  if (x1 - x0 <= 0) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 <= 0) { const double pad = std::max(std::abs(y0) * 0.05, 0.5); y0 -= pad; y1 += pad; }
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  svg << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
      << "\" class=\"frame\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double yv = y0 + (y1 - y0) * k / 4, xv = x0 + (x1 - x0) * k / 4;
    svg << "<text x=\"" << L - 5 << "\" y=\"" << number(py(yv) + 4, "%.2f") << "\" text-anchor=\"end\">"
        << number(yv, "%.4g") << "</text>\n"
        << "<text x=\"" << number(px(xv), "%.2f") << "\" y=\"" << H - B + 15 << "\" text-anchor=\"middle\">"
        << number(xv, "%.4g") << "</text>\n";
  }
  svg << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">" << html_escape(x_label)
      << "</text>\n<text x=\"14\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
      << (T + H - B) / 2 << ")\">" << html_escape(y_label) << "</text>\n<polyline class=\"line\" points=\"";
  for (std::size_t i = 0; i < series.x.size(); ++i) {
    if (steps && i > 0) svg << number(px(series.x[i]), "%.2f") << ',' << number(py(series.y[i - 1]), "%.2f") << ' ';
    svg << number(px(series.x[i]), "%.2f") << ',' << number(py(series.y[i]), "%.2f") << ' ';
  }
  svg << "\"/>\n";
  for (std::size_t i = 0; i < series.x.size(); ++i) {
    svg << "<circle class=\"dot\" cx=\"" << number(px(series.x[i]), "%.2f") << "\" cy=\""
        << number(py(series.y[i]), "%.2f") << "\" r=\"3\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

// One orthographic view of the pipe: axes (a, b) of the pipe frame drawn as (right, up).
std::string pipe_view(const ReportPipe& pipe, int a, int b, const char* name, double scale) {
  constexpr double S = 300, M = 30;
  std::vector<Vec3> points;
  for (const auto& s : pipe.sections) { points.push_back(s.from); points.push_back(s.to); }
  if (points.empty()) points.push_back(pipe.grasp_point);
  double extent = 0;
  for (const auto& p : points) for (const auto& q : points)
    for (int k = 0; k < 3; ++k) extent = std::max(extent, std::abs(p[static_cast<std::size_t>(k)] - q[static_cast<std::size_t>(k)]));
  if (extent <= 0) extent = 0.1;
  const double arrow = 0.2 * extent;
  Vec3 tail{};
  for (std::size_t k = 0; k < 3; ++k) tail[k] = pipe.grasp_point[k] - arrow * pipe.approach[k];
  points.push_back(tail);
  std::vector<Vec3> sagged;
  for (std::size_t n = 0; n < pipe.rest_m.size() && n < pipe.displaced_m.size(); ++n) {
    Vec3 p{};
    for (std::size_t k = 0; k < 3; ++k) p[k] = pipe.rest_m[n][k] + scale * (pipe.displaced_m[n][k] - pipe.rest_m[n][k]);
    sagged.push_back(p);
    points.push_back(p);
  }
  const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const auto& p : points) {
    a0 = std::min(a0, p[ua]); a1 = std::max(a1, p[ua]);
    b0 = std::min(b0, p[ub]); b1 = std::max(b1, p[ub]);
  }
  const double span = std::max({a1 - a0, b1 - b0, 1e-3});
  const double k = (S - 2 * M) / span;
  const double ca = (a0 + a1) / 2, cb = (b0 + b1) / 2;
  auto X = [&](const Vec3& p) { return number(S / 2 + (p[ua] - ca) * k, "%.2f"); };
  auto Y = [&](const Vec3& p) { return number(S / 2 - (p[ub] - cb) * k, "%.2f"); };
  const char* axis = "xyz";
  std::ostringstream svg;
  svg << "<svg class=\"view\" width=\"" << S << "\" height=\"" << S
      << "\" viewBox=\"0 0 " << S << ' ' << S << "\" role=\"img\">\n<title>" << name << "</title>\n"
      << "<rect x=\"0.5\" y=\"0.5\" width=\"" << S - 1 << "\" height=\"" << S - 1 << "\" class=\"frame\"/>\n"
      << "<text x=\"8\" y=\"18\" class=\"t\">" << name << " (" << axis[a] << " right, " << axis[b] << " up)</text>\n";
  for (const auto& s : pipe.sections) {
    svg << "<line class=\"pipe\" x1=\"" << X(s.from) << "\" y1=\"" << Y(s.from) << "\" x2=\"" << X(s.to) << "\" y2=\""
        << Y(s.to) << "\" stroke-width=\"" << number(std::max(1.5, s.outer_diameter_m * k), "%.2f") << "\"/>\n";
  }
  for (const auto& e : pipe.elements) {
    const auto i = static_cast<std::size_t>(e[0]), j = static_cast<std::size_t>(e[1]);
    if (i >= sagged.size() || j >= sagged.size()) continue;
    svg << "<line class=\"sag\" x1=\"" << X(sagged[i]) << "\" y1=\"" << Y(sagged[i]) << "\" x2=\"" << X(sagged[j])
        << "\" y2=\"" << Y(sagged[j]) << "\"/>\n";
  }
  svg << "<line class=\"approach\" x1=\"" << X(tail) << "\" y1=\"" << Y(tail) << "\" x2=\"" << X(pipe.grasp_point)
      << "\" y2=\"" << Y(pipe.grasp_point) << "\" marker-end=\"url(#arrow)\"/>\n"
      << "<circle class=\"grasp\" cx=\"" << X(pipe.grasp_point) << "\" cy=\"" << Y(pipe.grasp_point) << "\" r=\"5\"/>\n"
      << "</svg>\n";
  return svg.str();
}

double extent_of(const ReportPipe& pipe) {
  double extent = 0;
  for (const auto& s : pipe.sections) for (const auto& t : pipe.sections)
    for (std::size_t k = 0; k < 3; ++k)
      extent = std::max({extent, std::abs(s.from[k] - t.to[k]), std::abs(s.from[k] - t.from[k]), std::abs(s.to[k] - t.to[k])});
  return extent;
}

const char* kStyle = R"(body{font-family:sans-serif;margin:2em;color:#222}
table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}
th{background:#eee}td.s{text-align:left}tr.bad td{background:#fde8e8}
.ok{color:#1a7f37}.fail{color:#b42318}.t{font-weight:bold}
svg{margin:4px;background:#fff}svg text{font-size:11px;font-family:sans-serif}
.frame{fill:none;stroke:#999}.line{fill:none;stroke:#1f6feb;stroke-width:2}.dot{fill:#1f6feb}
.pipe{stroke:#b87333;stroke-linecap:round;opacity:0.8}.sag{stroke:#d62728;stroke-width:1.5;stroke-dasharray:4 2}
.approach{stroke:#2ca02c;stroke-width:2}.grasp{fill:#000}
)";

}  // namespace

double sag_scale(const ReportPipe& pipe) {
  const double extent = extent_of(pipe);
  if (!(pipe.max_translation_m > 0) || !(extent > 0)) return 1.0;
  const double wanted = 0.1 * extent / pipe.max_translation_m;
  double best = 1.0;
  for (double decade = 1.0; decade <= 1e12; decade *= 10) {
    for (const double m : {1.0, 2.0, 5.0}) {
      if (m * decade <= wanted) best = m * decade;
    }
  }
  return best;
}

std::string render_report_html(const ReportData& d) {
  const bool feasible = d.status == "optimal";
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>pipegrasp report: " << html_escape(d.order_id) << "</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n"
    << "<h1>Order " << html_escape(d.order_id) << "</h1>\n"
    << "<svg width=\"0\" height=\"0\" style=\"position:absolute\" aria-hidden=\"true\"><defs><marker id=\"arrow\" "
       "viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\">"
       "<path d=\"M0,0 L10,5 L0,10 z\" fill=\"#2ca02c\"/></marker></defs></svg>\n";

  h << "<h2>Summary</h2>\n<table id=\"summary\">\n"
    << "<tr><th>status</th><td class=\"s " << (feasible ? "ok" : "fail") << "\">" << html_escape(d.status) << "</td></tr>\n"
    << "<tr><th>robot</th><td class=\"s\">" << html_escape(d.robot) << "</td></tr>\n"
    << "<tr><th>grasp</th><td class=\"s\">" << html_escape(d.grasp_label) << "</td></tr>\n"
    << "<tr><th>algorithm</th><td class=\"s\">" << html_escape(d.algorithm) << (d.certified ? " (certified optimum)" : "")
    << ", " << d.evaluations << " evaluations</td></tr>\n"
    << "<tr><th>constraint cost</th><td>" << d.constraint_cost << "</td></tr>\n"
    << "<tr><th>total cost</th><td>" << (d.total ? number(*d.total, "%.6f") : std::string("-")) << "</td></tr>\n";
  if (feasible) {
    for (const ReportObjective& o : d.objectives) {
      h << "<tr><th>" << html_escape(o.symbol) << " " << html_escape(o.title) << " (" << html_escape(o.unit)
        << ") &#215; " << number(o.weight, "%.4g") << "</th><td>" << number(o.value, "%.6f") << "</td></tr>\n";
    }
  }
  h << "<tr><th>approach / retreat (" << fixed(d.approach_distance_mm, 1) << " mm, "
    << (d.approach_checked ? "checked" : "not required") << ")</th><td class=\"s "
    << (d.approach_status == "failed" ? "fail" : "ok") << "\">" << html_escape(d.approach_status)
    << (d.approach_failure.empty() ? "" : ": " + html_escape(d.approach_failure)) << "</td></tr>\n";
  if (!d.program_files.empty()) {
    h << "<tr><th>programs</th><td class=\"s\">";
    for (std::size_t i = 0; i < d.program_files.size(); ++i) h << (i ? ", " : "") << html_escape(d.program_files[i]);
    h << "</td></tr>\n";
  }
  h << "</table>\n";

  if (!feasible) {
    h << "<h2>Why the order is infeasible</h2>\n<ul id=\"failures\">\n";
    if (!d.grasp_failure.empty()) h << "<li>" << html_escape(d.grasp_failure) << "</li>\n";
    for (std::size_t i = 0; i < d.waypoints.size(); ++i) {
      const auto& w = d.waypoints[i];
      if (w.status == "unreachable") {
        h << "<li>waypoint " << i << ": unreachable (no IK solution within the joint limits)</li>\n";
      } else if (w.status == "colliding") {
        h << "<li>waypoint " << i << ": every one of " << w.ik_solutions << " IK solutions collides, e.g. "
          << html_escape(w.contact) << "</li>\n";
      }
    }
    for (const auto& cut : d.cut_segments) h << "<li>" << html_escape(cut) << "</li>\n";
    if (d.approach_status == "failed") h << "<li>" << html_escape(d.approach_failure) << "</li>\n";
    h << "</ul>\n";
  }

  h << "<h2>Waypoints</h2>\n<table id=\"waypoints\">\n<tr><th>#</th><th>status</th><th>IK</th><th>free</th>";
  std::size_t tabled = 0;
  for (const ReportObjective& o : d.objectives) {
    if (!o.per_waypoint) continue;
    h << "<th>" << html_escape(o.title) << " (" << html_escape(o.unit) << ")</th>";
    ++tabled;
  }
  std::size_t joint_columns = 0;
  for (const auto& w : d.waypoints) joint_columns = std::max(joint_columns, w.joints_rad ? w.joints_rad->size() : 0);
  if (joint_columns == 0) joint_columns = 6;
  for (std::size_t j = 1; j <= joint_columns; ++j) h << "<th>q" << j << " (rad)</th>";
  h << "</tr>\n";
  for (std::size_t i = 0; i < d.waypoints.size(); ++i) {
    const auto& w = d.waypoints[i];
    h << "<tr" << (w.status == "ok" ? "" : " class=\"bad\"") << "><td>" << i << "</td><td class=\"s\">"
      << html_escape(w.status) << (w.contact.empty() ? "" : ": " + html_escape(w.contact)) << "</td><td>" << w.ik_solutions
      << "</td><td>" << w.free_solutions << "</td>";
    if (w.joints_rad) {
      for (std::size_t k = 0; k < d.objectives.size() && k < w.objective_values.size(); ++k) {
        if (d.objectives[k].per_waypoint) h << "<td>" << number(w.objective_values[k], "%.6f") << "</td>";
      }
      for (const double q : *w.joints_rad) h << "<td>" << number(q, "%.6f") << "</td>";
    } else {
      for (std::size_t k = 0; k < tabled + joint_columns; ++k) h << "<td>-</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Plots</h2>\n<div id=\"plots\">\n";
  if (!d.trace.empty()) {
    Series s;
    const bool any_feasible = std::any_of(d.trace.begin(), d.trace.end(), [](const auto& t) { return t.total.has_value(); });
    for (const auto& t : d.trace) {
      if (any_feasible && !t.total) continue;
      s.x.push_back(static_cast<double>(t.evaluations));
      s.y.push_back(any_feasible ? *t.total : t.constraint_cost);
    }
    h << line_plot("plot-convergence", "Convergence: best cost against evaluations", "evaluations",
                   any_feasible ? "best total cost" : "best constraint cost", s, true);
  }
  if (feasible) {
    for (std::size_t k = 0; k < d.objectives.size(); ++k) {
      const ReportObjective& o = d.objectives[k];
      if (!o.per_waypoint) continue;
      Series s;
      for (std::size_t i = 0; i < d.waypoints.size(); ++i) {
        if (!d.waypoints[i].joints_rad || k >= d.waypoints[i].objective_values.size()) continue;
        s.x.push_back(static_cast<double>(i));
        s.y.push_back(d.waypoints[i].objective_values[k]);
      }
      std::string title = o.symbol + " " + o.title + " per waypoint";
      h << line_plot("plot-" + o.key, title, "waypoint", o.unit, s, false);
    }
  }
  h << "</div>\n";

  const double scale = sag_scale(d.pipe);
  h << "<h2>Pipe and grasp (pipe frame)</h2>\n<p>Copper: the pipe at rest; black dot: the grasp point; green arrow: "
       "the gripper's approach direction (TCP z axis, into the pipe)";
  if (!d.pipe.elements.empty()) {
    h << "; red dashed: the sagged shape under gravity at waypoint " << d.pipe.shape_waypoint << ", displacement "
      << "exaggerated &#215;" << number(scale, "%.0f") << " (largest displacement "
      << number(d.pipe.max_translation_m * 1000.0, "%.4f") << " mm)";
  }
  h << ".</p>\n<div id=\"views\">\n"
    << pipe_view(d.pipe, 0, 1, "Top", scale) << pipe_view(d.pipe, 0, 2, "Front", scale)
    << pipe_view(d.pipe, 1, 2, "Side", scale) << "</div>\n";
  h << "<p>Generated by pipegrasp.</p>\n</body>\n</html>\n";
  return h.str();
}

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace pipegrasp::exporter
