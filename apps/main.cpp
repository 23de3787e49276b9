// navbench: headless benchmark harness for image-goal visual navigation.
#include "apps/Commands.h"
#include "core/CrashReport.h"
#include "core/Error.h"
#include "core/GracefulStop.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  navbench::installCrashReport("navbench");
  CLI::App app{"navbench: headless image-goal navigation benchmark"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "navbench 0.1.0");

  CLI::App* bench = app.add_subcommand("bench", "speed benchmarks printing machine-readable figures");
  bench->require_subcommand(1);
  navbench::app::registerTableCommand(app);
  navbench::app::registerReportCommand(app);
  navbench::app::registerFailuresCommand(app);
  navbench::app::registerEvalCommand(app);
  navbench::app::registerReproduceCommand(app);
  navbench::app::registerBenchEvalCommand(*bench);
  navbench::app::registerBenchSoakCommand(*bench);
  navbench::app::registerRenderCommand(app);
  navbench::app::registerBenchSimCommand(*bench);
  navbench::app::registerEpisodesCommand(app);
  navbench::app::registerScenesCommands(app);
  navbench::app::registerGeodesicCommand(app);
  navbench::app::registerBenchGeodesicCommand(*bench);
  navbench::app::registerDemosCommand(app);
  navbench::app::registerBenchDemosCommand(*bench);
  navbench::app::registerHlmCommand(app);
  navbench::app::registerBenchHlmMatchCommand(*bench);
  navbench::app::registerPluginGroups(app);

  try {
    bool handled = false;
    const int code = navbench::app::runPluginCommand(argc, argv, app, handled);
    if (handled) return code;
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const navbench::Error& e) {
    std::fprintf(stderr, "navbench: error: %s\n", e.what());
    return 1;
  } catch (const navbench::Interrupted& e) {
    std::fprintf(stderr, "navbench: %s\n", e.what());
    return 128 + e.signalNumber();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navbench: unexpected error: %s\n", e.what());
    return 2;
  }
  return 0;
}
