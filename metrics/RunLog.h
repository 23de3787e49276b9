#pragma once
// RunLog: RUN_DIR/episodes.jsonl, one EpisodeResult per line, appended and
// flushed as each episode finishes so that a kill loses only the episodes in
// flight.
//
// Crash safety: a record and its '\n' go out in one write(2) on an O_APPEND
// descriptor, so a kill leaves at most one partial line, at the end, without
// its '\n'. The reader treats such a final fragment as "in flight" (reported,
// its episode redone); any complete line that does not parse is corruption and
// an error naming the file and line. Opening for resume cuts the fragment off
// so new records start on a clean line.
#include "metrics/EpisodeResult.h"

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

namespace navbench::metrics {

/// File name of the run log inside a run directory.
inline constexpr const char* kRunLogFileName = "episodes.jsonl";

/// What a run log holds.
struct RunLogContents {
  std::filesystem::path file;
  /// Unique records in file order; for a duplicated key the first is kept.
  std::vector<EpisodeResult> records;
  /// key() of every record: the episodes --resume skips.
  std::unordered_set<std::string> finished_keys;
  /// Records dropped because their key was already seen.
  std::size_t duplicates = 0;
  /// Set when the file ended in a fragment without '\n' (a write cut off by a
  /// kill): says which line and why; that episode must be redone.
  std::optional<std::string> truncated_tail;
  /// Bytes up to and including the last complete line.
  std::uintmax_t good_bytes = 0;

  /// True if the episode with this key is already recorded.
  bool finished(const std::string& key) const { return finished_keys.count(key) != 0; }
};

/// Reads a run log. A missing file throws unless `missing_ok` (then the
/// contents are empty). Blank lines are skipped. Throws navbench::Error
/// "FILE:LINE: ..." for a complete line that is not a valid record.
RunLogContents readRunLog(const std::filesystem::path& file, bool missing_ok = false);

/// Reads RUN_DIR/episodes.jsonl (missing file: error naming it).
RunLogContents readRunDir(const std::filesystem::path& run_dir);

/// Thread-safe appender for one run log.
class RunLog {
 public:
  enum class Mode {
    Create,  ///< new run: error if the log already holds records (use Resume)
    Resume,  ///< continue: read what is there, cut a truncated tail, append after it
  };

  struct Options {
    /// fsync(2) after every record: survives power loss, not only a kill.
    /// Costs about a millisecond per episode; turn off for tests and benchmarks.
    bool fsync_each = true;
    /// The log's name inside the directory (an MPI rank writes its own).
    std::string file_name = kRunLogFileName;
  };

  /// Opens RUN_DIR/episodes.jsonl, creating RUN_DIR if needed. In Resume mode
  /// the existing records are available from existing(). Throws navbench::Error.
  RunLog(const std::filesystem::path& run_dir, Mode mode, Options options);
  RunLog(const std::filesystem::path& run_dir, Mode mode) : RunLog(run_dir, mode, Options{}) {}
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// Appends one record as one line and flushes it to the OS (and disk with
  /// fsync_each). Safe to call from several threads. A record whose key is
  /// already in the log is not written again; returns false then.
  bool append(const EpisodeResult& record);

  /// What the log held when opened (empty for Mode::Create).
  const RunLogContents& existing() const { return existing_; }
  /// Path of the log file.
  const std::filesystem::path& file() const { return file_; }
  /// Records appended through this object.
  std::size_t appended() const;

 private:
  std::filesystem::path file_;
  Options options_;
  RunLogContents existing_;
  int fd_ = -1;
  mutable std::mutex mutex_;
  std::unordered_set<std::string> keys_;  // every key in the file, guarded by mutex_
  std::size_t appended_ = 0;
};

}  // namespace navbench::metrics
