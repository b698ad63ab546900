#include <cstdio>
#include "commands.hpp"
namespace flatflight::cli {
int cmd_sim(const Arguments&) { return 1; }
}
