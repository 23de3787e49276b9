#pragma once
// Reading back what the CLI wrote, for tests: JSON files, raw bytes, and a
// run's episode records keyed for comparison.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

namespace navbench::testing {

inline nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

inline std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// A records file (episodes.jsonl) by "path type/difficulty/episode id",
/// wall time dropped (the one field that differs between identical runs).
inline std::map<std::string, nlohmann::json> episodeRecords(const std::filesystem::path& jsonl) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(jsonl);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json r = nlohmann::json::parse(line);
    r.erase("wall_seconds");
    out[r.at("path_type").get<std::string>() + "/" + r.at("difficulty").get<std::string>() + "/" +
        r.at("episode_id").get<std::string>()] = r;
  }
  return out;
}

}  // namespace navbench::testing
