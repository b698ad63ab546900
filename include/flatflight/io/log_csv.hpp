#pragma once
// Simulation logs as CSV that PlotJuggler and pandas read directly: one header line, time `t`
// first and monotonic, SI units and radians. Columns (docs/formats.md):
//   t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1..wN,w1_cmd..wN_cmd,<diagnostics>
// position/velocity in the world frame (m, m/s); attitude as the (w, x, y, z) quaternion of
// R_WB, kept in one hemisphere from sample to sample so plots do not jump; body rates (rad/s);
// thrust and moments (N, N m) produced by the rotors' actual speeds; rotor speeds (rad/s),
// actual then commanded (after saturation); then any diagnostic columns.
#include <filesystem>
#include <string>

#include "flatflight/sim/simulator.hpp"

namespace flatflight::io {

std::string log_csv_header(const sim::Log& log);
// A value that is not finite is refused: InputError(column, ..., line) naming the column and
// the line it would have gone on (the simulator keeps a log only up to its last finite state).
std::string log_to_csv(const sim::Log& log);
// Atomic: the file appears complete or not at all.
void write_log_csv(const std::filesystem::path& path, const sim::Log& log);

}  // namespace flatflight::io
