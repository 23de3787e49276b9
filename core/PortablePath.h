#pragma once
// Paths as committed files may record them: never a machine's absolute path
// (tables, manifests and provenance travel between machines and into git).
#include <filesystem>
#include <string>

namespace navbench {

/// The last component of `path` ("runs/a/" and "/x/runs/a" are both "a"; "" for "/").
inline std::string pathName(const std::string& path) {
  std::filesystem::path p(path);
  if (!p.has_filename()) p = p.parent_path();
  return p.filename().string();
}

/// `arg` as a command line may be recorded: an absolute path inside the
/// working directory becomes relative to it; any other absolute path, its
/// last component; anything else is kept.
inline std::string portableArgument(const std::string& arg) {
  if (arg.empty() || arg[0] != '/') return arg;
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  if (!ec) {
    const std::filesystem::path rel = std::filesystem::path(arg).lexically_relative(cwd);
    if (!rel.empty() && *rel.begin() != "..") return rel.string();
  }
  return pathName(arg);
}

}  // namespace navbench
