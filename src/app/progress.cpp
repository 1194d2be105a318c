#include "progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace liraco::app {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr int kBarWidth = 24;

}  // namespace

Progress::Progress(std::string label, std::size_t total)
    : Progress(std::move(label), total, isatty(STDERR_FILENO) == 1, stderr) {}

Progress::Progress(std::string label, std::size_t total, bool terminal, std::FILE* out)
    : label_(std::move(label)), total_(total), terminal_(terminal), out_(out), start_s_(now_s()) {}

std::string Progress::duration(double seconds) {
  char text[32];
  if (seconds < 10.0) {
    std::snprintf(text, sizeof text, "%.1fs", seconds);
  } else if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%.0fs", seconds);
  } else if (seconds < 3600.0) {
    const long whole = std::lround(seconds);
    std::snprintf(text, sizeof text, "%ldm%02lds", whole / 60, whole % 60);
  } else {
    const long minutes = std::lround(seconds / 60.0);
    std::snprintf(text, sizeof text, "%ldh%02ldm", minutes / 60, minutes % 60);
  }
  return text;
}

std::string Progress::describe(const std::string& label, std::size_t done, std::size_t total, double elapsed_s,
                               int bar_width) {
  const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
  std::ostringstream text;
  text << label << ' ' << done << '/' << total << " (" << static_cast<int>(std::floor(100.0 * share)) << "%)";
  if (bar_width > 0) {
    const int filled = static_cast<int>(std::floor(share * bar_width));
    text << " [" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(bar_width - filled), '-') << ']';
  }
  text << ' ' << duration(elapsed_s) << " elapsed";
  if (done > 0 && done < total)
    text << ", " << duration(elapsed_s * static_cast<double>(total - done) / static_cast<double>(done)) << " left";
  return text.str();
}

void Progress::update(std::size_t done) {
  if (total_ == 0) return;
  const double t = now_s();
  const bool last = done >= total_;
  const double interval_s = terminal_ ? 0.2 : 1.0;
  if (last_print_s_ >= 0.0 && t - last_print_s_ < interval_s && !last) return;
  last_print_s_ = t;
  const std::string text = describe(label_, done, total_, t - start_s_, terminal_ ? kBarWidth : 0);
  if (terminal_) {
    std::fprintf(out_, "\r%s   ", text.c_str());
    drawn_ = true;
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

std::function<void(std::size_t, std::size_t)> Progress::callback() {
  return [this](std::size_t done, std::size_t total) {
    set_total(total);
    update(done);
  };
}

void Progress::finish() {
  if (terminal_ && drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
  start_s_ = now_s();
  last_print_s_ = -1.0;
}

}  // namespace liraco::app
