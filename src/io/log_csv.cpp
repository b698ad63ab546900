#include "flatflight/io/log_csv.hpp"

#include "csv_text.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::io {

std::string log_csv_header(const sim::Log& log) {
  std::string h = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz";
  for (int i = 1; i <= log.rotor_count; ++i) h += ",w" + std::to_string(i);
  for (int i = 1; i <= log.rotor_count; ++i) h += ",w" + std::to_string(i) + "_cmd";
  for (const auto& name : log.diagnostic_names) h += "," + name;
  return h;
}

std::string log_to_csv(const sim::Log& log) {
  std::string out = log_csv_header(log) + "\n";
  out.reserve(out.size() + log.samples.size() * 400);
  // Column names for the refusal of a non-finite value (the header split at its commas).
  std::vector<std::string> names;
  for (std::size_t a = 0, b = 0; b != std::string::npos; a = b + 1) {
    b = out.find_first_of(",\n", a);
    if (b == std::string::npos || out[b] == '\n') {
      names.push_back(out.substr(a, b == std::string::npos ? b : b - a));
      break;
    }
    names.push_back(out.substr(a, b - a));
  }
  const std::size_t nd = log.diagnostic_names.size();
  Eigen::Vector4d previous(1.0, 0.0, 0.0, 0.0);
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const sim::LogSample& s = log.samples[k];
    Eigen::Vector4d q = math::quaternion_wxyz_from_rotation(s.state.R_WB);
    if (k > 0 && q.dot(previous) < 0.0) q = -q;
    previous = q;
    const int line = static_cast<int>(k) + 2;
    std::size_t column = 0;
    auto put = [&](double v) {
      const std::string& name = column < names.size() ? names[column] : names.back();
      detail::append_csv_number(out, v, name, line, column == 0);
      ++column;
    };
    put(s.t);
    for (int i = 0; i < 3; ++i) put(s.state.position[i]);
    for (int i = 0; i < 3; ++i) put(s.state.velocity[i]);
    for (int i = 0; i < 4; ++i) put(q[i]);
    for (int i = 0; i < 3; ++i) put(s.state.omega_B[i]);
    for (int i = 0; i < 4; ++i) put(s.wrench[i]);
    for (Eigen::Index i = 0; i < s.state.rotor_speeds.size(); ++i) put(s.state.rotor_speeds[i]);
    for (Eigen::Index i = 0; i < s.rotor_setpoints.size(); ++i) put(s.rotor_setpoints[i]);
    for (std::size_t i = 0; i < nd; ++i) put(log.diagnostics[k * nd + i]);
    out += '\n';
  }
  return out;
}

void write_log_csv(const std::filesystem::path& path, const sim::Log& log) {
  write_file_atomically(path, detail::naming_file(path, [&] { return log_to_csv(log); }));
}

}  // namespace flatflight::io
