#pragma once
// Entry point of the `tessera` command line. Each subcommand registers itself in its own file
// (cli_eval.cpp, ...); runCli parses, runs, and turns core::Error into one message + exit 1.
#include <CLI/CLI.hpp>

namespace tessera::experiments {

int runCli(int argc, char** argv);

/// Registration functions of the subcommands (one per file).
void registerEvalCommands(CLI::App& app);
void registerPriorCommand(CLI::App& app);
/// `info SEQ_DIR` (cli_info.cpp).
void registerInfoCommand(CLI::App& app);
/// `eval seg` and `eval objects` (cli_eval_seg.cpp, cli_eval_objects.cpp).
void registerEvalSegCommand(CLI::App& eval);
void registerEvalObjectsCommand(CLI::App& eval);
/// `synth`: synthetic sequences (cli_synth.cpp).
void registerSynthCommand(CLI::App& app);
/// `segment SEQ_DIR --out DIR`: stage 1 per frame (cli_segment.cpp).
void registerSegmentCommand(CLI::App& app);
/// `augment SEQ_DIR --out DIR`: objects rendered into a real sequence (cli_augment.cpp).
void registerAugmentCommand(CLI::App& app);
/// `run SEQ_DIR --out DIR`: the SLAM pipeline or a peer, with evaluation (cli_run.cpp).
void registerRunCommand(CLI::App& app);

}  // namespace tessera::experiments
