#include "experiments/cli.h"

namespace tessera::experiments {
// Placeholder registration until eval/segmentation lands (same commit series).
void registerEvalSegCommand(CLI::App&) {}
}  // namespace tessera::experiments
