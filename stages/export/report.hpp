#pragma once
// The order report, OUT/<order id>/report.html: one self-contained HTML page (inline CSS and
// SVG, no script, no external resource of any kind) that a browser renders offline.
//
// Contents: the grasp and cost summary; the approach/retreat status; for an infeasible order,
// which waypoints failed and why (unreachable, the colliding pair, the cut segments, the failed
// approach or retreat); a table per waypoint (status, IK solutions, deformation,
// manipulability, joints); SVG plots of the best cost against the number of evaluations (when
// the run has a trace), of the deformation and of the manipulability per waypoint (feasible
// grasps); and the pipe in three orthographic views of the pipe frame (top x–y, front x–z,
// side y–z) with the grasp point, the gripper's approach direction and the sagged shape,
// exaggerated by a factor the page states.
//
// The page is a pure function of ReportData: numbers are printed with a fixed format in the C
// locale, no date, host or path is written, so the same data gives byte-identical pages. The
// report is fed plain data (no evaluator types), so it can be built and tested on its own.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pipegrasp::exporter {

using Vec3 = std::array<double, 3>;

struct ReportWaypoint {
  std::string status;   ///< "ok" | "unreachable" | "colliding"
  std::string contact;  ///< the colliding pair, when colliding
  int ik_solutions = 0;
  int free_solutions = 0;
  /// Set for feasible grasps: the chosen configuration.
  std::optional<std::vector<double>> joints_rad;
  /// For feasible grasps, each objective's value here, parallel to ReportData::objectives.
  std::vector<double> objective_values;
};

/// One objective of the cost, as the report names it.
struct ReportObjective {
  std::string key;     ///< a name for element ids: "deformation" gives id "plot-deformation"
  std::string symbol;  ///< "O2"
  std::string title;   ///< "deformation"
  std::string unit;    ///< "mm"
  double value = 0;    ///< the grasp's value (feasible grasps)
  double weight = 0;
  /// Its per-waypoint values are tabled and plotted.
  bool per_waypoint = false;
};

struct ReportTracePoint {
  std::uint64_t evaluations = 0;
  int constraint_cost = 0;
  std::optional<double> total;  ///< absent while the best grasp is infeasible
};

/// The pipe drawing, everything in the pipe frame (m).
struct ReportPipe {
  struct Section {
    std::string id;
    Vec3 from{}, to{};
    double outer_diameter_m = 0;
  };
  std::vector<Section> sections;
  Vec3 grasp_point{};
  Vec3 approach{};  ///< unit TCP z axis: from the gripper into the pipe
  /// The beam model at rest and displaced under gravity (unscaled), for the sagged shape; empty
  /// when there is none to draw. The report exaggerates the displacement itself.
  std::vector<Vec3> rest_m, displaced_m;
  std::vector<std::array<int, 2>> elements;
  double max_translation_m = 0;
  int shape_waypoint = -1;  ///< the waypoint whose gravity direction the shape shows
};

struct ReportData {
  std::string order_id;
  std::string robot;       ///< robot name
  std::string status;      ///< "optimal" | "infeasible"
  std::string algorithm;
  bool certified = false;
  std::string grasp_label;
  int constraint_cost = 0;
  std::optional<double> total;
  std::vector<ReportObjective> objectives;
  std::uint64_t evaluations = 0;
  std::vector<ReportWaypoint> waypoints;
  std::vector<std::string> cut_segments;
  std::string grasp_failure;     ///< why the grasp cannot be held at all; empty when it can
  std::string approach_status;   ///< "ok" | "failed" | "not_planned"
  std::string approach_failure;
  double approach_distance_mm = 0;
  bool approach_checked = true;
  std::vector<ReportTracePoint> trace;
  ReportPipe pipe;
  std::vector<std::string> program_files;  ///< files written next to the report, by name
};

/// The exaggeration factor of the sagged shape: the largest of 1, 2, 5 × 10^k (k ≥ 0) that
/// draws the largest displacement at most a tenth of the pipe's largest extent; 1 when the
/// pipe does not move.
double sag_scale(const ReportPipe& pipe);

/// The complete page (UTF-8, '\n' line ends).
std::string render_report_html(const ReportData& data);

/// `text` with &, <, >, " and ' replaced by HTML character references.
std::string html_escape(const std::string& text);

}  // namespace pipegrasp::exporter
