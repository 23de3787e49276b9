#include "core/Progress.h"

#include <fmt/format.h>

#include <cmath>

#include <unistd.h>

namespace navbench {

namespace {

std::string formatDuration(double s) {
  if (!(s >= 0.0) || s > 1e7) return "--:--";
  const long long t = static_cast<long long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{:02}:{:02}", t / 60, t % 60);
}

}  // namespace

std::string shortDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long t = std::llround(seconds);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

Progress::Progress(std::string label, size_t total, size_t already_done, Style style, std::FILE* out,
                   double log_interval_s)
    : label_(std::move(label)),
      total_(total),
      done_(already_done),
      style_(style),
      out_(out),
      log_interval_s_(log_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  if (style_ == Style::Auto) style_ = ::isatty(::fileno(out_)) ? Style::Live : Style::Log;
}

Progress::~Progress() { finish(); }

void Progress::episodeDone(bool success, int steps) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  ++done_here_;
  ++counted_;
  successes_ += success ? 1 : 0;
  steps_ += steps;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  // A terminal redraws at most 10x a second; a log gets a line per interval.
  if ((style_ == Style::Live && since >= 0.1) || (style_ == Style::Log && since >= log_interval_s_)) {
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(true);
}

std::string Progress::line() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lineLocked(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

std::string Progress::lineLocked(double elapsed) const {
  const double eps = elapsed > 0 ? done_here_ / elapsed : 0.0;
  const double sps = elapsed > 0 ? steps_ / elapsed : 0.0;
  const double eta = eps > 0 ? (total_ > done_ ? (total_ - done_) / eps : 0.0) : -1.0;
  // The running success rate covers this session's episodes only.
  const std::string rate = counted_ ? fmt::format("{:.1f}%", 100.0 * successes_ / counted_) : "-";
  return fmt::format("{}: {}/{} episodes, success {}, {:.0f} steps/s, {:.2f} episodes/s, elapsed {}, ETA {}",
                     label_, done_, total_, rate, sps, eps, formatDuration(elapsed), formatDuration(eta));
}

void Progress::draw(bool final_line) {
  if (style_ == Style::Quiet) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string text = lineLocked(elapsed);
  if (style_ == Style::Live) {
    // \r + "erase line" redraws in place; the final line keeps its newline.
    std::fprintf(out_, "\r\033[2K%s%s", text.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

}  // namespace navbench
