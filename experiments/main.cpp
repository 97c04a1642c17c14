// The `tessera` command line: subcommands in the style of evo (small, consistent flags).
#include "experiments/cli.h"

int main(int argc, char** argv) { return tessera::experiments::runCli(argc, argv); }
