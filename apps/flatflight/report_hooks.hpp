#pragma once
// What the commands add to their outputs for the run report (io/report.hpp): writing
// report.html after the outputs, and the few inputs a report needs that a command computes
// with the library (the flatness map along a planned trajectory, the basin guarantee's
// boundary). docs/report.md is the contract.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "flatflight/control/geometric.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/io/report.hpp"
#include "flatflight/model/vehicle.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::cli {

// Writes DIR/report.html (or `output`) and prints "report: PATH". Returns 0, or 1 after one
// "error:" line on stderr when the report cannot be built. Without the bundle it prints why
// on stderr and returns 0: the run's own outputs stand.
int write_run_report(const std::string& command, const std::filesystem::path& dir,
                     const io::ReportOptions& options = {},
                     const std::optional<std::filesystem::path>& output = {});

// Adds report.html, built from the files staged in `outputs`, to the set, so that the report
// is committed with the outputs it shows. Returns 0, or 1 after one "error:" line on stderr
// when the report cannot be built (the set is then committed without it). Without the
// bundle it prints why on stderr and returns 0.
int add_run_report(const std::string& command, io::OutputSet& outputs,
                   const io::ReportOptions& options = {});

// A waypoint file's world for the report: WAYPOINTS' sibling STEM.world.json (docs/report.md),
// when it exists; copy_world_beside copies it to DIR/world.json and returns whether it did.
std::optional<std::filesystem::path> world_beside(const std::filesystem::path& waypoints);
bool copy_world_beside(const std::filesystem::path& waypoints, const std::filesystem::path& dir);

// The flatness map along a trajectory, `flatflight flat`'s columns, at `count` evenly spaced
// times; singular samples are left out.
io::ReportTable flat_samples(const trajectory::PiecewisePolynomial& trajectory,
                             const model::Vehicle& vehicle, long count);

// The report options of a planned trajectory (kind plan): its flatness samples and a summary
// with the feasibility verdict for `vehicle`. `trajectory_file` is named in the summary.
io::ReportOptions plan_report_options(const trajectory::PiecewisePolynomial& trajectory,
                                      const model::Vehicle& vehicle, const std::string& source,
                                      const std::string& trajectory_file);

// The boundary of the basin guarantees in the (initial attitude error, |w(0)|) plane, from
// control::basin_margins at R = exp(angle e1), R_des = I: for each angle, the largest |e_w|
// that the tracking (Psi < 1) and the attitude-only (Psi < 2) inequality admit (0 beyond).
// summary.json's "guarantee_boundary": {angle: [...] rad, tracking_omega, attitude_omega}.
nlohmann::json basin_guarantee_boundary(const model::Vehicle& vehicle,
                                        const control::GeometricGains& gains);

// Runs the figures script (apps/report/figures.py, embedded) with python3 on a report:
// PNG and SVG of every plot into out_dir. Returns 0, or 1 after an "error:" line.
int write_figures(const std::string& command, const std::filesystem::path& report,
                  const std::filesystem::path& out_dir);

}  // namespace flatflight::cli
