#include "experiments/cli.h"

namespace tessera::experiments {
// Placeholder registration until eval/objects lands (same commit series).
void registerEvalObjectsCommand(CLI::App&) {}
}  // namespace tessera::experiments
