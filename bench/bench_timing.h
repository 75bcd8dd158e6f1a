// Timing helpers shared by the benchmark programs (docs/performance.md).
#pragma once

#include <benchmark/benchmark.h>
#include <time.h>

#include <cstdint>

namespace drnsim::bench {

/// CPU time of the calling thread, seconds: the benchmarks report CPU, not wall, time, because
/// the shared host's other load moves wall time far more.
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU seconds spent in each side of a paired benchmark.
struct PairedSeconds {
  double a_s = 0;
  double b_s = 0;
};

/// Runs `a` and `b` alternately inside one benchmark (a b, b a, a b, …), timing each in thread
/// CPU time: the host's speed drifts by tens of percent between runs, and interleaving cancels
/// the drift out of the ratio b_s / a_s.
template <class A, class B>
PairedSeconds RunPaired(benchmark::State& state, A&& a, B&& b) {
  PairedSeconds s;
  auto timed = [](auto& f, double& total) {
    const double t0 = ThreadCpuSeconds();
    f();
    total += ThreadCpuSeconds() - t0;
  };
  int64_t round = 0;
  for (auto _ : state) {
    if (round++ % 2 == 0) {
      timed(a, s.a_s);
      timed(b, s.b_s);
    } else {
      timed(b, s.b_s);
      timed(a, s.a_s);
    }
  }
  return s;
}

}  // namespace drnsim::bench
