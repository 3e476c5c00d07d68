// cli/cmd_export_livelink.cpp — `mien-evolver export livelink`: one bank variant as a
// Live Link Face CSV (the file Epic's iPhone app records per take: a timecode, the 52
// ARKit blendshape curves, head and eye rotations), played once by the runtime's preview
// and mapped onto the ARKit names by the runtime's RigMap (mien/evolver/livelink.hpp).
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "open_bank.hpp"
#include "mien/emotion.hpp"
#include "mien/evolver/livelink.hpp"

namespace mien::cli {
namespace {

constexpr const char* kExportLivelinkUsage =
    "usage: mien-evolver export livelink --bank FILE --emotion EMOTION [--variant N] -o OUT.csv [--fps F]\n"
    "  one variant (default 0, in bank order as in `render --variant`) as a Live Link Face CSV:\n"
    "  columns Timecode, BlendShapeCount (61), the 52 ARKit blendshape curves in the app's\n"
    "  order, then HeadYaw HeadPitch HeadRoll, LeftEyeYaw/Pitch/Roll, RightEyeYaw/Pitch/Roll in\n"
    "  radians; one row per frame at F fps (default 60, the app's rate; 1..240) with the\n"
    "  timecode HH:MM:SS:FF.mmm from 00:00:00:00.000 counted at 60 as the app counts it (at\n"
    "  30 fps FF steps 00, 02, ..., 58; .mmm is the sub-frame).\n"
    "  The rows are one play of the runtime's preview at the bank's timing: neutral, the keys\n"
    "  cosine-eased, the hold, back to neutral (first and last rows neutral). Controls reach\n"
    "  the ARKit curves through the runtime's RigMap; the turn controls drive the rotations\n"
    "  (AU51/52 head yaw 22 deg, AU53/54 pitch 20, AU55/56 roll 20 at weight 1); each eye's\n"
    "  yaw and pitch follow its EyeLook curves with the scales fitted on the app's takes\n"
    "  (0.727/0.428 rad per unit out/in, 0.448/0.612 up/down). Layout, units, the fit and\n"
    "  Unreal import: docs/livelink.md.\n";

}  // namespace

int export_livelink(std::vector<std::string> words) {
  const Args args(with_short_out(std::move(words)), {"help"});
  if (args.has("help")) {
    std::fputs(kExportLivelinkUsage, stdout);
    return 0;
  }
  args.allow_only({"bank", "emotion", "variant", "out", "fps", "help"});
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  const auto bank_path = args.get("bank");
  if (!bank_path) throw UsageError("no bank (--bank FILE)");
  const auto emotion_text = args.get("emotion");
  if (!emotion_text) throw UsageError("no emotion (--emotion EMOTION)");
  const auto emotion = parse_emotion(*emotion_text);
  if (!emotion || *emotion == Emotion::Neutral)
    throw UsageError("unknown emotion '" + *emotion_text + "' (happiness, sadness, anger, fear, surprise, disgust)");
  const auto out = args.get("out");
  if (!out) throw UsageError("no output file (-o OUT.csv)");
  const long long variant = args.integer("variant").value_or(0);
  if (variant < 0) throw UsageError("--variant must be 0 or more, not " + std::to_string(variant));
  evolver::LiveLinkOptions options;
  const long long fps = args.integer("fps").value_or(options.fps);
  if (fps < 1 || fps > evolver::kLiveLinkMaxFps)
    throw UsageError("--fps must be a whole number 1.." + std::to_string(evolver::kLiveLinkMaxFps) + ", not " +
                     std::to_string(fps));
  options.fps = static_cast<int>(fps);

  const OpenedBank opened = open_bank(*bank_path);
  evolver::LiveLinkTake take;
  try {
    take = evolver::livelink_take(opened.bank, *emotion, static_cast<std::size_t>(variant), options);
  } catch (const std::invalid_argument& e) {
    throw Failure(*bank_path + ": " + e.what());
  }
  try {
    evolver::save_livelink_csv(*out, take);
  } catch (const std::runtime_error& e) {
    throw Failure(e.what());
  }
  const auto v = opened.bank.variant(*emotion, static_cast<std::size_t>(variant));
  std::printf("wrote %s: %s variant %lld (%.*s), %zu frames at %d fps (%.2f s)\n", out->c_str(),
              std::string(name_of(*emotion)).c_str(), variant, static_cast<int>(v.id.size()), v.id.data(),
              take.frames.size(), take.fps, double(take.frames.size() - 1) / take.fps);
  return 0;
}

}  // namespace mien::cli
