// The work distribution of a sweep across MPI ranks (docs/scale-out.md, "how units are
// spread"): rank 0 holds the list of pending units and answers requests while its own threads
// work; every other rank asks for one unit at a time per worker thread. Nobody blocks inside
// MPI (which busy-polls in OpenMPI): both sides test for messages and sleep in between, so the
// CPU time of the ranks is the CPU time of the missions. Private to the sweep module.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace drnsim::sweep::internal {

/// A work unit: Monte Carlo run `run` of point `point`.
struct Unit {
  int point = -1;
  int run = -1;
};

/// Rank 0's side. Poll() answers every message waiting and returns at once.
class WorkServer {
 public:
  explicit WorkServer(int size) : size_(size) {}
  /// Answers waiting requests with `next` (false: no unit left, the requester stops) and
  /// collects the final reports. `finished` grows by the units the requesters finished.
  /// Returns the number of messages handled.
  int Poll(const std::function<bool(Unit*)>& next, int64_t* finished);
  /// Every other rank has sent its final report.
  bool AllDone() const { return static_cast<int>(reports_.size()) == size_ - 1; }
  /// The final reports (JSON text), in arrival order.
  const std::vector<std::string>& reports() const { return reports_; }

 private:
  int size_;
  std::vector<std::string> reports_;
};

/// The side of every other rank. Next() may be called from several threads.
class WorkClient {
 public:
  /// The next unit for this rank (false: none left). `finished` = units this rank finished
  /// since its last request (progress reports on rank 0).
  bool Next(int64_t finished, Unit* unit);
  /// The final report (JSON text) once this rank's workers are done; main thread.
  void Done(const std::string& report);

 private:
  std::mutex mutex_;
  bool exhausted_ = false;
};

}  // namespace drnsim::sweep::internal
