// What is committed under results/, models/ and configs/ must be true and
// portable: no machine paths, and every table file names what made it, with
// the manifest hashes of the shipped models it cites matching models/ (a
// table made by other weights must say it is historical).
#include "core/FileHash.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using navbench::fileFnv1aHex;

namespace {

const fs::path kRoot = NAVBENCH_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Text files of the committed dirs (weights and pictures are binary).
std::vector<fs::path> committedTextFiles() {
  static const std::vector<std::string> exts = {".md", ".csv", ".tex", ".json", ".jsonl", ".yaml", ".yml", ".txt",
                                                ".html"};
  std::vector<fs::path> out;
  for (const char* dir : {"results", "models", "configs"}) {
    for (const auto& e : fs::recursive_directory_iterator(kRoot / dir)) {
      if (!e.is_regular_file()) continue;
      for (const std::string& x : exts) {
        if (e.path().extension() == x) out.push_back(e.path());
      }
    }
  }
  return out;
}

/// The `key: value` lines of a table file's leading "<!-- navbench table" comment.
struct TableHeader {
  bool present = false;
  std::map<std::string, std::string> fields;
};

TableHeader parseHeader(const std::string& text) {
  TableHeader h;
  if (text.rfind("<!-- navbench table\n", 0) != 0) return h;
  const auto end = text.find("-->");
  if (end == std::string::npos) return h;
  h.present = true;
  std::istringstream lines(text.substr(0, end));
  std::string line;
  std::getline(lines, line);  // the opening line
  while (std::getline(lines, line)) {
    const auto colon = line.find(": ");
    if (colon != std::string::npos) h.fields[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return h;
}

/// "feudalnav-cpu c0dc..., bc_gru-cpu 0e4b..." -> {dir: hash}; "none" -> {}.
std::map<std::string, std::string> citedModels(const std::string& models, std::string& error) {
  std::map<std::string, std::string> out;
  if (models == "none") return out;
  static const std::regex item(R"(\s*([A-Za-z0-9_.+-]+) ([0-9a-f]{16})\s*)");
  std::stringstream ss(models);
  std::string part;
  while (std::getline(ss, part, ',')) {
    std::smatch m;
    if (!std::regex_match(part, m, item)) {
      error = "models: '" + part + "' is not 'MODEL_DIR HASH'";
      return {};
    }
    out[m[1]] = m[2];
  }
  return out;
}

/// What is wrong with a table file's header, or "" when nothing is.
std::string headerProblem(const std::string& text) {
  const TableHeader h = parseHeader(text);
  if (!h.present) return "no leading '<!-- navbench table' header";
  for (const char* key : {"made-by", "revision", "models"}) {
    if (!h.fields.count(key) || h.fields.at(key).empty()) return std::string("header lacks '") + key + ":'";
  }
  if (!std::regex_match(h.fields.at("revision"), std::regex("[0-9a-f]{40}")))
    return "revision '" + h.fields.at("revision") + "' is not a 40-digit git revision";
  std::string error;
  const auto models = citedModels(h.fields.at("models"), error);
  if (!error.empty()) return error;
  const bool historical = h.fields.count("historical") && !h.fields.at("historical").empty();
  for (const auto& [dir, hash] : models) {
    const fs::path manifest = kRoot / "models" / dir / "model.json";
    if (!fs::exists(manifest)) return "cites model '" + dir + "', not under models/";
    const std::string shipped = fileFnv1aHex(manifest.string());
    if (hash != shipped && !historical)
      return "cites " + dir + " " + hash + " but the shipped manifest is " + shipped +
             " (rerun the table, or mark it 'historical: why')";
  }
  return "";
}

}  // namespace

TEST(CommittedFiles, CarryNoMachinePaths) {
  static const std::regex machine_path(R"((^|[^A-Za-z0-9_.])/(tmp|home|root)/)");
  const std::vector<fs::path> files = committedTextFiles();
  ASSERT_GT(files.size(), 10u) << "expected the committed results and models";
  for (const fs::path& f : files) {
    std::istringstream lines(slurp(f));
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      EXPECT_FALSE(std::regex_search(line, machine_path))
          << fs::relative(f, kRoot).string() << ":" << n << ": a machine path: " << line.substr(0, 200);
    }
  }
}

TEST(CommittedFiles, EveryTableNamesWhatMadeItAndCitesTheShippedManifests) {
  int tables = 0;
  for (const auto& e : fs::recursive_directory_iterator(kRoot / "results")) {
    if (!e.is_regular_file() || e.path().extension() != ".md" || e.path().filename() == "README.md") continue;
    ++tables;
    EXPECT_EQ(headerProblem(slurp(e.path())), "") << fs::relative(e.path(), kRoot).string();
  }
  EXPECT_GT(tables, 0);
}

TEST(CommittedFiles, TheHeaderCheckFailsWhereItShould) {
  const std::string rev = "revision: " + std::string(40, 'a') + "\n";
  const std::string made = "made-by: navbench reproduce --preset quick --out runs/quick\n";
  const std::string hash = fileFnv1aHex((kRoot / "models/feudalnav-cpu/model.json").string());
  const std::string wrong = hash == "0000000000000000" ? "0000000000000001" : "0000000000000000";
  const auto table = [](const std::string& fields) { return "<!-- navbench table\n" + fields + "-->\n| a |\n"; };
  EXPECT_EQ(headerProblem(table(made + rev + "models: none\n")), "");
  EXPECT_EQ(headerProblem(table(made + rev + "models: feudalnav-cpu " + hash + "\n")), "");
  EXPECT_NE(headerProblem("| a |\n|---|\n"), "");
  EXPECT_NE(headerProblem(table(rev + "models: none\n")), "");  // no made-by
  EXPECT_NE(headerProblem(table(made + "revision: abc\nmodels: none\n")), "");
  EXPECT_NE(headerProblem(table(made + rev + "models: feudalnav-cpu\n")), "");
  EXPECT_NE(headerProblem(table(made + rev + "models: no_such_model " + hash + "\n")), "");
  const std::string stale = headerProblem(table(made + rev + "models: feudalnav-cpu " + wrong + "\n"));
  EXPECT_NE(stale.find("shipped manifest is " + hash), std::string::npos) << stale;
  EXPECT_EQ(headerProblem(table(made + rev + "models: feudalnav-cpu " + wrong + "\nhistorical: older weights\n")),
            "");
}
