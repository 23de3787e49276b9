#include "core/FileHash.h"

#include "core/Error.h"
#include "core/Hash.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

namespace navbench {

std::string fileFnv1aHex(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read '{}'", path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail("cannot read '{}'", path);
  return fmt::format("{:016x}", fnv1a(bytes));
}

}  // namespace navbench
