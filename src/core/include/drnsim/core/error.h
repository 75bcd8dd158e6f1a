// Errors. Two tiers, as in Drake: InputError for bad user input (exit code 2, a message that
// names the file, the key or line, the value and what was expected), and DRNSIM_DEMAND for
// internal invariants (a bug in drnsim, never the user's fault).
#pragma once

#include <stdexcept>
#include <string>

namespace drnsim {

/// Bad user input: a scene file, a config, a command-line value. The CLI prints what() and
/// exits with code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Builds the canonical message "FILE:LINE: key 'KEY': got VALUE, expected EXPECTED".
/// `line` is 1-based; 0 omits it. An empty key omits the key part.
std::string FormatInputError(const std::string& file, int line, const std::string& key,
                             const std::string& got, const std::string& expected);

[[noreturn]] void ThrowInputError(const std::string& file, int line, const std::string& key,
                                  const std::string& got, const std::string& expected);

/// Internal invariant violated (a bug): throws std::logic_error with the location.
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);

}  // namespace drnsim

#define DRNSIM_DEMAND(cond) \
  ((cond) ? static_cast<void>(0) : ::drnsim::DemandFailed(#cond, __FILE__, __LINE__))
