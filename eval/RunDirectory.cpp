#include "eval/RunDirectory.h"

#include "core/AtomicFile.h"
#include "core/PortablePath.h"

#include "eval/Evaluator.h"
#include "metrics/Table.h"

#include "core/Error.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#ifndef NAVBENCH_GIT_REVISION
#define NAVBENCH_GIT_REVISION "unknown"
#endif
#ifndef NAVBENCH_SOURCE_DIR
#define NAVBENCH_SOURCE_DIR ""
#endif
#ifndef NAVBENCH_LIBRARY_VERSIONS
#define NAVBENCH_LIBRARY_VERSIONS ""
#endif

namespace fs = std::filesystem;

namespace navbench::eval {

const char* const RunDirectory::kVolatileKeys[] = {"threads", "batch", nullptr};

namespace {

constexpr const char* kConfigFile = kRunConfigFileName;
constexpr const char* kProvenanceFile = "provenance.json";

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) fail("cannot read '{}'", p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool isVolatile(const std::string& key) {
  for (const char* const* k = RunDirectory::kVolatileKeys; *k; ++k) {
    if (key == *k) return true;
  }
  return false;
}

/// First top-level key whose value differs between two config mappings, or "".
std::string firstDifference(const YAML::Node& a, const YAML::Node& b) {
  std::vector<std::string> keys;
  for (const auto& kv : a) keys.push_back(kv.first.as<std::string>());
  for (const auto& kv : b) keys.push_back(kv.first.as<std::string>());
  for (const std::string& k : keys) {
    // table_columns is derived from agent_options (compared already); runs
    // begun before it was recorded resume too.
    if (isVolatile(k) || k == "table_columns") continue;
    const YAML::Node& ca = a;
    const YAML::Node& cb = b;
    const YAML::Node va = ca[k];
    const YAML::Node vb = cb[k];
    if (!va || !vb) return k;
    if (YAML::Dump(va) != YAML::Dump(vb)) return k;
  }
  return "";
}

/// One-line YAML of a node (for error messages); "(absent)" for none.
std::string flowText(const YAML::Node& node) {
  if (!node) return "(absent)";
  YAML::Node copy = YAML::Clone(node);
  copy.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << copy;
  return out.c_str();
}

/// Output of a shell command (first line, trimmed), "" on failure.
std::string commandOutput(const std::string& command) {
  std::FILE* p = ::popen(command.c_str(), "r");
  if (!p) return "";
  std::string out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int rc = ::pclose(p);
  if (rc != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

nlohmann::ordered_json commandLine() {
  nlohmann::ordered_json args = nlohmann::ordered_json::array();
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string arg;
  // Recorded without machine paths (results and manifests are committed).
  while (std::getline(in, arg, '\0')) {
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos)
      args.push_back(arg.substr(0, eq + 1) + portableArgument(arg.substr(eq + 1)));
    else
      args.push_back(portableArgument(arg));
  }
  return args;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", tm);
}

/// Provenance of this process: navbench version, git revision (asked of git at
/// run time, falling back to the configure-time revision), library versions,
/// host, CPU model, core count, command line (/proc/self/cmdline), UTC time.
/// The source tree's git revision and count of changed tracked files, asked
/// of git once per process (provenance is written more than once a run).
struct GitState {
  std::string revision, dirty;
};
const GitState& gitState() {
  static const GitState state = [] {
    GitState g;
    const std::string src = NAVBENCH_SOURCE_DIR;
    if (!src.empty() && fs::exists(fs::path(src) / ".git")) {
      g.revision = commandOutput("git -C '" + src + "' rev-parse HEAD 2>/dev/null");
      if (!g.revision.empty()) {
        // Changed tracked files: a count, as porcelain lines start with a space.
        g.dirty = commandOutput("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null | wc -l");
      }
    }
    return g;
  }();
  return state;
}

nlohmann::ordered_json processProvenance() {
  nlohmann::ordered_json p;
  p["navbench_version"] = "0.1.0";
  const std::string& revision = gitState().revision;
  const std::string& dirty = gitState().dirty;
  if (revision.empty()) {
    p["git_revision"] = NAVBENCH_GIT_REVISION;
    p["git_revision_source"] = "configure time";
  } else {
    p["git_revision"] = revision;
    p["git_revision_source"] = "git rev-parse at run time";
    p["git_dirty"] = !dirty.empty() && dirty != "0";
  }
  nlohmann::ordered_json libs = nlohmann::ordered_json::object();
  // "name=version,name=version" from CMake (find_package versions).
  std::stringstream ss(NAVBENCH_LIBRARY_VERSIONS);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) libs[item.substr(0, eq)] = item.substr(eq + 1);
  }
  p["libraries"] = libs;
  p["compiler"] = fmt::format("{} {}", "gcc-compatible", __VERSION__);
  std::array<char, 256> host{};
  ::gethostname(host.data(), host.size() - 1);
  p["host"] = host.data();
  p["cpu_model"] = cpuModel();
  p["cpu_cores"] = std::thread::hardware_concurrency();
  p["command_line"] = commandLine();
  p["started_utc"] = utcNow();
  return p;
}

}  // namespace

std::string processProvenanceJson() { return processProvenance().dump(); }

void writeTables(const fs::path& dir, const std::vector<metrics::TableRow>& rows) {
  writeFileAtomic(dir / "table.md", metrics::formatTable(rows, metrics::TableFormat::Markdown));
  writeFileAtomic(dir / "table.csv", metrics::formatTable(rows, metrics::TableFormat::Csv));
  writeFileAtomic(dir / "table.tex", metrics::formatTable(rows, metrics::TableFormat::Latex));
}

RunDirectory::RunDirectory(fs::path dir, const std::string& config_yaml, bool resume) : dir_(std::move(dir)) {
  std::error_code ec;
  const bool exists = fs::exists(dir_, ec);
  if (exists && !fs::is_directory(dir_, ec)) fail("run directory '{}' exists and is not a directory", dir_.string());
  const bool nonEmpty = exists && !fs::is_empty(dir_, ec);
  if (nonEmpty && !resume) {
    fail("run directory '{}' already holds results; pass --resume to continue it or choose another --out",
         dir_.string());
  }
  const fs::path configPath = dir_ / kConfigFile;
  if (nonEmpty && resume) {
    if (!fs::exists(configPath)) {
      fail("cannot resume '{}': it has no {} (not a navbench run directory?)", dir_.string(), kConfigFile);
    }
    YAML::Node old;
    try {
      old = YAML::LoadFile(configPath.string());
    } catch (const YAML::Exception& e) {
      fail("cannot resume '{}': {} is not valid YAML: {}", dir_.string(), configPath.string(), e.what());
    }
    YAML::Node config;
    try {
      config = YAML::Load(config_yaml);
    } catch (const YAML::Exception& e) {
      fail("the configuration of this run is not valid YAML: {}", e.what());
    }
    if (!old.IsMap()) fail("cannot resume '{}': {} is not a YAML mapping", dir_.string(), configPath.string());
    std::string diff;
    try {
      diff = firstDifference(old, config);
    } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
      fail("cannot resume '{}': {}: {}", dir_.string(), configPath.string(), e.what());
    }
    if (!diff.empty()) {
      fail("cannot resume '{}': '{}' in {} differs from this run's (was: {}, now: {}); use a new --out",
           dir_.string(), diff, configPath.string(), flowText(old[diff]), flowText(config[diff]));
    }
    resumed_ = true;
  }
  fs::create_directories(dir_, ec);
  if (ec) fail("cannot create run directory '{}': {}", dir_.string(), ec.message());
  writeFileAtomic(configPath, config_yaml);
}

RunConfig readRunConfig(const fs::path& run_dir) {
  const fs::path file = run_dir / kConfigFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    fail("'{}' does not exist (is '{}' a run directory of navbench eval?)", file.string(), run_dir.string());
  }
  YAML::Node root;
  try {
    root = YAML::Load(readText(file));
  } catch (const YAML::Exception& e) {
    fail("{} is not valid YAML: {}", file.string(), e.what());
  }
  if (!root.IsMap()) fail("{}: expected a mapping at the top level", file.string());
  const YAML::Node agent = root["agent"];
  if (!agent || !agent.IsScalar() || agent.Scalar().empty()) {
    fail("{}: 'agent' must name the agent, got {}", file.string(), flowText(agent));
  }
  const YAML::Node options = root["agent_options"];
  if (!options || !(options.IsMap() || options.IsNull())) {
    fail("{}: 'agent_options' must be a mapping, got {}", file.string(), flowText(options));
  }
  RunConfig config;
  config.agent = agent.Scalar();
  if (const YAML::Node pose = root["uses_pose"]) {
    try {
      config.uses_pose = pose.as<bool>();
    } catch (const YAML::Exception&) {
      fail("{}: 'uses_pose' must be true or false, got {}", file.string(), flowText(pose));
    }
  }
  if (const YAML::Node privileged = root["privileged"]) {
    try {
      config.privileged = privileged.as<bool>();
    } catch (const YAML::Exception&) {
      fail("{}: 'privileged' must be true or false, got {}", file.string(), flowText(privileged));
    }
  }
  for (const auto& option : options) {
    const std::string key = option.first.IsScalar() ? option.first.Scalar() : flowText(option.first);
    config.agent_options[key] = option.second.IsScalar() ? option.second.Scalar() : flowText(option.second);
  }
  if (const YAML::Node label = root["sim_label"]) {
    if (!label.IsScalar()) fail("{}: 'sim_label' must be text, got {}", file.string(), flowText(label));
    config.sim_label = label.Scalar();
  }
  if (const YAML::Node protocol = root["protocol"]; protocol.IsMap()) {
    if (const YAML::Node steps = protocol["max_steps"]) {
      try {
        config.max_steps = steps.as<int>();
      } catch (const YAML::Exception&) {
        fail("{}: 'protocol.max_steps' must be a whole number, got {}", file.string(), flowText(steps));
      }
    }
  }
  if (const YAML::Node columns = root["table_columns"]) {
    if (!columns.IsMap()) fail("{}: 'table_columns' must be a mapping, got {}", file.string(), flowText(columns));
    for (const auto& c : columns) {
      if (!c.first.IsScalar() || !c.second.IsScalar())
        fail("{}: 'table_columns' must map names to labels, got {}", file.string(), flowText(columns));
      config.table_columns[c.first.Scalar()] = c.second.Scalar();
    }
  }
  return config;
}

void RunDirectory::checkModelFilesUnchanged(const std::vector<ModelFileRecord>& now) const {
  const fs::path path = dir_ / kProvenanceFile;
  if (!resumed_ || !fs::exists(path)) return;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(readText(path));
  } catch (const nlohmann::json::exception&) {
    return;  // unreadable: writeProvenance starts it afresh
  }
  if (!doc.is_object() || !doc.contains("model_files") || !doc["model_files"].is_array()) return;
  for (const auto& was : doc["model_files"]) {
    if (!was.is_object() || !was.contains("path") || !was.contains("fnv1a64")) continue;
    for (const ModelFileRecord& m : now)
      if (m.path == was["path"] && m.fnv1a64 != was["fnv1a64"])
        fail("cannot resume '{}': the model file '{}' has changed since the run began (fnv1a64 {} then, {} now), so "
             "its records so far are another model's; use a new --out",
             dir_.string(), m.path, was["fnv1a64"].get<std::string>(), m.fnv1a64);
  }
}

void RunDirectory::writeProvenance(const SessionProvenance& s) const {
  nlohmann::ordered_json session = processProvenance();
  session["agent"] = s.agent;
  session["threads"] = s.threads;
  session["batch"] = s.batch;
  if (s.ranks > 1) session["ranks"] = s.ranks;
  session["model_files"] = nlohmann::ordered_json::array();
  for (const ModelFileRecord& m : s.model_files)
    session["model_files"].push_back({{"path", m.path}, {"bytes", m.bytes}, {"fnv1a64", m.fnv1a64}});
  session["episodes_total"] = s.episodes_total;
  session["episodes_already_done"] = s.episodes_already_done;
  session["episode_seed"] = s.episode_seed;
  if (s.agent_seed) session["agent_seed"] = *s.agent_seed;
  if (s.dataset_generation) session["dataset_generation"] = *s.dataset_generation;
  if (s.sim_settings_json) session["sim_settings"] = nlohmann::json::parse(*s.sim_settings_json);
  const fs::path path = dir_ / kProvenanceFile;
  nlohmann::ordered_json doc;
  if (resumed_ && fs::exists(path)) {
    try {
      doc = nlohmann::ordered_json::parse(readText(path));
    } catch (const nlohmann::json::exception&) {
      doc = nlohmann::ordered_json();  // unreadable: start afresh, results are elsewhere
    }
  }
  if (doc.is_object()) {
    doc["resumed_sessions"].push_back(session);
  } else {
    doc = session;
  }
  writeFileAtomic(path, doc.dump(2) + "\n");
}

namespace {

nlohmann::ordered_json statsJson(const EvalStats& s) {
  return {{"renderer", s.renderer},
          {"episodes_run", s.episodes},
          {"steps_run", s.steps},
          {"wall_seconds", s.wall_seconds},
          {"scene_load_seconds", s.scene_load_seconds},
          {"agent_seconds", s.agent_seconds},
          {"workers", s.workers},
          {"compute_threads_per_worker", s.compute_threads_per_worker}};
}

fs::path rankStatsFile(const fs::path& dir, int rank) { return dir / "ranks" / fmt::format("rank-{}.stats.json", rank); }

}  // namespace

void RunDirectory::putRankStats(int rank, const EvalStats& stats) const {
  writeFileAtomic(rankStatsFile(dir_, rank), statsJson(stats).dump(2) + "\n");
}

EvalStats RunDirectory::takeRankStats(int rank) const {
  const fs::path file = rankStatsFile(dir_, rank);
  EvalStats s;
  try {
    const nlohmann::json j = nlohmann::json::parse(readText(file));
    s.renderer = j.at("renderer").get<std::string>();
    s.episodes = j.at("episodes_run").get<size_t>();
    s.steps = j.at("steps_run").get<long long>();
    s.wall_seconds = j.at("wall_seconds").get<double>();
    s.scene_load_seconds = j.at("scene_load_seconds").get<double>();
    s.agent_seconds = j.at("agent_seconds").get<double>();
    s.workers = j.at("workers").get<int>();
    s.compute_threads_per_worker = j.at("compute_threads_per_worker").get<int>();
  } catch (const std::exception& e) {
    fail("'{}': rank {}'s session figures cannot be read: {}", file.string(), rank, e.what());
  }
  std::error_code ec;
  fs::remove(file, ec);
  return s;
}

void RunDirectory::updateProvenance(const EvalStats& stats, const std::vector<EvalStats>& per_rank) const {
  const fs::path path = dir_ / kProvenanceFile;
  nlohmann::ordered_json doc;
  try {
    doc = nlohmann::ordered_json::parse(readText(path));
  } catch (const std::exception&) {
    return;  // missing or unreadable provenance is not worth failing a finished run for
  }
  nlohmann::ordered_json* session = &doc;
  if (doc.contains("resumed_sessions") && doc["resumed_sessions"].is_array() && !doc["resumed_sessions"].empty()) {
    session = &doc["resumed_sessions"].back();
  }
  const nlohmann::ordered_json figures = statsJson(stats);
  for (const auto& [key, value] : figures.items()) (*session)[key] = value;
  if (!per_rank.empty()) {
    (*session)["per_rank"] = nlohmann::ordered_json::array();
    for (const EvalStats& r : per_rank) (*session)["per_rank"].push_back(statsJson(r));
  }
  writeFileAtomic(path, doc.dump(2) + "\n");
}

void RunDirectory::writeFile(const std::string& name, const std::string& text) const {
  writeFileAtomic(dir_ / name, text);
}

std::string rowLabel(const std::string& agent, const RunConfig& config) {
  std::string label = agent;
  if (!config.sim_label.empty()) label += " (" + config.sim_label + ")";
  if (config.max_steps != kMaxEpisodeSteps) label += fmt::format(" (max {} steps)", config.max_steps);
  if (config.uses_pose) label += metrics::kUsesPoseMark;
  if (config.privileged) label += metrics::kPrivilegedMark;
  return label;
}

}  // namespace navbench::eval
