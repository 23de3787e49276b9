#include "core/AtomicFile.h"

#include "core/Error.h"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace navbench {

void writeFileAtomicWith(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = path + ".tmp";
  write(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot rename '{}' to '{}': {}", tmp, path, ec.message());
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  writeFileAtomicWith(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot write '{}'", tmp);
    out << text;
    out.flush();
    if (!out) fail("cannot write '{}'", tmp);
  });
}

}  // namespace navbench
