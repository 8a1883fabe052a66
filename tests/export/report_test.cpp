// report.html (export/report.hpp) from hand-made data: self-contained, deterministic, with its
// plots and pipe views; the infeasible variant says why; and, where Debian's chromium is
// installed, a headless browser renders it without console errors and with the plots in its DOM.
#include "export/report.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <cmath>
#include <optional>
#include <sstream>
#include <tuple>

namespace pipegrasp::exporter {
namespace {

namespace fs = std::filesystem;

ReportData feasible_data() {
  ReportData d;
  d.order_id = "pipe1-fiab";
  d.robot = "abb_irb2400_10";
  d.status = "best_found";
  d.algorithm = "bees";
  d.grasp_label = "S1:100:-90:0";
  d.total = 1.25;
  d.objectives = {{"joint_motion", "O1", "joint motion", "rad²", 0.5, 0.5, false},
                  {"deformation", "O2", "deformation", "mm", 0.8, 0.2, true},
                  {"manipulability", "O3", "force manipulability", "rad/m", 2.0, 0.3, true}};
  d.evaluations = 120;
  d.approach_status = "ok";
  d.approach_distance_mm = 100;
  for (int i = 0; i < 4; ++i) {
    ReportWaypoint w;
    w.status = "ok";
    w.ik_solutions = 8;
    w.free_solutions = 4;
    w.joints_rad = std::vector<double>{0.1 * i, -0.2, 0.3, 0.0, 0.5, -0.1 * i};
    w.objective_values = {i == 0 ? 0.0 : 0.01 * i, i == 0 ? 0.0 : 0.1 * i, i == 0 ? 0.0 : 1.0 + 0.1 * i};
    d.waypoints.push_back(w);
  }
  for (int k = 0; k < 5; ++k) {
    ReportTracePoint t;
    t.evaluations = static_cast<std::uint64_t>(30 * (k + 1));
    if (k > 0) t.total = 3.0 - 0.4 * k;
    else t.constraint_cost = 2;
    d.trace.push_back(t);
  }
  d.pipe.sections = {{"S1", {0, 0, 0}, {0.2, 0, 0}, 0.012}, {"S2", {0.2, 0, 0}, {0.2, 0.15, 0.05}, 0.012}};
  d.pipe.grasp_point = {0.1, 0, 0};
  d.pipe.approach = {0, 1, 0};
  for (int n = 0; n <= 4; ++n) {
    d.pipe.rest_m.push_back({0.05 * n, 0, 0});
    d.pipe.displaced_m.push_back({0.05 * n, 0, -1e-5 * std::abs(n - 2)});
  }
  for (int n = 0; n < 4; ++n) d.pipe.elements.push_back({n, n + 1});
  d.pipe.max_translation_m = 2e-5;
  d.pipe.shape_waypoint = 2;
  d.program_files = {"pipe1_fiab.mod", "pipe1_fiab.csv"};
  return d;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const fs::path kThree = "/usr/share/javascript/three";

// A pose [R | p] with R a rotation about z by `yaw` rad.
std::array<double, 12> pose(double x, double y, double z, double yaw = 0) {
  return {std::cos(yaw), -std::sin(yaw), 0, x, std::sin(yaw), std::cos(yaw), 0, y, 0, 0, 1, z};
}

// feasible_data() with a 3D scene of three frames: a floor and a wall that stand still, a robot
// link and a gripper that move, the pipe carried along.
ReportData with_scene(ReportData d, const std::string& three_js, const std::string& controls_js) {
  ReportScene& scene = d.scene;
  scene.three_js = three_js;
  scene.orbit_controls_js = controls_js;
  scene.frames = {"0: pre_grasp", "1: grasp", "2: release"};
  scene.solids.push_back({"floor", "cell", ReportSolid::Shape::box, {3, 2, 0.02}, {pose(0.5, 0, -0.01)}});
  scene.solids.push_back({"cabinet_north", "cell", ReportSolid::Shape::box, {0.6, 0.4, 1.2}, {pose(1.5, 0.9, 0.6)}});
  ReportSolid link{"link_2", "robot", ReportSolid::Shape::cylinder, {0.08, 0.7, 0}, {}};
  ReportSolid finger{"gripper_body", "gripper", ReportSolid::Shape::box, {0.08, 0.1, 0.09}, {}};
  ReportSolid tube{"pipe S1", "pipe", ReportSolid::Shape::cylinder, {0.006, 0.2, 0}, {}};
  ReportSolid ball{"wrist", "robot", ReportSolid::Shape::sphere, {0.07, 0, 0}, {}};
  for (int f = 0; f < 3; ++f) {
    link.poses.push_back(pose(0.2 * f, 0, 0.9, 0.3 * f));
    ball.poses.push_back(pose(0.2 * f, 0, 0.5));
    finger.poses.push_back(pose(0.2 * f, 0, 0.4));
    tube.poses.push_back(pose(0.2 * f, 0, 0.3));
  }
  scene.solids.push_back(link);
  scene.solids.push_back(ball);
  scene.solids.push_back(finger);
  scene.solids.push_back(tube);
  return d;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Report, HasThePlotsAndViewsAndNothingExternal) {
  const std::string html = render_report_html(feasible_data());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("id=\"plot-convergence\""), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-deformation\""), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-manipulability\""), std::string::npos);
  EXPECT_EQ(count(html, "<svg class=\"view\""), 3);
  EXPECT_EQ(count(html, "<svg"), 3 + 3 + 1);  // plots, views, the marker definitions
  EXPECT_EQ(count(html, "<svg"), count(html, "</svg>"));
  EXPECT_NE(html.find("class=\"sag\""), std::string::npos);
  EXPECT_NE(html.find("class=\"approach\""), std::string::npos);
  EXPECT_NE(html.find("S1:100:-90:0"), std::string::npos);
  EXPECT_NE(html.find("pipe1_fiab.mod"), std::string::npos);
  // Stated exaggeration: 10 % of the 0.2 m extent over 2e-5 m = 1000.
  EXPECT_EQ(sag_scale(feasible_data().pipe), 1000.0);
  EXPECT_NE(html.find("exaggerated &#215;1000"), std::string::npos);
  // Self-contained: no URL, no script, no external reference of any kind.
  for (const char* banned : {"http:", "https:", "//", "<script", "<link", "src=", "@import", "url(http"}) {
    EXPECT_EQ(html.find(banned), std::string::npos) << banned;
  }
  // Every url(...) points into the page itself.
  const std::regex url(R"(url\(([^)]*)\))");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ((*it)[1].str().front(), '#') << (*it)[0].str();
  }
}

// The tick labels of the plot with id `id`, in order.
std::vector<std::string> tick_labels(const std::string& html, const std::string& id, bool x_axis) {
  const auto start = html.find("<svg id=\"" + id + "\"");
  const auto end = html.find("</svg>", start);
  const std::string svg = html.substr(start, end - start);
  const std::regex tick(x_axis ? R"(<text class="tick" x="[0-9.]+" y="[0-9.]+" text-anchor="middle">([^<]*)</text>)"
                               : R"(<text class="tick" x="[0-9.]+" y="[0-9.-]+" text-anchor="end">([^<]*)</text>)");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tick); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1].str());
  return out;
}

TEST(Report, AxesHaveUnitsWholeWaypointTicksAndStartAtZero) {
  const std::string html = render_report_html(feasible_data());
  for (const char* id : {"plot-deformation", "plot-manipulability", "plot-convergence"}) {
    const auto x = tick_labels(html, id, true);
    ASSERT_GE(x.size(), 2u) << id;
    for (const auto& label : x) EXPECT_EQ(label.find('.'), std::string::npos) << id << " x tick " << label;
    const auto y = tick_labels(html, id, false);
    ASSERT_GE(y.size(), 2u) << id;
    EXPECT_EQ(y.front(), "0") << id;  // non-negative data: the axis starts at zero
  }
  EXPECT_NE(html.find(">deformation (mm)</text>"), std::string::npos);
  EXPECT_NE(html.find(">force manipulability (rad/m)</text>"), std::string::npos);
  EXPECT_NE(html.find(">waypoint (index)</text>"), std::string::npos);
  EXPECT_NE(html.find(">grasp evaluations (count)</text>"), std::string::npos);
  // Joints in radians and degrees; programs linked.
  EXPECT_NE(html.find("<th>q1 (rad / &#176;)</th>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.100000 / 5.730</td>"), std::string::npos);
  EXPECT_NE(html.find("<a class=\"program\" href=\"pipe1_fiab.mod\">pipe1_fiab.mod</a>"), std::string::npos);
}

// The Pareto front: one plot per pair of objectives, axes with units, every point inside the
// frame, the weighted optimum ringed where its dot is.
TEST(Report, ParetoFrontInEachPairOfObjectivesWithTheOptimumRinged) {
  ReportData d = feasible_data();
  EXPECT_EQ(render_report_html(d).find("Pareto front"), std::string::npos);
  d.pareto_front = std::vector<std::vector<double>>{{0.5, 0.8, 2.0}, {0.4, 1.1, 2.5}, {0.9, 0.6, 1.5}};
  d.pareto_reachable = 1000;
  const std::string html = render_report_html(d);
  EXPECT_NE(html.find("3 grasps of the grid are non-dominated over (O1, O2, O3), among 1000 reachable grasps"),
            std::string::npos);
  const std::regex circle("<circle class=\"(front|optimum)\"[^>]* cx=\"([0-9.]+)\" cy=\"([0-9.]+)\"");
  for (const auto& [id, x_label, y_label] :
       {std::tuple{"plot-pareto-joint_motion-deformation", "O1 (rad²)", "O2 (mm)"},
        std::tuple{"plot-pareto-joint_motion-manipulability", "O1 (rad²)", "O3 (rad/m)"},
        std::tuple{"plot-pareto-deformation-manipulability", "O2 (mm)", "O3 (rad/m)"}}) {
    SCOPED_TRACE(id);
    const std::size_t begin = html.find(std::string("<svg id=\"") + id + "\"");
    ASSERT_NE(begin, std::string::npos);
    const std::string svg = html.substr(begin, html.find("</svg>", begin) - begin);
    EXPECT_NE(svg.find(std::string(">") + x_label + "</text>"), std::string::npos);
    EXPECT_NE(svg.find(std::string(">") + y_label + "</text>"), std::string::npos);
    std::vector<std::pair<double, double>> dots;
    std::optional<std::pair<double, double>> ring;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator(); ++it) {
      const std::pair<double, double> at{std::stod((*it)[2]), std::stod((*it)[3])};
      EXPECT_GE(at.first, 70);  // inside the frame
      EXPECT_LE(at.first, 500);
      EXPECT_GE(at.second, 30);
      EXPECT_LE(at.second, 215);
      if ((*it)[1] == "front") dots.push_back(at);
      else ring = at;
    }
    ASSERT_EQ(dots.size(), 3u);
    ASSERT_TRUE(ring.has_value());
    EXPECT_EQ(*ring, dots[0]);  // the optimum is the first point here
  }
}

TEST(Report, StatusSaysWhatIsKnown) {
  ReportData d = feasible_data();
  std::string html = render_report_html(d);
  EXPECT_NE(html.find("<td id=\"status\" class=\"s known\">best found (feasible; not certified optimal)</td>"),
            std::string::npos);
  EXPECT_EQ(html.find("optimal</td>"), std::string::npos);
  d.status = "certified_optimum";
  d.certified = true;
  html = render_report_html(d);
  EXPECT_NE(html.find("<td id=\"status\" class=\"s ok\">certified optimum"), std::string::npos);
  d.approach_status = "not_planned";
  html = render_report_html(d);
  EXPECT_NE(html.find("class=\"s known\">not planned</td>"), std::string::npos);  // not green
}

TEST(Report, IsDeterministicAndEscapesText) {
  ReportData d = feasible_data();
  d.order_id = "a<b>&\"c\"";
  const std::string html = render_report_html(d);
  EXPECT_EQ(html, render_report_html(d));
  EXPECT_EQ(html.find("a<b>"), std::string::npos);
  EXPECT_NE(html.find("a&lt;b&gt;&amp;&quot;c&quot;"), std::string::npos);
}

TEST(Report, InfeasibleOrderSaysWhichWaypointsFailedAndWhy) {
  ReportData d = feasible_data();
  d.status = "infeasible";
  d.total.reset();
  d.constraint_cost = 4;
  for (auto& w : d.waypoints) w.joints_rad.reset();
  d.waypoints[1].status = "unreachable";
  d.waypoints[1].ik_solutions = 0;
  d.waypoints[1].pipe_position_m = {1.2, -0.65, 0.876};
  d.waypoints[1].pipe_rpy_deg = {0, 30, 90};
  d.waypoints[1].tcp_position_m = {1.3, -0.65, 0.876};
  d.waypoints[1].tcp_from_base_m = 1.7234;
  d.waypoints[2].status = "colliding";
  d.waypoints[2].contact = "link_4 vs cabinet_north (6.3 mm)";
  d.cut_segments = {"segment 2->3: gripper_body vs rail (2.0 mm)"};
  d.approach_status = "not_planned";
  d.program_files.clear();
  const std::string html = render_report_html(d);
  EXPECT_NE(html.find("Why the order is infeasible"), std::string::npos);
  EXPECT_NE(html.find("waypoint 1: unreachable (no IK solution within the joint limits) (pipe at (1200.0, -650.0, "
                      "876.0) mm, roll/pitch/yaw 0.0/30.0/90.0&#176;; TCP at (1300.0, -650.0, 876.0) mm, 1723 mm "
                      "from the robot's base)"),
            std::string::npos);
  EXPECT_NE(html.find("waypoint 2: every one of 8 IK solutions collides, e.g. link_4 vs cabinet_north"),
            std::string::npos);
  EXPECT_NE(html.find("segment 2-&gt;3: gripper_body vs rail"), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-convergence\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"plot-deformation\""), std::string::npos);  // no objectives to plot
}

TEST(Report, SaysWhatBlocksTheOrderAndHowFarOutOfReach) {
  ReportData d = feasible_data();
  d.status = "infeasible";
  d.total.reset();
  for (auto& w : d.waypoints) w.joints_rad.reset();
  d.waypoints[1].status = "unreachable";
  d.waypoints[1].reach = "2246.8 mm beyond the arm's reach";
  ReportBlocking b;
  b.grasps = 200;
  b.infeasible = 200;
  b.waypoints = {{0, 50}, {200, 0}, {0, 0}};
  b.pairs = {{"link_4 vs pipe:S4", 30}, {"link_5 vs fixture_table", 10}};
  b.pairs_total = 5;
  b.segments_cut = {{"0->1", 4}};
  b.nearest_miss = "S2:54:-131:180";
  b.nearest_miss_cost = 2;
  b.nearest_miss_violations = {"waypoint 1 unreachable: 2246.8 mm beyond the arm's reach"};
  d.blocking = b;
  const std::string html = render_report_html(d);
  EXPECT_NE(html.find("waypoint 1: unreachable (no IK solution within the joint limits: 2246.8 mm beyond the "
                      "arm&#39;s reach)"),
            std::string::npos);
  EXPECT_NE(html.find("Of 200 grasps the search evaluated in full, 200 (100.0%) are infeasible."), std::string::npos);
  // Only the waypoints that block something, each with its share.
  EXPECT_NE(html.find("<tr><td>0</td><td>0 (0.0%)</td><td>50 (25.0%)</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>1</td><td>200 (100.0%)</td><td>0 (0.0%)</td></tr>"), std::string::npos);
  EXPECT_EQ(html.find("<tr><td>2</td><td>0 (0.0%)"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>link_4 vs pipe:S4</td><td>30 (15.0%)</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("3 more pairs block fewer grasps."), std::string::npos);
  EXPECT_NE(html.find("<tr><td>0-&gt;1</td><td>4 (2.0%)</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("Nearest miss: S2:54:-131:180, constraint cost 2:"), std::string::npos);
  EXPECT_EQ(render_report_html(feasible_data()).find("What blocks the order"), std::string::npos);
}

TEST(Report, TheSceneIsInlinedWithoutExternalResources) {
  const ReportData d = with_scene(feasible_data(), "/*three*/", "/*controls*/");
  const std::string html = render_report_html(d);
  EXPECT_NE(html.find("<canvas id=\"view3d\""), std::string::npos);
  EXPECT_NE(html.find("<script>\n/*three*/\n</script>"), std::string::npos);
  EXPECT_NE(html.find("<script>\n/*controls*/\n</script>"), std::string::npos);
  EXPECT_NE(html.find("{\"name\":\"cabinet_north\",\"group\":\"cell\",\"shape\":\"box\",\"size\":[0.6,0.4,1.2],"
                      "\"poses\":[[1,0,0,1.5,0,1,0,0.9,0,0,1,0.6]]}"),
            std::string::npos);
  EXPECT_NE(html.find("max=\"2\""), std::string::npos);  // the slider: one step per frame
  for (const char* banned : {"src=", "<link", "@import", "url(http"}) EXPECT_EQ(html.find(banned), std::string::npos);
  // A name from an input file cannot end the data script.
  ReportData hostile = d;
  hostile.scene.solids[0].name = "</script><b>";
  const std::string page = render_report_html(hostile);
  EXPECT_EQ(page.find("</script><b>"), std::string::npos);
  EXPECT_NE(page.find("\\u003c/script\\u003e\\u003cb\\u003e"), std::string::npos);
  // Without the libraries the page says so instead.
  ReportData without = d;
  without.scene.three_js.clear();
  without.scene.unavailable = "three.js was not found";
  EXPECT_NE(render_report_html(without).find("No 3D view: three.js was not found."), std::string::npos);
}

// Debian's chromium, headless, on a page with the 3D view and Debian's three.js: its log
// (stderr with --enable-logging=stderr) must carry no console message at all, the DOM must hold
// the plots and the scene's objects, and the first frame must cover a good part of the canvas
// (the page counts the canvas pixels that differ from the background after drawing it). A
// screenshot is kept in the test's directory on failure.
TEST(Report, RendersTheSceneInHeadlessChromiumWithoutConsoleErrors) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) {
    GTEST_SKIP() << "Debian's chromium is not installed (/usr/bin/chromium): scripts/setup.sh installs it";
  }
  if (!fs::exists(kThree / "three.min.js")) {
    GTEST_SKIP() << "Debian's libjs-three is not installed (" << kThree.string() << "): scripts/setup.sh installs it";
  }
  const fs::path dir = fs::temp_directory_path() / ("pipegrasp-report-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "profile");
  const fs::path page = dir / "report.html";
  std::ofstream(page) << render_report_html(with_scene(feasible_data(), read_file(kThree / "three.min.js"),
                                                       read_file(kThree / "examples/js/controls/OrbitControls.js")));
  const std::string browser =
      "timeout 120 '" + chromium.string() +
      "' --headless --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --disable-extensions --enable-logging=stderr --v=0 "
      "--window-size=1000,3000 --user-data-dir='" + (dir / "profile").string() + "' ";
  const std::string url = "'file://" + page.string() + "'";
  const int raw = std::system((browser + "--dump-dom " + url + " >'" + (dir / "dom.html").string() + "' 2>'" +
                               (dir / "log.txt").string() + "'").c_str());
  const std::string dom = read_file(dir / "dom.html");
  const std::string log = read_file(dir / "log.txt");
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << log;
  for (const char* id : {"plot-convergence", "plot-deformation", "plot-manipulability", "view3d"}) {
    EXPECT_NE(dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_GE(count(dom, "<polyline"), 3);
  for (const char* name : {"floor", "cabinet_north", "link_2", "wrist", "gripper_body", "pipe S1"}) {
    EXPECT_NE(dom.find(std::string("<li>") + name + "</li>"), std::string::npos) << name;
  }
  std::smatch drawn;
  ASSERT_TRUE(std::regex_search(dom, drawn, std::regex(R"re(data-drawn-pixels="([0-9]+)")re"))) << "the view was not drawn";
  EXPECT_GT(std::stol(drawn[1].str()), 900L * 560 / 20) << "less than 5 % of the canvas drawn";
  // Console messages are logged as "CONSOLE(...)" / ":CONSOLE:" lines by chromium's logging.
  EXPECT_EQ(log.find("CONSOLE"), std::string::npos) << log;
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  if (!HasFailure()) {
    fs::remove_all(dir);
  } else {
    std::system((browser + "--screenshot='" + (dir / "screenshot.png").string() + "' " + url + " 2>/dev/null").c_str());
  }
}

}  // namespace
}  // namespace pipegrasp::exporter
