#pragma once
// A thread-safe progress bar with an ETA on stderr, drawn only when stderr is a terminal.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace gpcddp::apps {

/// "12.3s", "4m05s", "2h03m00s" (negative or NaN: "0.0s").
std::string formatDuration(double seconds);

class ProgressBar {
 public:
  ProgressBar(std::string label, long total);
  ~ProgressBar();
  /// Thread-safe; redraws at most every 100 ms.
  void advance(long amount = 1);
  void finish();
  bool enabled() const { return enabled_; }

 private:
  void draw(long done);
  std::string label_;
  long total_;
  std::atomic<long> done_{0};
  bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace gpcddp::apps
