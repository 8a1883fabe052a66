#pragma once
// The order report, OUT/<order id>/report.html: one self-contained HTML page (inline CSS, SVG
// and scripts, no external resource of any kind) that a browser renders offline from file://.
//
// Contents: the grasp and cost summary (the status says what is known: a certified optimum, the
// best grasp found, or infeasible; programs are linked); the approach/retreat status; for an infeasible order,
// which waypoints failed and why (unreachable, the colliding pair, the cut segments, the failed
// approach or retreat); a table per waypoint (status, IK solutions, deformation,
// manipulability, joints); SVG plots of the best cost against the number of evaluations (when
// the run has a trace), of the deformation and of the manipulability per waypoint (feasible
// grasps), of the Pareto front projected on each pair of objectives with the weighted optimum
// marked (when the run found the front); and the pipe in three orthographic views of the pipe frame (top x–y, front x–z,
// side y–z) with the grasp point, the gripper's approach direction and the sagged shape,
// exaggerated by a factor the page states; and a WebGL view (three.js) of the cell, the robot,
// the gripper and the pipe playing the job frame by frame, with a slider and orbit controls.
// Once drawn, the view lists its objects in #scene-objects and counts the drawn pixels of the
// first frame in the canvas's data-drawn-pixels, so a headless browser can check it.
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
  /// Set for feasible grasps: the chosen configuration of the arm.
  std::optional<std::vector<double>> joints_rad;
  /// On a rail: where the carriage stands (mm; a free carriage's only for feasible grasps).
  std::optional<double> carriage_mm;
  /// For feasible grasps, each objective's value here, parallel to ReportData::objectives.
  std::vector<double> objective_values;
  /// Where the waypoint is: the pipe frame's origin and roll, pitch, yaw (deg) in the world,
  /// and the TCP the grasp puts there (world, m), with its distance from the robot's base.
  Vec3 pipe_position_m{}, pipe_rpy_deg{}, tcp_position_m{};
  double tcp_from_base_m = 0;
  /// How far out of reach an unreachable waypoint is, as a phrase ("1953.4 mm beyond the
  /// arm's reach").
  std::string reach;
};

/// What blocks an order: why the grasps the search evaluated in full failed (result.json's
/// `blocking`).
struct ReportBlocking {
  std::uint64_t grasps = 0, infeasible = 0, gripper_cannot_hold = 0, approach_failed = 0;
  struct Waypoint {
    std::uint64_t unreachable = 0, colliding = 0;
  };
  std::vector<Waypoint> waypoints;
  struct Count {
    std::string name;
    std::uint64_t grasps = 0;
  };
  std::vector<Count> segments_cut;
  std::vector<Count> pairs;  ///< those that block most, most first
  std::uint64_t pairs_total = 0;
  std::string nearest_miss;  ///< its grasp label; empty when every grasp was feasible
  int nearest_miss_cost = 0;
  std::vector<std::string> nearest_miss_violations;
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

/// One solid of the 3D view, in the world frame (m).
struct ReportSolid {
  enum class Shape { box, cylinder, sphere };
  std::string name;
  std::string group;  ///< "cell", "robot", "gripper" or "pipe": its colour and legend
  Shape shape = Shape::box;
  Vec3 size{};        ///< box: edge lengths; cylinder: radius, length (along its z); sphere: radius
  /// World poses, 3 × 4 row-major [R | p]: one for a solid that stands still, else one per frame.
  std::vector<std::array<double, 12>> poses;
};

/// The 3D view: the cell, the robot's and the gripper's collision primitives and the pipe at
/// every frame of the motion (home, pre-grasp, approach, grasp, path, release, retreat, home).
struct ReportScene {
  std::vector<std::string> frames;  ///< one label per frame, e.g. "3: grasp"
  std::vector<ReportSolid> solids;
  /// three.js and its OrbitControls (Debian's libjs-three), inlined so that the page works
  /// offline from file://; without them the page says the view is unavailable.
  std::string three_js, orbit_controls_js;
  std::string unavailable;  ///< why there is no view (empty when there is one)
};

struct ReportData {
  std::string order_id;
  std::string robot;       ///< robot name
  std::string status;      ///< "certified_optimum" | "best_found" | "infeasible"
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
  /// The Pareto front (exhaustive search with --pareto): each point's objective values,
  /// parallel to `objectives`; absent without one.
  std::optional<std::vector<std::vector<double>>> pareto_front;
  std::uint64_t pareto_reachable = 0;  ///< the reachable grasps the front was found among
  ReportPipe pipe;
  std::vector<std::string> program_files;  ///< files written next to the report, by name
  std::optional<ReportBlocking> blocking;
  ReportScene scene;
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
