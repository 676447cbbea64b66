#pragma once
// A one-line progress display on stderr for sweeps that take longer than about a second:
// sweep, temperature, energy, accepted fraction. Silent with --quiet and when stderr is not a
// terminal (pipelines and logs get only the final summary).

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "mrfmesh/smooth.h"

namespace mrfmesh::cli {

class Progress {
 public:
  Progress(bool quiet, int total) : enabled_(!quiet && isatty(STDERR_FILENO)), total_(total) {}
  ~Progress() {
    if (shown_) std::fputc('\n', stderr);
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void operator()(const SweepRecord& r) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\rsweep %d/%d  T %.4g  energy %.6g  accepted %.1f%%   ", r.sweep, total_, r.temperature,
                 r.energy.total(), 100.0 * r.accepted_fraction);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int total_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

}  // namespace mrfmesh::cli
