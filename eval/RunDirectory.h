#pragma once
// A run directory, the complete record of one `navbench eval`:
//   config.yaml      what was run, resolved (agent + options, data, protocol)
//   provenance.json  git revision, library versions, host, CPU, seeds, command line
//   episodes.jsonl   one record per finished episode (metrics::RunLog)
//   summary.json     aggregate per split and the averages
//   table.md/.csv/.tex  the paper's Table 1 layout for this run
// A run directory is never silently overwritten: a new run needs an empty or
// missing directory, --resume needs the same config.yaml.
#include "metrics/Aggregate.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

namespace navbench::eval {

class RunDirectory {
 public:
  /// Prepares `dir` for a run whose resolved configuration is `config`.
  /// Without `resume`: `dir` must be missing or empty (else navbench::Error
  /// saying to pass --resume or pick another directory); it is created and
  /// config.yaml written. With `resume`: an existing config.yaml must match
  /// `config` except for keys listed under `volatile_keys` (e.g. threads),
  /// else navbench::Error naming the first differing key; a missing or empty
  /// directory just starts fresh.
  RunDirectory(std::filesystem::path dir, const YAML::Node& config, bool resume);

  const std::filesystem::path& path() const { return dir_; }
  /// True when resume found an existing run to continue.
  bool resumed() const { return resumed_; }

  /// Writes provenance.json (`extra` merged in: seeds, renderer, ...). On
  /// resume the earlier provenance is kept and this session is appended
  /// under "resumed_sessions".
  void writeProvenance(const nlohmann::ordered_json& extra) const;
  /// Merges `extra` into this session's provenance entry (figures known only
  /// after the run, e.g. the renderer backend).
  void updateProvenance(const nlohmann::ordered_json& extra) const;

  /// Writes `name` inside the directory atomically (temp file + rename), so a
  /// kill never leaves a half-written summary or table.
  void writeFile(const std::string& name, const std::string& text) const;

  /// Keys of config.yaml that may differ on resume: they do not change results.
  static const char* const kVolatileKeys[];

 private:
  std::filesystem::path dir_;
  bool resumed_ = false;
};

/// Writes `text` to `path` atomically (temp file in the same dir + rename).
/// Throws navbench::Error naming the path.
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

/// Writes table.md, table.csv and table.tex of `rows` into `dir`, atomically.
void writeTables(const std::filesystem::path& dir, const std::vector<metrics::TableRow>& rows);

/// Provenance of this process: navbench version, git revision (asked of git at
/// run time, falling back to the configure-time revision), library versions,
/// host, CPU model, core count, command line (/proc/self/cmdline), UTC time.
nlohmann::ordered_json processProvenance();

/// YAML text of a node, block style, as written to config.yaml.
std::string yamlText(const YAML::Node& node);

}  // namespace navbench::eval
