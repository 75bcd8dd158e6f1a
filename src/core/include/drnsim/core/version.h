#pragma once

namespace drnsim {
/// The version string printed by `drnsim --version` and stored in every output file.
const char* Version();
}  // namespace drnsim
