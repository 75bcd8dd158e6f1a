#include "drnsim/core/npy.h"

#include <bit>
#include <cstdint>
#include <cstring>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"

namespace drnsim {

std::string NpyBytes(std::span<const double> data, const std::vector<size_t>& shape) {
  static_assert(std::endian::native == std::endian::little, "NPY '<f8' needs little endian");
  size_t count = 1;
  for (size_t n : shape) count *= n;
  DRNSIM_DEMAND(count == data.size());

  std::string dims;
  for (size_t i = 0; i < shape.size(); ++i) dims += std::to_string(shape[i]) + ", ";
  if (shape.size() > 1) dims.resize(dims.size() - 2);   // (25, 50); a 1-tuple keeps its comma
  if (shape.size() == 1) dims.resize(dims.size() - 1);  // (7,)
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + dims + "), }";
  // magic (6) + version (2) + header length (2) + header + '\n' ≡ 0 (mod 64).
  const size_t prefix = 10;
  size_t total = prefix + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  DRNSIM_DEMAND(header.size() <= 65535);

  std::string out;
  out.reserve(prefix + header.size() + data.size() * sizeof(double));
  out += "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  const auto len = static_cast<uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += header;
  const size_t offset = out.size();
  out.resize(offset + data.size() * sizeof(double));
  if (!data.empty()) std::memcpy(out.data() + offset, data.data(), data.size() * sizeof(double));
  return out;
}

void WriteNpy(const std::string& path, std::span<const double> data,
              const std::vector<size_t>& shape) {
  WriteFileAtomic(path, NpyBytes(data, shape));
}

}  // namespace drnsim
