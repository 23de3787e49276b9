#pragma once
// Each navbench subcommand lives in its own cmd_*.cpp and registers itself on
// the CLI11 app here. Callbacks throw navbench::Error for bad input; main()
// prints it to stderr and exits non-zero.
#include <CLI/CLI.hpp>

namespace navbench::app {

/// `navbench table RUN_DIR...`: the paper-layout table of runs (cmd_table.cpp).
void registerTableCommand(CLI::App& app);
void registerReportCommand(CLI::App& app);
/// `navbench failures RUN_DIR...`: failure classes per agent and split (cmd_failures.cpp).
void registerFailuresCommand(CLI::App& app);
/// `navbench eval ...`: one agent through an episode dataset (cmd_eval.cpp).
void registerEvalCommand(CLI::App& app);
/// `navbench reproduce --preset quick|paper ...`: the main job (cmd_reproduce.cpp).
void registerReproduceCommand(CLI::App& app);
/// `navbench bench eval ...`: evaluator speed (cmd_bench_eval.cpp); `bench` is the group.
void registerBenchEvalCommand(CLI::App& bench);
/// `navbench bench soak ...`: memory over many episodes (cmd_bench_eval.cpp, like bench eval).
void registerBenchSoakCommand(CLI::App& bench);
/// `navbench render ...`: one RGB(-D) frame from a pose (cmd_render.cpp).
void registerRenderCommand(CLI::App& app);
/// `navbench bench sim ...`: simulator steps per second (cmd_bench_sim.cpp).
void registerBenchSimCommand(CLI::App& bench);
/// `navbench episodes generate|stats|validate`: episode datasets (cmd_episodes.cpp).
void registerEpisodesCommand(CLI::App& app);
/// `navbench scenes generate|topdown`: built-in scene sets, top-down maps (cmd_scenes.cpp).
void registerScenesCommands(CLI::App& app);
/// `navbench geodesic ...`: walking distance and path between two points (cmd_geodesic.cpp).
void registerGeodesicCommand(CLI::App& app);
/// `navbench bench geodesic ...`: geodesic speed and error vs the exact reference (cmd_geodesic.cpp).
void registerBenchGeodesicCommand(CLI::App& bench);
/// `navbench demos generate|stats|show`: point-click demonstrations (cmd_demos.cpp).
void registerDemosCommand(CLI::App& app);
/// `navbench bench demos ...`: generation and frame-serving speed (cmd_demos.cpp).
void registerBenchDemosCommand(CLI::App& bench);
/// `navbench train|viz ...` and plugin `bench` commands (cmd_plugin.cpp): the
/// groups the plugins' commands live in, listed in --help (call it after the
/// `bench` group is made: its help lists the plugins' bench commands too).
void registerPluginGroups(CLI::App& app);
/// Runs argv when it names a plugin command (`navbench train NAME ...`, `viz
/// NAME ...`, or a `bench NAME` that `bench` lacks); sets `handled`. Returns
/// the command's exit code; throws navbench::Error for an unknown command.
int runPluginCommand(int argc, char** argv, const CLI::App& app, bool& handled);
/// `navbench hlm clusters ...`: FeudalNav's high-level manager clusters (cmd_hlm.cpp).
void registerHlmCommand(CLI::App& app);
/// `navbench bench hlm-match ...`: keypoint describe and match speed, SIFT and ORB (cmd_hlm.cpp).
void registerBenchHlmMatchCommand(CLI::App& bench);


}  // namespace navbench::app
