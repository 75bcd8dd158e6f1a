// Physical constants shared by the radio and the radar models.
#pragma once

namespace drnsim::sensing {
/// Speed of light in vacuum (m/s), exact by the SI definition.
inline constexpr double kSpeedOfLight_mps = 299792458.0;
}  // namespace drnsim::sensing
