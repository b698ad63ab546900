#include "flatflight/io/report.hpp"

#include <stdexcept>

#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io {

namespace detail {
// Generated at build time from apps/report (cmake/report.cmake): the bundled HTML template
// and the figures script, or empty views when the front-end could not be built.
std::string_view report_template_text();
std::string_view report_figures_text();
}  // namespace detail

namespace {
constexpr std::string_view kDataMarker = "<!--FLATFLIGHT_REPORT_DATA-->";
}

bool report_bundle_available() {
  return !detail::report_template_text().empty();
}

const char* report_bundle_missing_message() {
  return "this flatflight was built without the report's front-end (apps/report needs node and "
         "npm at build time): run scripts/setup, then reconfigure and rebuild";
}

std::string_view report_figures_script() {
  return detail::report_figures_text();
}

std::string escape_json_for_script(std::string_view json) {
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string report_html(std::string_view data_json) {
  const std::string_view page = detail::report_template_text();
  if (page.empty()) throw std::runtime_error(report_bundle_missing_message());
  const std::size_t at = page.find(kDataMarker);
  if (at == std::string_view::npos) {
    throw std::runtime_error("the report template has no data marker (a broken build)");
  }
  std::string out;
  out.reserve(page.size() + data_json.size() + 128);
  out.append(page.substr(0, at));
  out += "<script type=\"application/json\" id=\"ff-data\">";
  out += escape_json_for_script(data_json);
  out += "</script>";
  out.append(page.substr(at + kDataMarker.size()));
  return out;
}

std::filesystem::path write_report(const std::filesystem::path& dir, const ReportOptions& options,
                                   const std::optional<std::filesystem::path>& output) {
  if (!report_bundle_available()) throw std::runtime_error(report_bundle_missing_message());
  const std::filesystem::path path = output.value_or(dir / "report.html");
  write_file_atomically(path, report_html(report_data_json(dir, options)));
  return path;
}

}  // namespace flatflight::io
