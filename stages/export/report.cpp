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
// "(x, y, z) mm" of a point in metres.
std::string mm_point(const Vec3& p_m) {
  return "(" + fixed(p_m[0] * 1000.0, 1) + ", " + fixed(p_m[1] * 1000.0, 1) + ", " + fixed(p_m[2] * 1000.0, 1) + ") mm";
}


struct Series {
  std::vector<double> x, y;
};

// Tick values for [lo, hi]: multiples of 1, 2 or 5 × 10^k, about five of them; whole numbers
// only when `whole`.
std::vector<double> ticks(double lo, double hi, bool whole) {
  const double raw = (hi - lo) / 5;
  double step = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * step >= raw) { step *= m; break; }
  }
  if (whole) step = std::max(1.0, std::round(step));
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) out.push_back(v + 0.0);
  return out;
}

// Where a plot of [x0, x1] × [y0, y1] draws, in pixels.
struct PlotArea {
  static constexpr double W = 520, H = 260, L = 70, R = 20, T = 30, B = 45;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double px(double x) const { return L + (x - x0) / (x1 - x0) * (W - L - R); }
  double py(double y) const { return H - B - (y - y0) / (y1 - y0) * (H - T - B); }
};

// Opens a plot's SVG with its title.
void begin_plot(std::ostringstream& svg, const std::string& id, const std::string& title) {
  constexpr double W = PlotArea::W, H = PlotArea::H;
  svg << "<svg id=\"" << id << "\" class=\"plot\" width=\"" << W
      << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\">\n"
      << "<title>" << html_escape(title) << "</title>\n"
      << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\" class=\"t\">" << html_escape(title) << "</text>\n";
}

// The frame, round-number ticks and axis labels of a plot of `series`, and where it draws. The y
// axis starts at 0 for data that are never negative when `y_from_zero`, so that a small change
// does not look large; `margin` widens both ranges by that share of their span on each side.
PlotArea plot_axes(std::ostringstream& svg, const std::string& x_label, const std::string& y_label,
                   const Series& series, bool whole_x, bool y_from_zero, double margin) {
  constexpr double W = PlotArea::W, H = PlotArea::H, L = PlotArea::L, R = PlotArea::R, T = PlotArea::T,
                   B = PlotArea::B;
  PlotArea area;
  double& x0 = area.x0;
  double& x1 = area.x1;
  double& y0 = area.y0;
  double& y1 = area.y1;
  x0 = *std::min_element(series.x.begin(), series.x.end());
  x1 = *std::max_element(series.x.begin(), series.x.end());
  y0 = *std::min_element(series.y.begin(), series.y.end());
  y1 = *std::max_element(series.y.begin(), series.y.end());
  if (y_from_zero && y0 >= 0) y0 = 0;
  if (x1 - x0 <= 0) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 <= 0) { const double pad = std::max(std::abs(y0) * 0.05, 0.5); y0 -= pad; y1 += pad; }
  if (margin > 0) {
    const double dx = margin * (x1 - x0), dy = margin * (y1 - y0);
    x0 -= dx; x1 += dx; y0 -= dy; y1 += dy;
  }
  const std::vector<double> y_ticks = ticks(y0, y1, false);
  if (!y_ticks.empty()) y1 = std::max(y1, y_ticks.back());
  svg << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
      << "\" class=\"frame\"/>\n";
  for (const double yv : y_ticks) {
    svg << "<text class=\"tick\" x=\"" << L - 5 << "\" y=\"" << number(area.py(yv) + 4, "%.2f") << "\" text-anchor=\"end\">"
        << number(yv, "%.4g") << "</text>\n";
  }
  for (const double xv : ticks(x0, x1, whole_x)) {
    svg << "<text class=\"tick\" x=\"" << number(area.px(xv), "%.2f") << "\" y=\"" << H - B + 15
        << "\" text-anchor=\"middle\">" << number(xv, "%.4g") << "</text>\n";
  }
  svg << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">" << html_escape(x_label)
      << "</text>\n<text x=\"14\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
      << (T + H - B) / 2 << ")\">" << html_escape(y_label) << "</text>\n";
  return area;
}

// A line plot with markers; the y axis starts at 0 for data that are never negative; ticks are
// round numbers, whole numbers on a counted x axis.
std::string line_plot(const std::string& id, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const Series& series, bool steps, bool whole_x) {
  std::ostringstream svg;
  begin_plot(svg, id, title);
  if (series.x.empty()) {
    svg << "<text x=\"" << PlotArea::W / 2 << "\" y=\"" << PlotArea::H / 2
        << "\" text-anchor=\"middle\">no data</text>\n</svg>\n";
    return svg.str();
  }
  const PlotArea area = plot_axes(svg, x_label, y_label, series, whole_x, true, 0);
  svg << "<polyline class=\"line\" points=\"";
  for (std::size_t i = 0; i < series.x.size(); ++i) {
    if (steps && i > 0) svg << number(area.px(series.x[i]), "%.2f") << ',' << number(area.py(series.y[i - 1]), "%.2f") << ' ';
    svg << number(area.px(series.x[i]), "%.2f") << ',' << number(area.py(series.y[i]), "%.2f") << ' ';
  }
  svg << "\"/>\n";
  for (std::size_t i = 0; i < series.x.size(); ++i) {
    svg << "<circle class=\"dot\" cx=\"" << number(area.px(series.x[i]), "%.2f") << "\" cy=\""
        << number(area.py(series.y[i]), "%.2f") << "\" r=\"3\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

// The Pareto front projected onto objectives a (x) and b (y): a dot per front point and a red
// ring at the weighted optimum, when there is one (the page's caption says so).
std::string front_plot(const ReportData& d, std::size_t a, std::size_t b, const std::optional<std::array<double, 2>>& optimum) {
  const ReportObjective& oa = d.objectives[a];
  const ReportObjective& ob = d.objectives[b];
  Series s;
  for (const std::vector<double>& point : *d.pareto_front) {
    s.x.push_back(point[a]);
    s.y.push_back(point[b]);
  }
  if (optimum) {
    s.x.push_back((*optimum)[0]);
    s.y.push_back((*optimum)[1]);
  }
  std::ostringstream svg;
  const std::string title = "Pareto front: " + oa.symbol + " " + oa.title + " and " + ob.symbol + " " + ob.title;
  begin_plot(svg, "plot-pareto-" + oa.key + "-" + ob.key, title);
  if (s.x.empty()) {
    svg << "<text x=\"" << PlotArea::W / 2 << "\" y=\"" << PlotArea::H / 2
        << "\" text-anchor=\"middle\">no feasible grasp</text>\n</svg>\n";
    return svg.str();
  }
  // The title names the objectives; the axes give symbol and unit (a y label must fit the height).
  const PlotArea area = plot_axes(svg, oa.symbol + " (" + oa.unit + ")", ob.symbol + " (" + ob.unit + ")", s, false,
                                  false, 0.04);
  for (std::size_t i = 0; i < d.pareto_front->size(); ++i) {
    svg << "<circle class=\"front\" fill=\"#1f6feb\" opacity=\"0.6\" cx=\"" << number(area.px(s.x[i]), "%.2f")
        << "\" cy=\"" << number(area.py(s.y[i]), "%.2f") << "\" r=\"2\"/>\n";
  }
  if (optimum) {
    svg << "<circle class=\"optimum\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" cx=\""
        << number(area.px((*optimum)[0]), "%.2f") << "\" cy=\"" << number(area.py((*optimum)[1]), "%.2f")
        << "\" r=\"6\"/>\n";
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
.ok{color:#1a7f37}.fail{color:#b42318}.known{color:#1f4e8c}.t{font-weight:bold}
svg{margin:4px;background:#fff}svg text{font-size:11px;font-family:sans-serif}
.frame{fill:none;stroke:#999}.line{fill:none;stroke:#1f6feb;stroke-width:2}.dot{fill:#1f6feb}
.pipe{stroke:#b87333;stroke-linecap:round;opacity:0.8}.sag{stroke:#d62728;stroke-width:1.5;stroke-dasharray:4 2}
.approach{stroke:#2ca02c;stroke-width:2}.grasp{fill:#000}
#view3d{border:1px solid #999;display:block}#view3d-controls{margin:6px 0}#frame{width:520px;vertical-align:middle}
)";

const char* shape_name(ReportSolid::Shape shape) {
  switch (shape) {
    case ReportSolid::Shape::box: return "box";
    case ReportSolid::Shape::cylinder: return "cylinder";
    case ReportSolid::Shape::sphere: return "sphere";
  }
  return "box";
}

// A JSON string of `text` (names come from input files), safe inside a <script> element.
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default: out += c;
    }
  }
  return out + "\"";
}

std::string scene_json(const ReportScene& scene) {
  std::ostringstream j;
  j << "{\"frames\":[";
  for (std::size_t f = 0; f < scene.frames.size(); ++f) j << (f ? "," : "") << json_string(scene.frames[f]);
  j << "],\n\"solids\":[";
  for (std::size_t k = 0; k < scene.solids.size(); ++k) {
    const ReportSolid& solid = scene.solids[k];
    j << (k ? ",\n" : "") << "{\"name\":" << json_string(solid.name) << ",\"group\":" << json_string(solid.group)
      << ",\"shape\":\"" << shape_name(solid.shape) << "\",\"size\":[" << number(solid.size[0], "%.6g") << ','
      << number(solid.size[1], "%.6g") << ',' << number(solid.size[2], "%.6g") << "],\"poses\":[";
    for (std::size_t f = 0; f < solid.poses.size(); ++f) {
      j << (f ? "," : "") << '[';
      // + 0.0 writes −0 as 0.
      for (std::size_t e = 0; e < 12; ++e) j << (e ? "," : "") << number(solid.poses[f][e] + 0.0, "%.6g");
      j << ']';
    }
    j << "]}";
  }
  j << "]}";
  return j.str();
}

// Builds the three.js scene from #scene-data, draws frame 0, and wires the slider, the play
// button and the orbit controls. z is up, as in the cell.
const char* kViewScript = R"(
(function () {
  var data = JSON.parse(document.getElementById('scene-data').textContent);
  var canvas = document.getElementById('view3d');
  var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setClearColor(0xf4f6f8, 1);
  var scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, -4, 6);
  scene.add(sun);
  var colours = {cell: 0x8c99a6, robot: 0xf0a030, gripper: 0x2f6db5, pipe: 0xb87333};
  var meshes = [];
  var box = new THREE.Box3();
  data.solids.forEach(function (solid) {
    var geometry;
    if (solid.shape === 'box') geometry = new THREE.BoxGeometry(solid.size[0], solid.size[1], solid.size[2]);
    else if (solid.shape === 'sphere') geometry = new THREE.SphereGeometry(solid.size[0], 20, 14);
    else {
      geometry = new THREE.CylinderGeometry(solid.size[0], solid.size[0], solid.size[1], 24);
      geometry.rotateX(Math.PI / 2);  // three.js cylinders run along y, ours along z
    }
    var cell = solid.group === 'cell';
    var material = new THREE.MeshLambertMaterial({color: colours[solid.group] || 0x888888,
                                                  transparent: cell, opacity: cell ? 0.35 : 1.0});
    var mesh = new THREE.Mesh(geometry, material);
    mesh.name = solid.name;
    mesh.matrixAutoUpdate = false;
    mesh.userData.poses = solid.poses;
    scene.add(mesh);
    meshes.push(mesh);
  });
  function place(frame) {
    meshes.forEach(function (mesh) {
      var poses = mesh.userData.poses;
      var p = poses[Math.min(frame, poses.length - 1)];
      mesh.matrix.set(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], 0, 0, 0, 1);
      mesh.matrixWorldNeedsUpdate = true;
    });
  }
  place(0);
  scene.updateMatrixWorld(true);
  // Framed on what moves: the container around it would leave the robot small.
  meshes.forEach(function (mesh) { if (mesh.userData.poses.length > 1) box.expandByObject(mesh); });
  if (box.isEmpty()) meshes.forEach(function (mesh) { box.expandByObject(mesh); });
  var centre = box.getCenter(new THREE.Vector3());
  var extent = Math.max(1.0, 1.6 * box.getSize(new THREE.Vector3()).length());
  var camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, extent / 500, extent * 10);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x + 0.55 * extent, centre.y - 0.75 * extent, centre.z + 0.5 * extent);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.target.copy(centre);
  controls.update();
  var slider = document.getElementById('frame');
  var label = document.getElementById('frame-label');
  function show(frame) {
    place(frame);
    label.textContent = data.frames[frame] || '';
    renderer.render(scene, camera);
  }
  controls.addEventListener('change', function () { renderer.render(scene, camera); });
  slider.addEventListener('input', function () { show(Number(slider.value)); });
  var timer = null;
  document.getElementById('play').addEventListener('click', function () {
    if (timer) { clearInterval(timer); timer = null; return; }
    timer = setInterval(function () {
      var next = (Number(slider.value) + 1) % Math.max(1, data.frames.length);
      slider.value = String(next);
      show(next);
    }, 400);
  });
  show(0);
  var gl = renderer.getContext();
  var pixels = new Uint8Array(canvas.width * canvas.height * 4);
  gl.readPixels(0, 0, canvas.width, canvas.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  var drawn = 0;
  for (var i = 0; i < pixels.length; i += 4) {
    if (pixels[i] !== 0xf4 || pixels[i + 1] !== 0xf6 || pixels[i + 2] !== 0xf8) ++drawn;
  }
  canvas.setAttribute('data-drawn-pixels', String(drawn));
  var list = document.getElementById('scene-objects');
  meshes.forEach(function (mesh) {
    var item = document.createElement('li');
    item.textContent = mesh.name;
    list.appendChild(item);
  });
})();
)";

std::string view_3d(const ReportScene& scene) {
  std::ostringstream h;
  h << "<h2>3D view (world frame)</h2>\n";
  if (scene.three_js.empty() || scene.orbit_controls_js.empty() || scene.solids.empty()) {
    h << "<p id=\"view3d-unavailable\">No 3D view: "
      << html_escape(scene.unavailable.empty() ? "nothing to show" : scene.unavailable) << ".</p>\n";
    return h.str();
  }
  h << "<p>Grey: the cell; orange: the robot's collision primitives; blue: the gripper; copper: the pipe. Drag to "
       "orbit, scroll to zoom; the slider steps through the job.</p>\n"
    << "<canvas id=\"view3d\" width=\"900\" height=\"560\"></canvas>\n<div id=\"view3d-controls\">"
    << "<button id=\"play\" type=\"button\">play / pause</button> <input id=\"frame\" type=\"range\" min=\"0\" "
    << "max=\"" << (scene.frames.empty() ? 0 : scene.frames.size() - 1) << "\" step=\"1\" value=\"0\"> <span "
    << "id=\"frame-label\"></span></div>\n<details><summary>objects in the view</summary><ul id=\"scene-objects\"></ul>"
    << "</details>\n"
    << "<script>\n" << scene.three_js << "\n</script>\n<script>\n" << scene.orbit_controls_js << "\n</script>\n"
    << "<script type=\"application/json\" id=\"scene-data\">" << scene_json(scene) << "</script>\n"
    << "<script>" << kViewScript << "</script>\n";
  return h.str();
}

std::string percent(std::uint64_t count, std::uint64_t of) {
  return of == 0 ? "0%" : fixed(100.0 * static_cast<double>(count) / static_cast<double>(of), 1) + "%";
}

// What blocks the order: a table per cause, shares of the grasps evaluated in full.
void render_blocking(std::ostringstream& h, const ReportBlocking& b) {
  h << "<h2>What blocks the order</h2>\n<p id=\"blocking-summary\">Of " << b.grasps
    << " grasps the search evaluated in full, " << b.infeasible << " (" << percent(b.infeasible, b.grasps)
    << ") are infeasible";
  if (b.gripper_cannot_hold > 0) {
    h << "; " << b.gripper_cannot_hold << " on a section the gripper cannot close on";
  }
  if (b.approach_failed > 0) h << "; " << b.approach_failed << " with a failed approach or retreat";
  h << ".</p>\n<table id=\"blocking-waypoints\">\n<tr><th>waypoint</th><th>unreachable</th><th>colliding</th></tr>\n";
  for (std::size_t i = 0; i < b.waypoints.size(); ++i) {
    const auto& w = b.waypoints[i];
    if (w.unreachable == 0 && w.colliding == 0) continue;
    h << "<tr><td>" << i << "</td><td>" << w.unreachable << " (" << percent(w.unreachable, b.grasps) << ")</td><td>"
      << w.colliding << " (" << percent(w.colliding, b.grasps) << ")</td></tr>\n";
  }
  h << "</table>\n";
  auto counts = [&](const char* id, const char* what, const std::vector<ReportBlocking::Count>& rows) {
    if (rows.empty()) return;
    h << "<table id=\"" << id << "\">\n<tr><th>" << what << "</th><th>grasps</th></tr>\n";
    for (const auto& row : rows) {
      h << "<tr><td>" << html_escape(row.name) << "</td><td>" << row.grasps << " (" << percent(row.grasps, b.grasps)
        << ")</td></tr>\n";
    }
    h << "</table>\n";
  };
  counts("blocking-pairs", "colliding pair (first pair of a colliding waypoint's first IK solution)", b.pairs);
  if (b.pairs_total > b.pairs.size()) {
    h << "<p>" << b.pairs_total - b.pairs.size() << " more pairs block fewer grasps.</p>\n";
  }
  counts("blocking-segments", "segment cut (every remaining path collides)", b.segments_cut);
  if (!b.nearest_miss.empty()) {
    h << "<p id=\"nearest-miss\">Nearest miss: " << html_escape(b.nearest_miss) << ", constraint cost "
      << b.nearest_miss_cost << ":</p>\n<ul>\n";
    for (const auto& v : b.nearest_miss_violations) h << "<li>" << html_escape(v) << "</li>\n";
    h << "</ul>\n";
  }
}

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

// What the status says, and its colour: green only for what is certain.
std::pair<std::string, std::string> status_text(const std::string& status) {
  if (status == "certified_optimum") return {"certified optimum (the whole grid searched)", "ok"};
  if (status == "best_found") return {"best found (feasible; not certified optimal)", "known"};
  return {status, "fail"};
}

std::string render_report_html(const ReportData& d) {
  const bool feasible = d.status == "certified_optimum" || d.status == "best_found";
  const auto [status_label, status_class] = status_text(d.status);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>pipegrasp report: " << html_escape(d.order_id) << "</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n"
    << "<h1>Order " << html_escape(d.order_id) << "</h1>\n"
    << "<svg width=\"0\" height=\"0\" style=\"position:absolute\" aria-hidden=\"true\"><defs><marker id=\"arrow\" "
       "viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\">"
       "<path d=\"M0,0 L10,5 L0,10 z\" fill=\"#2ca02c\"/></marker></defs></svg>\n";

  h << "<h2>Summary</h2>\n<table id=\"summary\">\n"
    << "<tr><th>status</th><td id=\"status\" class=\"s " << status_class << "\">" << html_escape(status_label) << "</td></tr>\n"
    << "<tr><th>robot</th><td class=\"s\">" << html_escape(d.robot) << "</td></tr>\n"
    << "<tr><th>grasp</th><td class=\"s\">" << html_escape(d.grasp_label) << "</td></tr>\n"
    << "<tr><th>algorithm</th><td class=\"s\">" << html_escape(d.algorithm)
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
    << (d.approach_status == "failed" ? "fail" : d.approach_status == "ok" ? "ok" : "known") << "\">"
    << html_escape(d.approach_status == "not_planned" ? "not planned" : d.approach_status)
    << (d.approach_failure.empty() ? "" : ": " + html_escape(d.approach_failure)) << "</td></tr>\n";
  if (!d.program_files.empty()) {
    h << "<tr><th>programs</th><td class=\"s\">";
    for (std::size_t i = 0; i < d.program_files.size(); ++i) {
      const std::string name = html_escape(d.program_files[i]);
      h << (i ? ", " : "") << "<a class=\"program\" href=\"" << name << "\">" << name << "</a>";
    }
    h << "</td></tr>\n";
  }
  h << "</table>\n";

  if (!feasible) {
    h << "<h2>Why the order is infeasible</h2>\n<ul id=\"failures\">\n";
    if (!d.grasp_failure.empty()) h << "<li>" << html_escape(d.grasp_failure) << "</li>\n";
    for (std::size_t i = 0; i < d.waypoints.size(); ++i) {
      const auto& w = d.waypoints[i];
      const std::string where = " (pipe at " + mm_point(w.pipe_position_m) + ", roll/pitch/yaw " +
                                fixed(w.pipe_rpy_deg[0], 1) + "/" + fixed(w.pipe_rpy_deg[1], 1) + "/" +
                                fixed(w.pipe_rpy_deg[2], 1) + "&#176;; TCP at " + mm_point(w.tcp_position_m) + ", " +
                                fixed(w.tcp_from_base_m * 1000.0, 0) + " mm from the robot's base)";
      if (w.status == "unreachable") {
        h << "<li>waypoint " << i << ": unreachable (no IK solution within the joint limits"
          << (w.reach.empty() ? "" : ": " + html_escape(w.reach)) << ")" << where << "</li>\n";
      } else if (w.status == "colliding") {
        h << "<li>waypoint " << i << ": every one of " << w.ik_solutions << " IK solutions collides, e.g. "
          << html_escape(w.contact) << where << "</li>\n";
      }
    }
    for (const auto& cut : d.cut_segments) h << "<li>" << html_escape(cut) << "</li>\n";
    if (d.approach_status == "failed") h << "<li>" << html_escape(d.approach_failure) << "</li>\n";
    h << "</ul>\n";
  }

  if (d.blocking) render_blocking(h, *d.blocking);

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
  for (std::size_t j = 1; j <= joint_columns; ++j) h << "<th>q" << j << " (rad / &#176;)</th>";
  const bool on_rail = std::any_of(d.waypoints.begin(), d.waypoints.end(), [](const auto& w) { return w.carriage_mm.has_value(); });
  if (on_rail) h << "<th>carriage (mm)</th>";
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
      for (const double q : *w.joints_rad)
        h << "<td>" << number(q, "%.6f") << " / " << number(q * 180.0 / 3.14159265358979323846, "%.3f") << "</td>";
    } else {
      for (std::size_t k = 0; k < tabled + joint_columns; ++k) h << "<td>-</td>";
    }
    if (on_rail) h << "<td>" << (w.carriage_mm ? number(*w.carriage_mm, "%.1f") : std::string("-")) << "</td>";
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
    h << line_plot("plot-convergence", "Convergence: best cost against evaluations", "grasp evaluations (count)",
                   any_feasible ? "best total cost (weighted sum, no unit)" : "best constraint cost (violations)", s,
                   true, true);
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
      h << line_plot("plot-" + o.key, title, "waypoint (index)", o.title + " (" + o.unit + ")", s, false, true);
    }
  }
  h << "</div>\n";
  if (d.pareto_front) {
    h << "<h2>Pareto front</h2>\n<p id=\"pareto-summary\">" << d.pareto_front->size()
      << " grasps of the grid are non-dominated over (";
    for (std::size_t k = 0; k < d.objectives.size(); ++k) h << (k ? ", " : "") << html_escape(d.objectives[k].symbol);
    h << "), among " << d.pareto_reachable
      << " reachable grasps; each point is a grasp's objective values along the path its evaluation chooses for the "
         "weighted sum, projected onto two objectives (points that look dominated here are better in the third). "
         "Red ring: the weighted optimum.</p>\n<div id=\"pareto\">\n";
    std::optional<std::array<double, 2>> optimum;
    for (std::size_t a = 0; a < d.objectives.size(); ++a) {
      for (std::size_t b = a + 1; b < d.objectives.size(); ++b) {
        if (feasible) optimum = std::array<double, 2>{d.objectives[a].value, d.objectives[b].value};
        h << front_plot(d, a, b, optimum);
      }
    }
    h << "</div>\n";
  }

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
  h << view_3d(d.scene);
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
