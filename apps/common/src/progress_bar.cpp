#include "gpcddp/apps/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace gpcddp::apps {

std::string formatDuration(double seconds) {
  char text[32];
  if (!(seconds >= 0.0)) seconds = 0.0;
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%4.1fs", seconds);
  } else {
    const long total = static_cast<long>(seconds + 0.5);
    if (total < 3600)
      std::snprintf(text, sizeof text, "%ldm%02lds", total / 60, total % 60);
    else
      std::snprintf(text, sizeof text, "%ldh%02ldm%02lds", total / 3600, (total / 60) % 60,
                    total % 60);
  }
  return text;
}

ProgressBar::ProgressBar(std::string label, long total)
    : label_(std::move(label)), total_(total), enabled_(::isatty(STDERR_FILENO) == 1) {
  start_ = lastDraw_ = std::chrono::steady_clock::now();
  if (enabled_) draw(0);
}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::advance(long amount) {
  const long done = done_.fetch_add(amount) + amount;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (now - lastDraw_ < std::chrono::milliseconds(100) && done < total_) return;
  lastDraw_ = now;
  draw(done);
}

void ProgressBar::draw(long done) {
  constexpr int width = 30;
  const double fraction =
      total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(fraction * width);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta =
      done > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  std::fprintf(stderr, "\r%-14s [%s] %ld/%ld  %s elapsed, ETA %s ", label_.c_str(), bar.c_str(),
               done, total_, formatDuration(elapsed).c_str(), formatDuration(eta).c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) {
    std::lock_guard<std::mutex> lock(mutex_);
    draw(done_.load());
    std::fprintf(stderr, "\n");
  }
}

}  // namespace gpcddp::apps
