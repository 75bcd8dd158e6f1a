// NPY files (NumPy format 1.0) for matrices and tables: little-endian float64, C order.
// The header is the dict {'descr': '<f8', 'fortran_order': False, 'shape': (...), } padded with
// spaces and a newline so that the data starts on a 64-byte boundary (hence 16-aligned), as
// numpy.save writes it; numpy.load reads it back.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace drnsim {

/// The bytes of an NPY file holding `data` (row-major) with shape `shape`; the product of
/// the shape must equal data.size() (a 0-d shape {} holds one value).
std::string NpyBytes(std::span<const double> data, const std::vector<size_t>& shape);

/// NpyBytes written atomically (WriteFileAtomic) to `path`.
void WriteNpy(const std::string& path, std::span<const double> data,
              const std::vector<size_t>& shape);

}  // namespace drnsim
