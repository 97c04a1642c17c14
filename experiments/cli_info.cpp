// `tessera info SEQ_DIR`: how a TUM-layout sequence folder is read (frames, timing, intrinsics
// and where they came from, depth scale, association, ground-truth coverage), so a wrong guess
// is visible before any run.
#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "datasets/sequence_summary.h"
#include "datasets/tum_sequence.h"
#include "experiments/cli.h"
#include "experiments/sequence_cli_options.h"
#include "slam/system/repeated_frame.h"

namespace tessera::experiments {

namespace {

struct InfoArgs {
  std::string dir, groundtruth, association;
  SequenceCliOptions sequence;
  double max_difference = 0.02;
  bool no_association_file = false, check_all = false;
};

void runInfo(const InfoArgs& a) {
  datasets::TumSequenceOptions opt = toSequenceOptions(a.sequence);
  opt.max_difference = a.max_difference;
  opt.groundtruth_file = a.groundtruth;
  opt.association_file = a.association;
  opt.use_association_file = !a.no_association_file;
  const datasets::TumSequence seq(a.dir, opt);
  // With the full check, which frames repeat the previous frame's colour or depth image bit for
  // bit: `tessera run` does not measure them (SystemOptions::skip_repeated_frames).
  system::RepeatedFrameDetector repeats;
  std::array<int, 4> count{};  // by system::Repeat
  const datasets::SequenceSummary s =
      datasets::summarizeSequence(seq, a.check_all, [&](std::size_t, const datasets::TumFrame& f) {
        ++count[static_cast<std::size_t>(repeats.next(f.rgb, f.depth))];
      });
  std::fputs(datasets::formatSequenceSummary(seq, s).c_str(), stdout);
  if (a.check_all) {
    auto n = [&](system::Repeat r) { return count[static_cast<std::size_t>(r)]; };
    std::printf(
        "repeated_frames %d (colour and depth %d, colour only %d, depth only %d; not measured by "
        "tessera run)\n",
        n(system::Repeat::kBoth) + n(system::Repeat::kColour) + n(system::Repeat::kDepth),
        n(system::Repeat::kBoth), n(system::Repeat::kColour), n(system::Repeat::kDepth));
  }
}

}  // namespace

void registerInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* c = app.add_subcommand("info", "Describe a TUM-layout RGB-D sequence folder");
  c->add_option("SEQ_DIR", args->dir, "folder with rgb.txt and depth.txt")->required();
  addSequenceCliOptions(c, args->sequence);
  c->add_option("--groundtruth", args->groundtruth, "ground-truth file, matched by stamp");
  c->add_option("--association", args->association, "association file, used as given");
  c->add_flag("--no-association-file", args->no_association_file,
              "ignore association files; pair rgb and depth by the TUM rule");
  c->add_option("--max-difference", args->max_difference,
                "max |t_rgb - t_depth| for the TUM rule, s")
      ->capture_default_str();
  c->add_flag("--check-all", args->check_all, "decode every frame (finds corrupt images now)");
  c->callback([args] { runInfo(*args); });
}

}  // namespace tessera::experiments
