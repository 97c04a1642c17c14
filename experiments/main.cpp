// The `tessera` command line: subcommands in the style of evo (small, consistent flags).
#include <malloc.h>

#include "experiments/cli.h"

int main(int argc, char** argv) {
  // glibc hands freed blocks above its trim threshold back to the kernel and serves large ones
  // by mmap, so the per-frame temporaries of ORB (two bordered 8-level pyramids of ~1 MB), the
  // segmenter and the solver were paged in afresh every frame: ~1000 page faults per frame,
  // about 15 % of the CPU of `tessera run` and most of the features stage's time. Freed memory
  // stays in the process instead; the next frame reuses it, so peak RSS does not grow (the same
  // buffers come back). 32 MB is glibc's largest mmap threshold; blocks above it are rare.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  return tessera::experiments::runCli(argc, argv);
}
