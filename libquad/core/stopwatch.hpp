#pragma once
// Wall-clock seconds of the stage timings (the pipeline's and the tools').
#include <chrono>

namespace lq {

class Stopwatch {
 public:
  // Seconds since the last lap (or the start), and a new lap begins.
  double lap() {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - lap_).count();
    lap_ = now;
    return seconds;
  }
  double total() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now(), lap_ = start_;
};

}  // namespace lq
