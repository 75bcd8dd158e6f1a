// The replay viewer's static site (docs/viewer.md): index.html, the bundled front-end
// (viewer.js, three.js inside), building.glb, and the run's arrays as little-endian typed-array
// files data/NAME.bin, each also wrapped as base64 in data/NAME.js so that the page works when
// opened from disk (file://, where fetch() of local files is blocked), plus manifest.json
// (shapes, dtypes, byte counts, checksums, curves, metadata) and its script twin
// data/manifest.js.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "drnsim/viewer/run_dir.h"

namespace drnsim::viewer {

struct SiteReport {
  std::string index_html;  ///< path of the page
  size_t data_bytes = 0;   ///< bytes of typed-array data (before base64)
  int arrays = 0;          ///< number of data files
};

/// Writes the site for `data` into `out_dir` (created; files replaced atomically).
SiteReport WriteSite(const RunData& data, const std::string& out_dir);

/// Writes an index.html into `out_dir` that shows `message` in a visible error box (what
/// `drnsim view` leaves behind when the run directory is bad).
void WriteErrorSite(const std::string& out_dir, const std::string& message);

/// 32-bit FNV-1a of `bytes` (the page checks each data file against the manifest).
uint32_t Fnv1a32(std::string_view bytes);
/// Standard base64 (RFC 4648, with padding).
std::string Base64(std::string_view bytes);

/// The embedded front-end, generated at build time from src/viewer/web (web_assets.cc).
std::string_view ViewerBundleJs();
std::string_view ViewerIndexHtml();

}  // namespace drnsim::viewer
