// Placeholder until its issue lands; replaced by the real subcommand.
#include <cstdio>

#include "commands.hpp"

namespace flatflight::cli {
int cmd_basin(const Arguments&) {
  std::fprintf(stderr, "flatflight basin: error: not built yet\n");
  return 1;
}
}  // namespace flatflight::cli
