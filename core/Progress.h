#pragma once
// Progress of a long run on stderr: a live line redrawn in place on a
// terminal (episodes done/total, running success rate, steps/s, ETA), plain
// log lines every few seconds otherwise (CI logs, redirected output).
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace navbench {

class Progress {
 public:
  enum class Style { Auto, Live, Log, Quiet };

  /// `label` prefixes every line (e.g. the agent name); `total` episodes are
  /// expected in this run, `already_done` of them finished earlier (resume).
  /// Auto picks Live when `out` is a terminal, Log otherwise.
  Progress(std::string label, size_t total, size_t already_done = 0, Style style = Style::Auto,
           std::FILE* out = stderr, double log_interval_s = 10.0);
  ~Progress();

  /// Counts one finished episode. Thread-safe.
  void episodeDone(bool success, int steps);
  /// Prints the final line (idempotent).
  void finish();

  /// The current line's text, without terminal control codes.
  std::string line() const;

 private:
  std::string lineLocked(double elapsed_s) const;
  void draw(bool final_line);

  std::string label_;
  size_t total_;
  size_t done_;
  size_t done_here_ = 0;  // finished in this process (rates use these only)
  size_t successes_ = 0;
  size_t counted_ = 0;
  long long steps_ = 0;
  Style style_;
  std::FILE* out_;
  double log_interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool finished_ = false;
  mutable std::mutex mutex_;
};

/// A duration for progress lines and plans: "1h02m", "3m05s", "12s"; "?"
/// when negative or not finite (no estimate yet).
std::string shortDuration(double seconds);

}  // namespace navbench
