#include "drnsim/core/version.h"

#ifndef DRNSIM_VERSION
#define DRNSIM_VERSION "unknown"
#endif

namespace drnsim {
const char* Version() { return DRNSIM_VERSION; }
}  // namespace drnsim
