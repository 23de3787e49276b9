#include "metrics/RunLog.h"

#include "core/Error.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace navbench::metrics {

namespace fs = std::filesystem;

RunLogContents readRunLog(const fs::path& file, bool missing_ok) {
  RunLogContents contents;
  contents.file = file;
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    if (missing_ok) return contents;
    fail("run log '{}' does not exist", file.string());
  }
  if (fs::is_directory(file, ec)) fail("run log '{}' is a directory, not a file", file.string());
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot open run log '{}': {}", file.string(), std::strerror(errno));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  std::size_t pos = 0;
  std::size_t line_number = 0;
  while (pos < text.size()) {
    ++line_number;
    const std::size_t newline = text.find('\n', pos);
    const bool complete = newline != std::string::npos;
    const std::string line = text.substr(pos, complete ? newline - pos : std::string::npos);
    if (!complete) {
      // A kill mid-write leaves a fragment without '\n'; it never counts, even
      // if it happens to parse, so the resumed run rewrites the whole line.
      contents.truncated_tail = fmt::format(
          "{}:{}: last line is incomplete ({} bytes, no newline): an episode cut off mid-write",
          file.string(), line_number, line.size());
      break;
    }
    pos = newline + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      contents.good_bytes = pos;
      continue;
    }
    EpisodeResult record;
    try {
      record = parseEpisodeResult(line);
    } catch (const Error& e) {
      fail("{}:{}: bad record: {}", file.string(), line_number, e.what());
    }
    contents.good_bytes = pos;
    std::string key = record.key();
    if (!contents.finished_keys.insert(key).second) {
      ++contents.duplicates;
      continue;
    }
    contents.records.push_back(std::move(record));
  }
  return contents;
}

RunLogContents readRunDir(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) fail("run directory '{}' does not exist", run_dir.string());
  return readRunLog(run_dir / kRunLogFileName);
}

RunLog::RunLog(const fs::path& run_dir, Mode mode, Options options)
    : file_(run_dir / options.file_name), options_(options) {
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec) fail("cannot create run directory '{}': {}", run_dir.string(), ec.message());

  RunLogContents found = readRunLog(file_, /*missing_ok=*/true);
  if (mode == Mode::Create && (!found.records.empty() || found.duplicates > 0)) {
    fail("'{}' already holds {} episode records: resume the run or choose a new directory",
         file_.string(), found.records.size());
  }
  if (mode == Mode::Create) found = RunLogContents{};
  if (fs::exists(file_, ec)) {
    // Cut a partial last line (Resume) or leftovers (Create) before appending.
    const std::uintmax_t size = fs::file_size(file_, ec);
    if (!ec && size != found.good_bytes && ::truncate(file_.c_str(), static_cast<off_t>(found.good_bytes)) != 0) {
      fail("cannot truncate '{}' to {} bytes: {}", file_.string(), found.good_bytes,
           std::strerror(errno));
    }
  }
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot open '{}' for appending: {}", file_.string(), std::strerror(errno));
  keys_ = found.finished_keys;
  existing_ = std::move(found);
  existing_.file = file_;
}

RunLog::~RunLog() {
  if (fd_ >= 0) ::close(fd_);
}

bool RunLog::append(const EpisodeResult& record) {
  // Serialize outside the lock; the JSON never contains a raw newline.
  const std::string line = toJsonLine(record) + "\n";
  std::string key = record.key();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!keys_.insert(std::move(key)).second) return false;
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot append to '{}': {}", file_.string(), std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (options_.fsync_each && ::fsync(fd_) != 0) {
    fail("cannot fsync '{}': {}", file_.string(), std::strerror(errno));
  }
  ++appended_;
  return true;
}

std::size_t RunLog::appended() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return appended_;
}

}  // namespace navbench::metrics
