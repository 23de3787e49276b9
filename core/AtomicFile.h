#pragma once
// The one way navbench writes a file that must never be seen half-written
// (manifests, checkpoints, tables, records' sidecars): into PATH.tmp, then
// renamed over PATH, so a reader finds the old file or the whole new one.
#include <functional>
#include <string>

namespace navbench {

/// Writes `text` to `path` atomically. Throws navbench::Error naming the
/// file when it cannot be written or renamed.
void writeFileAtomic(const std::string& path, const std::string& text);

/// Atomically produces `path` with `write`, which writes the file whose name
/// it is given (PATH.tmp; e.g. torch::save), renamed over `path` after it
/// returns. Throws navbench::Error naming the file when the rename fails;
/// what `write` throws goes through, leaving `path` as it was.
void writeFileAtomicWith(const std::string& path, const std::function<void(const std::string& tmp)>& write);

}  // namespace navbench
