// Episode files (NRNS json.gz, or plain JSON) as `eval` reads a split file.
// Input: one byte (bit 0: named .json.gz, else .json; the reader sniffs gzip
// either way; bits 1-3: the split), then the file.
#include "episodes/Dataset.h"
#include "fuzz/FuzzSupport.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace navbench;
  if (size < 1) return 0;
  const std::filesystem::path file = fuzz::scratchDir() / (data[0] & 1 ? "test.json.gz" : "test.json");
  fuzz::writeBytes(file, data + 1, size - 1);
  const episodes::Split split = episodes::kAllSplits[((data[0] >> 1) & 7) % episodes::kAllSplits.size()];
  fuzz::refuseOnlyWithNavbenchError([&] {
    const std::vector<episodes::Episode> eps = episodes::readSplitFile(file.string(), split);
    // What reads back must write and read back the same.
    const std::string again = episodes::episodesToJson(eps);
    if (episodes::episodesFromJson(again, "rewritten", split).size() != eps.size()) std::abort();
  });
  return 0;
}
