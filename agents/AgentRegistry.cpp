#include "agents/AgentRegistry.h"

#include "core/Error.h"

#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

namespace navbench::agents {

// Declarations of every built-in agent's describe function.
#define NAVBENCH_AGENT(Name) AgentInfo describe##Name();
#include "agents/BuiltinAgents.def"
#undef NAVBENCH_AGENT

void AgentModel::actBatch(const std::vector<Agent*>& agents, const std::vector<StepObservation>& observations,
                          std::vector<sim::Action>& actions, std::vector<std::string>& errors) const {
  NAVBENCH_ASSERT(agents.size() == observations.size() && actions.size() == agents.size() &&
                  errors.size() == agents.size());
  for (size_t i = 0; i < agents.size(); ++i) {
    try {
      actions[i] = agents[i]->act(observations[i]);
    } catch (const std::exception& e) {
      errors[i] = e.what();
      if (errors[i].empty()) errors[i] = "unknown error";
    }
  }
}

namespace {

class StatelessModel final : public AgentModel {
 public:
  explicit StatelessModel(std::function<std::unique_ptr<Agent>()> make) : make_(std::move(make)) {}
  std::unique_ptr<Agent> newAgent() const override { return make_(); }

 private:
  std::function<std::unique_ptr<Agent>()> make_;
};

}  // namespace

ModelLoader statelessModel(std::function<std::unique_ptr<Agent>()> make) {
  return [make = std::move(make)]() -> std::shared_ptr<const AgentModel> {
    return std::make_shared<StatelessModel>(make);
  };
}

struct AgentSpec::Loaded {
  ModelLoader loader;
  std::once_flag once;
  std::shared_ptr<const AgentModel> model;
};

AgentSpec::AgentSpec(AgentInfo info, const AgentOptions& resolved, ModelLoader loader)
    : info_(std::move(info)),
      options_yaml_(resolved.resolvedYaml()),
      model_files_(resolved.modelFiles()),
      table_columns_(info_.table_columns ? info_.table_columns(resolved.resolvedValues())
                                         : std::map<std::string, std::string>{}),
      loaded_(std::make_shared<Loaded>()) {
  loaded_->loader = std::move(loader);
}

std::shared_ptr<const AgentModel> AgentSpec::model() const {
  std::call_once(loaded_->once, [&] {
    auto model = loaded_->loader();
    if (!model) fail("agent '{}': its loader returned no model", info_.name);
    loaded_->model = std::move(model);
  });
  return loaded_->model;
}

const AgentRegistry& AgentRegistry::builtin() {
  static const AgentRegistry registry = [] {
    AgentRegistry r;
#define NAVBENCH_AGENT(Name) r.add(describe##Name());
#include "agents/BuiltinAgents.def"
#undef NAVBENCH_AGENT
    return r;
  }();
  return registry;
}

struct AgentRegistry::Members {
  std::recursive_mutex mutex;  // a wrapper family's make() finds the agent it wraps
  std::deque<AgentInfo> made;
};

void AgentRegistry::addFamily(std::string prefix, std::string pattern,
                              std::function<AgentInfo(const std::string& name)> make) {
  NAVBENCH_ASSERT(!prefix.empty() && static_cast<bool>(make));
  families_.push_back({std::move(prefix), "", std::move(pattern), std::move(make)});
  if (!members_) members_ = std::make_shared<Members>();
}

void AgentRegistry::addSuffixFamily(std::string suffix, std::string pattern,
                                    std::function<AgentInfo(const std::string& name)> make) {
  NAVBENCH_ASSERT(!suffix.empty() && static_cast<bool>(make));
  families_.push_back({"", std::move(suffix), std::move(pattern), std::move(make)});
  if (!members_) members_ = std::make_shared<Members>();
}

void AgentRegistry::add(AgentInfo info) {
  if (info.name.empty()) fail("an agent needs a name");
  if (find(info.name)) fail("agent '{}' is registered twice", info.name);
  NAVBENCH_ASSERT(static_cast<bool>(info.configure));
  agents_.push_back(std::move(info));
}

std::vector<std::string> AgentRegistry::names() const {
  std::vector<std::string> out;
  for (const AgentInfo& a : agents_) out.push_back(a.name);
  return out;
}

const AgentInfo* AgentRegistry::find(const std::string& name) const {
  for (const AgentInfo& a : agents_) {
    if (a.name == name) return &a;
  }
  for (const Family& f : families_) {
    if (!f.suffix.empty() && name.size() <= f.suffix.size()) continue;  // "+sling" wraps nothing
    if (name.compare(0, f.prefix.size(), f.prefix) != 0) continue;
    if (name.compare(name.size() - f.suffix.size(), f.suffix.size(), f.suffix) != 0) continue;
    std::lock_guard<std::recursive_mutex> lock(members_->mutex);
    for (const AgentInfo& a : members_->made)
      if (a.name == name) return &a;
    AgentInfo info = f.make(name);
    NAVBENCH_ASSERT(info.name == name && static_cast<bool>(info.configure));
    members_->made.push_back(std::move(info));
    return &members_->made.back();
  }
  return nullptr;
}

AgentSpec AgentRegistry::resolve(const std::string& name, const std::string& yaml, const std::string& source,
                                 const std::string& base_dir) const {
  const AgentInfo* info = find(name);
  if (!info) {
    std::vector<std::string> known = names();
    for (const Family& f : families_) known.push_back(f.pattern);
    fail("unknown agent '{}' (known agents: {})", name, fmt::join(known, ", "));
  }
  AgentOptions options(yaml, source, base_dir);
  ModelLoader loader = info->configure(options);
  options.requireAllUsed(name);
  if (!loader) fail("agent '{}' gave no model loader", name);
  return AgentSpec(*info, options, std::move(loader));
}

AgentSpec AgentRegistry::resolveFile(const std::string& name, const std::string& path) const {
  if (path.empty()) return resolve(name);
  if (!find(name)) return resolve(name);  // the unknown-agent error comes first
  if (!std::filesystem::is_regular_file(path)) fail("agent config '{}' does not exist", path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail("agent config '{}' is not valid YAML: {}", path, e.what());
  }
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  if (root && root.IsMap()) {
    const YAML::Node& constRoot = root;
    if (YAML::Node nested = constRoot["agent_options"]) {
      // A config.yaml written by `navbench eval`: options sit under agent_options.
      YAML::Emitter out;
      out << nested;
      return resolve(name, out.c_str(), path + ": agent_options", dir);
    }
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return resolve(name, text.str(), path, dir);
}

}  // namespace navbench::agents
