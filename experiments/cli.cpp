#include "experiments/cli.h"

#include <iostream>

#include "slam/core/error.h"

namespace tessera::experiments {

int runCli(int argc, char** argv) {
  CLI::App app{"Tessera: RGB-D SLAM for planar scenes with large moving objects, and its "
               "evaluation harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tessera 0.1.0");
  registerEvalCommands(app);
  registerPriorCommand(app);
  registerInfoCommand(app);
  registerSynthCommand(app);
  registerSegmentCommand(app);
  registerAugmentCommand(app);
  registerRunCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const core::Error& e) {
    std::cerr << "tessera: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tessera: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace tessera::experiments
