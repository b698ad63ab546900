#pragma once
// The run report: one self-contained HTML file (report.html) that shows a run's outputs:
// a summary table (criteria, tracking errors, limits reached), a 3D replay of the vehicles,
// reference and obstacles, time plots against the limits, and for a planned trajectory or a
// basin study the plots of its own kind. It opens offline from disk: the JavaScript (plotly,
// three.js and the report's code, bundled from apps/report at build time) and the data are
// inlined. The input contract (which files of a run folder are read, which keys) is
// docs/report.md; everything in it is optional except the minimum each kind needs.
//
// Data flow: report_data_json reads the folder (src/io/report_inputs.*: files to values,
// errors naming file, line and key) and lays out the page's data (decimated series; derived
// display quantities, such as tilt from the quaternion, named as such); report_html inlines
// it, escaped, into the bundle's template.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flatflight::io {

// Named columns of equal length, e.g. a CSV file's.
struct ReportTable {
  std::string source;  // file name for messages and the report's notes
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // Index of a column, or -1.
  int find(std::string_view name) const;
};

enum class ReportKind { kAuto, kFly, kPlan, kBasin, kRun };
// "fly", "plan", "basin", "run"; InputError("kind") otherwise.
ReportKind parse_report_kind(std::string_view name);
const char* to_string(ReportKind kind);

struct ReportOptions {
  ReportKind kind = ReportKind::kAuto;  // kAuto: summary.json's "kind", else from the files
  // The run's summary as JSON text; replaces DIR/summary.json when set (a face that has not
  // written one, e.g. plan).
  std::optional<std::string> summary_json;
  // kPlan: the flatness map sampled along the trajectory, in the columns `flatflight flat`
  // writes (t, x..sz, yaw.., qw..qz, wx..wz, dwx..dwz, thrust.., mx..mz, f1..fN).
  std::optional<ReportTable> flat_samples;
  // A world file (docs/report.md) read instead of DIR/world.json.
  std::optional<std::filesystem::path> world;
  // Display decimation: each time series keeps the minimum and the maximum of each of
  // plot_buckets equal runs of samples (so no extreme is dropped); the replay keeps at most
  // max_frames evenly spaced samples; the basin scatter at most max_scatter trials per
  // outcome (every counter-example is kept).
  std::size_t plot_buckets = 600;
  std::size_t max_frames = 2500;
  std::size_t max_scatter = 4000;
};

// Reads the run folder `dir` per the input contract and returns the report's data (JSON
// text, the schema the front-end reads; docs/report.md). Throws InputError naming the file,
// line and key for malformed input (a non-numeric log cell, a missing required column, a
// key of the wrong type); missing optional files are listed in the report's notes.
std::string report_data_json(const std::filesystem::path& dir, const ReportOptions& options = {});

// True when the front-end bundle was built into this library (node and npm at build time).
bool report_bundle_available();
// What to do when it is not.
const char* report_bundle_missing_message();

// The self-contained page: the bundle's template with `data_json` inlined as a JSON script
// block. Throws std::runtime_error(report_bundle_missing_message()) without the bundle.
std::string report_html(std::string_view data_json);

// report_data_json + report_html, written atomically to dir/report.html (or `output`).
// Returns the path written.
std::filesystem::path write_report(const std::filesystem::path& dir,
                                   const ReportOptions& options = {},
                                   const std::optional<std::filesystem::path>& output = {});

// The matplotlib script that turns a report into PNG and SVG figures (apps/report/figures.py),
// embedded with the bundle; empty without it. Run as: python3 - REPORT.html OUT_DIR.
std::string_view report_figures_script();

// JSON text safe inside an HTML <script> element: every '<' becomes the JSON escape \u003c,
// so neither "</script" nor "<!--" can occur; JSON.parse reads the same value.
std::string escape_json_for_script(std::string_view json);

// The display decimation of one series: indices (ascending, unique) of the first and last
// samples and of the minimum and the maximum of each of `buckets` equal runs of samples;
// every index when the series has no more than 2 buckets + 2 samples.
std::vector<std::size_t> min_max_indices(const std::vector<double>& values, std::size_t buckets);

}  // namespace flatflight::io
