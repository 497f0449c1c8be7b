#include "progress_bar.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace nsprc::cli {
namespace {

constexpr int kBarWidth = 20;
// Redrawing more often than this only costs terminal bandwidth.
constexpr std::chrono::milliseconds kRedrawInterval{100};
// Into a log: a line this often, the first after as long.
constexpr std::chrono::seconds kLogInterval{30};

std::string Bar(int done, int total) {
  const int filled = total > 0 ? kBarWidth * done / total : 0;
  std::string bar(filled, '=');
  if (filled < kBarWidth) bar += '>';
  bar.resize(kBarWidth, ' ');
  return "[" + bar + "]";
}

std::string Seconds(double seconds, const char* format) {
  char text[32];
  std::snprintf(text, sizeof text, format, seconds);
  return text;
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::string unit)
    : terminal_(isatty(STDERR_FILENO) == 1),
      label_(std::move(label)),
      unit_(std::move(unit)),
      start_(Clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { Clear(); }

void ProgressBar::Update(int done, int total) {
  const Clock::time_point now = Clock::now();
  if (terminal_ ? drawn_ && done < total && now - last_draw_ < kRedrawInterval
                : done >= total || now - last_draw_ < kLogInterval) {
    return;
  }
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = label_ + ": " + Bar(done, total) + " " + std::to_string(done) + "/" +
                     std::to_string(total) + " " + unit_ + ", " + Seconds(elapsed, "%.1f s");
  if (done > 0 && done < total) {
    // Phases take about equally long, so the rate so far predicts the rest.
    const double left = elapsed * (total - done) / done;
    line += ", ~" + Seconds(std::ceil(left), "%.0f s") + " left";
  }
  if (!terminal_) {
    std::fprintf(stderr, "%s\n", line.c_str());
    return;
  }
  // "\033[K" erases what a longer previous line left to the right.
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::Clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace nsprc::cli
