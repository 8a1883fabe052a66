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
#include <sstream>

namespace pipegrasp::exporter {
namespace {

namespace fs = std::filesystem;

ReportData feasible_data() {
  ReportData d;
  d.order_id = "pipe1-fiab";
  d.robot = "abb_irb2400_10";
  d.status = "optimal";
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
  d.waypoints[2].status = "colliding";
  d.waypoints[2].contact = "link_4 vs cabinet_north (6.3 mm)";
  d.cut_segments = {"segment 2->3: gripper_body vs rail (2.0 mm)"};
  d.approach_status = "not_planned";
  d.program_files.clear();
  const std::string html = render_report_html(d);
  EXPECT_NE(html.find("Why the order is infeasible"), std::string::npos);
  EXPECT_NE(html.find("waypoint 1: unreachable"), std::string::npos);
  EXPECT_NE(html.find("waypoint 2: every one of 8 IK solutions collides, e.g. link_4 vs cabinet_north"),
            std::string::npos);
  EXPECT_NE(html.find("segment 2-&gt;3: gripper_body vs rail"), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-convergence\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"plot-deformation\""), std::string::npos);  // no objectives to plot
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Debian's chromium, headless: the DOM it builds from the page must hold the plots, and its log
// (stderr with --enable-logging=stderr) must carry no console message at all: the page has no
// script, so any console output means a resource or parse error.
TEST(Report, RendersInHeadlessChromiumWithoutConsoleErrors) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) {
    GTEST_SKIP() << "Debian's chromium is not installed (/usr/bin/chromium): apt-get install chromium "
                    "to run the browser check of report.html";
  }
  const fs::path dir = fs::temp_directory_path() / ("pipegrasp-report-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "profile");
  const fs::path page = dir / "report.html";
  std::ofstream(page) << render_report_html(feasible_data());
  const std::string command =
      "timeout 120 '" + chromium.string() +
      "' --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update "
      "--disable-sync --no-first-run --disable-extensions --enable-logging=stderr --v=0 --user-data-dir='" +
      (dir / "profile").string() + "' --dump-dom 'file://" + page.string() + "' >'" + (dir / "dom.html").string() +
      "' 2>'" + (dir / "log.txt").string() + "'";
  const int raw = std::system(command.c_str());
  const std::string dom = read_file(dir / "dom.html");
  const std::string log = read_file(dir / "log.txt");
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << log;
  for (const char* id : {"plot-convergence", "plot-deformation", "plot-manipulability"}) {
    EXPECT_NE(dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_GE(count(dom, "<svg"), 7);
  EXPECT_GE(count(dom, "<polyline"), 3);
  // Console messages are logged as "CONSOLE(...)" / ":CONSOLE:" lines by chromium's logging.
  EXPECT_EQ(log.find("CONSOLE"), std::string::npos) << log;
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pipegrasp::exporter
