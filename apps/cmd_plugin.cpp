// The plugins' commands (agents/PluginRegistry.h): `navbench train NAME
// ARGS...`, `navbench viz NAME ARGS...` and the `bench` benchmarks the
// plugins add, dispatched before the CLI parses anything, since each command
// parses its own arguments.
#include "apps/Commands.h"
#include "apps/Plugins.h"
#include "core/Error.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace navbench::app {

namespace {

const char* const kGroups[][2] = {{"train", "train learned agents on demonstration sets (the plugins' train commands)"},
                                  {"viz", "pictures and figures of trained models (the plugins' viz commands)"}};

/// The plugin commands of `group`, one per line, for --help and errors.
std::string listing(const std::string& group) {
  std::string out;
  for (const agents::PluginCommand& c : plugins().commands)
    if (c.group == group)
      out += "  " + c.name + std::string(c.name.size() < 18 ? 18 - c.name.size() : 1, ' ') + c.summary + "\n";
  if (!plugins().torch_error.empty()) out += "  (not available: " + plugins().torch_error + ")\n";
  return out;
}

bool isHelp(const char* a) { return std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0; }

}  // namespace

void registerPluginGroups(CLI::App& app) {
  for (const auto& [group, summary] : kGroups) app.add_subcommand(group, summary)->allow_extras();
  // `bench --help` is CLI11's (the group has commands of its own); the
  // plugins' bench commands follow it as a footer, built only when the help
  // is printed, so other commands never load the plugins for it.
  app.get_subcommand("bench")->footer([] {
    std::string list = listing("bench");
    if (!list.empty()) list = "Plugin subcommands (COMMAND --help for its options):\n" + list;
    while (!list.empty() && list.back() == '\n') list.pop_back();
    return list;
  });
}

int runPluginCommand(int argc, char** argv, const CLI::App& app, bool& handled) {
  handled = false;
  if (argc < 2) return 0;
  const std::string group = argv[1];
  bool plugin_group = false;
  for (const auto& g : kGroups) plugin_group = plugin_group || group == g[0];
  if (group == "bench" && argc >= 3 && argv[2][0] != '-') {
    // A bench command the CLI has itself is not a plugin's.
    const CLI::App* bench = app.get_subcommand_ptr("bench").get();
    bool own = false;
    for (const CLI::App* sub : bench->get_subcommands([](const CLI::App*) { return true; }))
      own = own || sub->get_name() == argv[2];
    plugin_group = !own;
  }
  if (!plugin_group) return 0;
  handled = true;
  if (argc < 3 || isHelp(argv[2])) {
    std::printf("navbench %s COMMAND ARGS... (COMMAND --help for its options)\n%s", group.c_str(),
                listing(group).c_str());
    return argc < 3 ? 1 : 0;
  }
  const agents::PluginCommand* command = findPluginCommand(group, argv[2]);
  if (!command)
    fail("unknown command 'navbench {} {}'; the plugins' {} commands:\n{}", group, argv[2], group, listing(group));
  return command->run(std::vector<std::string>(argv + 3, argv + argc));
}

}  // namespace navbench::app
