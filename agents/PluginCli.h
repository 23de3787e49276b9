#pragma once
// A plugin command whose arguments CLI11 parses (PluginRegistry.h): the
// plugin describes its options on an app of its own, so no CLI11 object
// crosses the plugin boundary.
#include "agents/PluginRegistry.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace navbench::agents {

/// `navbench GROUP NAME ARGS...`: `define` adds the options to the command's
/// app and sets its callback, which runs once the arguments parse.
inline PluginCommand cliCommand(std::string group, std::string name, std::string summary,
                                std::function<void(CLI::App&)> define) {
  PluginCommand c{group, name, summary, {}};
  c.run = [group, name, summary, define](const std::vector<std::string>& args) {
    CLI::App app{summary, "navbench " + group + " " + name};
    define(app);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    try {
      app.parse(reversed);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    return 0;
  };
  return c;
}

}  // namespace navbench::agents
