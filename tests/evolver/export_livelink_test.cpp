// export_livelink_test.cpp — `mien-evolver export livelink` and its library: the CSV has
// exactly the columns the Live Link Face app writes, one play of the variant from neutral
// back to neutral, rows equal to the runtime's preview through the runtime's ARKit map,
// the turn controls as rotations with the app's signs, and one-line errors for bad input.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/livelink.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"
#include "test_util.hpp"
#include "../bank/run_command.hpp"

using mien::evolver::test::TempDir;
namespace ev = mien::evolver;

namespace {

// The header line of a take recorded by the Live Link Face app (anim/alex_rom_3.csv in
// github.com/alexdjulin/LiveLinkFace-CSV-Retarget-For-Motionbuilder), copied verbatim.
constexpr const char* kAppHeader =
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,"
    "EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,"
    "EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,"
    "MouthRight,MouthLeft,MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,"
    "MouthDimpleRight,MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
    "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,"
    "MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,"
    "CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,"
    "LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  double value(std::size_t row, const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return std::stod(rows.at(row).at(i));
    throw std::out_of_range("no column " + column);
  }
};

Csv parse(const std::string& text) {
  Csv csv;
  std::stringstream s(text);
  std::string line;
  std::getline(s, line);
  csv.header = split(line);
  while (std::getline(s, line)) csv.rows.push_back(split(line));
  return csv;
}

std::string csv_text(const ev::LiveLinkTake& take) {
  std::ostringstream out;
  ev::write_livelink_csv(out, take);
  return out.str();
}

// A bank blob kept alive with its Bank.
struct OpenBank {
  std::vector<std::uint8_t> bytes;
  mien::Bank bank;
  explicit OpenBank(const mien::bank::BankSpec& spec) : bytes(mien::bank::write_bank(spec)) {
    auto r = mien::Bank::open(bytes.data(), bytes.size());
    if (!r) throw std::runtime_error(std::string(r.error().what()));
    bank = r.value();
  }
};

mien::bank::BankSpec prototypes() {
  mien::bank::PrototypeOptions o;
  o.seed = 7;
  return mien::bank::prototype_bank(o);
}

// The preview of variant v at time t mapped by a RigMap onto the app's 52 names, built
// here from the app's header (not from the exporter's table).
std::vector<float> expected_row(const mien::Bank& bank, mien::Emotion e, std::size_t index, float t) {
  const auto names = split(kAppHeader);
  const std::vector<std::string_view> targets(names.begin() + 2, names.begin() + 2 + 52);
  const auto map = mien::RigMap::build(bank, targets);
  EXPECT_TRUE(map) << map.error().what();
  const auto v = bank.variant(e, index);
  const std::size_t C = bank.control_count();
  std::vector<float> keys(std::size_t(v.key_count) * C), w(C), out(52);
  for (std::size_t k = 0; k < v.key_count; ++k)
    for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
  mien::sample_preview(keys, v.key_count, C, bank.timing(), t, true, w);
  map->apply(w, out);
  return out;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

TEST(LiveLink, HeaderIsExactlyTheAppsColumns) {
  const OpenBank ob(prototypes());
  const auto text = csv_text(ev::livelink_take(ob.bank, mien::Emotion::Anger, 0));
  EXPECT_EQ(text.substr(0, text.find('\n')), kAppHeader);
  const Csv csv = parse(text);
  ASSERT_EQ(csv.header.size(), 63u);  // Timecode, BlendShapeCount, 52 curves, 9 rotations
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), 63u);
    EXPECT_EQ(row[1], "61");  // the app writes 61 on every row
  }
}

TEST(LiveLink, RowsAreOnePlayFromNeutralBackToNeutral) {
  const OpenBank ob(prototypes());
  const auto& timing = ob.bank.timing();  // 24 fps, 4 frames per key, hold 8
  const auto v = ob.bank.variant(mien::Emotion::Anger, 1);
  const double cycle_bank_frames = (v.key_count + 1.0) * timing.frames_per_key + timing.hold_frames;
  for (int fps : {60, 24, 25, 30}) {
    ev::LiveLinkOptions o;
    o.fps = fps;
    const Csv csv = parse(csv_text(ev::livelink_take(ob.bank, mien::Emotion::Anger, 1, o)));
    const auto frames = static_cast<std::size_t>(std::ceil(cycle_bank_frames * fps / timing.fps - 1e-9));
    ASSERT_EQ(csv.rows.size(), frames + 1) << fps << " fps";
    for (std::size_t c = 2; c < 63; ++c) {
      EXPECT_EQ(std::stod(csv.rows.front()[c]), 0.0) << csv.header[c];
      EXPECT_EQ(std::stod(csv.rows.back()[c]), 0.0) << csv.header[c];
    }
    // the face moves in between: anger lowers the brows (AU4 -> BrowDown) at the hold
    double peak = 0;
    for (std::size_t r = 0; r < csv.rows.size(); ++r) peak = std::max(peak, csv.value(r, "BrowDownLeft"));
    EXPECT_GT(peak, 0.3) << fps << " fps";
  }
}

TEST(LiveLink, ARowIsTheRuntimesPreviewThroughTheArkitMap) {
  const OpenBank ob(prototypes());
  for (auto e : {mien::Emotion::Anger, mien::Emotion::Happiness, mien::Emotion::Surprise}) {
    const Csv csv = parse(csv_text(ev::livelink_take(ob.bank, e, 2)));
    for (std::size_t r : {std::size_t(5), std::size_t(17), std::size_t(40), csv.rows.size() - 3}) {
      const auto want = expected_row(ob.bank, e, 2, static_cast<float>(double(r) / 60.0));
      double sum = 0;
      for (std::size_t i = 0; i < 52; ++i) {
        const double got = std::stod(csv.rows[r][2 + i]);
        EXPECT_NEAR(got, want[i], 1e-9) << name_of(e) << " row " << r << " " << csv.header[2 + i];
        EXPECT_GE(got, 0.0);
        EXPECT_LE(got, 1.0);
        sum += got;
      }
      if (r == 17) {
        EXPECT_GT(sum, 0.5) << name_of(e) << ": row 17 is mid-play, not neutral";
      }
    }
  }
}

TEST(LiveLink, TurnControlsBecomeRotationsWithTheAppsSigns) {
  // A hand-made variant that turns head and eyes to the left and the eyes up, fully.
  mien::bank::BankSpec spec;
  spec.controls = mien::bank::default_controls();
  const auto at = [&](const char* name) {
    for (std::size_t i = 0; i < spec.controls.size(); ++i)
      if (spec.controls[i] == name) return i;
    throw std::out_of_range(name);
  };
  std::vector<float> key(spec.controls.size(), 0.0f);
  key[at("AU51")] = 1.0f;
  key[at("AU61")] = 1.0f;
  key[at("AU63")] = 0.5f;
  mien::bank::VariantSpec v;
  v.id = "look-left";
  v.keyframes = {key, key};
  spec.emotions[mien::Emotion::Surprise] = {v};
  const OpenBank ob(spec);
  const Csv csv = parse(csv_text(ev::livelink_take(ob.bank, mien::Emotion::Surprise, 0)));
  // The hold: 2 keys x 4 frames at 24 fps = 1/3 s, held 8 frames; row 30 at 60 fps is in it.
  const std::size_t r = 30;
  // In the app's takes a yaw toward the subject's left and a pitch up are negative
  // (docs/livelink.md); values in radians.
  EXPECT_NEAR(csv.value(r, "HeadYaw"), -22.0 * kDeg, 1e-6);
  EXPECT_NEAR(csv.value(r, "HeadPitch"), 0.0, 1e-12);
  EXPECT_NEAR(csv.value(r, "HeadRoll"), 0.0, 1e-12);
  // The eyes follow their own EyeLook curves with the scales fitted on the app's takes:
  // the left eye looks out and the right eye in, so both turn left (negative yaw); both
  // look up (negative pitch). Neither rolls.
  const ev::LiveLinkAngles a;
  EXPECT_NEAR(csv.value(r, "LeftEyeYaw"),
              a.eye_in * csv.value(r, "EyeLookInLeft") - a.eye_out * csv.value(r, "EyeLookOutLeft"), 1e-6);
  EXPECT_NEAR(csv.value(r, "RightEyeYaw"),
              a.eye_out * csv.value(r, "EyeLookOutRight") - a.eye_in * csv.value(r, "EyeLookInRight"), 1e-6);
  EXPECT_LT(csv.value(r, "LeftEyeYaw"), -0.9 * a.eye_out);
  EXPECT_LT(csv.value(r, "RightEyeYaw"), -0.9 * a.eye_in);
  for (const char* eye : {"Left", "Right"}) {
    const std::string e(eye);
    EXPECT_NEAR(csv.value(r, e + "EyePitch"),
                a.eye_down * csv.value(r, "EyeLookDown" + e) - a.eye_up * csv.value(r, "EyeLookUp" + e), 1e-6)
        << eye;
    EXPECT_LT(csv.value(r, e + "EyePitch"), 0.0) << eye;
    EXPECT_EQ(csv.value(r, e + "EyeRoll"), 0.0) << eye;
  }
  // ... and the eye curves agree, as in the app's takes: left eye out, right eye in, up.
  EXPECT_GT(csv.value(r, "EyeLookOutLeft"), 0.9);
  EXPECT_GT(csv.value(r, "EyeLookInRight"), 0.9);
  EXPECT_EQ(csv.value(r, "EyeLookInLeft"), 0.0);
  EXPECT_GT(csv.value(r, "EyeLookUpLeft"), 0.0);
  EXPECT_EQ(csv.value(csv.rows.size() - 1, "HeadYaw"), 0.0);
}

TEST(LiveLink, TimecodeCountsAtTheAppsSixtyWhateverTheRate) {
  EXPECT_EQ(ev::livelink_timecode(0, 60), "00:00:00:00.000");
  EXPECT_EQ(ev::livelink_timecode(59, 60), "00:00:00:59.000");
  EXPECT_EQ(ev::livelink_timecode(61, 60), "00:00:01:01.000");
  EXPECT_EQ(ev::livelink_timecode(60 * 3661 + 7, 60), "01:01:01:07.000");
  // 30 fps: the frame field steps 00, 02, ..., 58 as in the app's 30 fps takes.
  EXPECT_EQ(ev::livelink_timecode(1, 30), "00:00:00:02.000");
  EXPECT_EQ(ev::livelink_timecode(29, 30), "00:00:00:58.000");
  EXPECT_EQ(ev::livelink_timecode(30, 30), "00:00:01:00.000");
  // Rates that do not divide 60: the row's time, with the sub-frame in thousandths.
  EXPECT_EQ(ev::livelink_timecode(1, 24), "00:00:00:02.500");
  EXPECT_EQ(ev::livelink_timecode(49, 24), "00:00:02:02.500");
  EXPECT_EQ(ev::livelink_timecode(1, 25), "00:00:00:02.400");
  EXPECT_EQ(ev::livelink_timecode(1, 50), "00:00:00:01.200");
  EXPECT_EQ(ev::livelink_timecode(3, 120), "00:00:00:01.500");
  const OpenBank ob(prototypes());
  ev::LiveLinkOptions o;
  o.fps = 30;
  const Csv csv = parse(csv_text(ev::livelink_take(ob.bank, mien::Emotion::Fear, 0, o)));
  for (std::size_t r = 0; r < csv.rows.size(); ++r) EXPECT_EQ(csv.rows[r][0], ev::livelink_timecode(r, 30));
  EXPECT_EQ(csv.rows[31][0], "00:00:01:02.000");
}

namespace {

struct Timecode {
  int h = -1, m = -1, s = -1, ff = -1, sub = -1;
};

// "HH:MM:SS:FF.mmm", every field its exact width; h = -1 when the text is not one.
Timecode timecode_of(const std::string& t) {
  Timecode c;
  if (t.size() != 15 || t[2] != ':' || t[5] != ':' || t[8] != ':' || t[11] != '.') return c;
  for (std::size_t i : {0, 1, 3, 4, 6, 7, 9, 10, 12, 13, 14})
    if (t[i] < '0' || t[i] > '9') return c;
  c = {std::stoi(t.substr(0, 2)), std::stoi(t.substr(3, 2)), std::stoi(t.substr(6, 2)), std::stoi(t.substr(9, 2)),
       std::stoi(t.substr(12, 3))};
  return c;
}

}  // namespace

// A real take, recorded by the app at 30 fps (tests/evolver/data/livelink/SOURCE.md): mien's
// file has its header byte for byte and its timecode pattern at the same rate.
TEST(LiveLink, FollowsARealTakesHeaderAndTimecode) {
  std::ifstream f(std::filesystem::path(MIEN_SOURCE_DIR) / "tests/evolver/data/livelink/S07-001_excerpt.csv");
  ASSERT_TRUE(f) << "tests/evolver/data/livelink/S07-001_excerpt.csv missing";
  const std::string real_text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const Csv real = parse(real_text);
  ASSERT_GE(real.rows.size(), 10u);

  const OpenBank ob(prototypes());
  ev::LiveLinkOptions o;
  o.fps = 30;
  const std::string ours_text = csv_text(ev::livelink_take(ob.bank, mien::Emotion::Anger, 1, o));
  EXPECT_EQ(ours_text.substr(0, ours_text.find('\n')), real_text.substr(0, real_text.find('\n')));
  const Csv ours = parse(ours_text);
  ASSERT_GE(ours.rows.size(), 40u);

  // The pattern of a 30 fps take: every row's timecode well formed, the frame field within
  // the 60-count, consecutive rows 2 frames apart (mod 60, so across a second too), the
  // sub-frame the same on every row (the real clock drifts it by a few thousandths).
  const auto pattern = [](const Csv& csv, int sub_slack, const char* who) {
    Timecode prev = timecode_of(csv.rows[0][0]);
    for (std::size_t r = 0; r < csv.rows.size(); ++r) {
      const Timecode t = timecode_of(csv.rows[r][0]);
      ASSERT_GE(t.h, 0) << who << " row " << r << ": " << csv.rows[r][0];
      EXPECT_EQ(csv.rows[r][1], "61") << who << " row " << r;
      EXPECT_LT(t.ff, 60) << who << " row " << r;
      EXPECT_LE(std::abs(t.sub - prev.sub), sub_slack) << who << " row " << r;
      if (r > 0) {
        EXPECT_EQ((t.ff - prev.ff + 60) % 60, 2) << who << " row " << r << ": " << csv.rows[r][0];
        EXPECT_EQ((t.h * 3600 + t.m * 60 + t.s) - (prev.h * 3600 + prev.m * 60 + prev.s), t.ff < prev.ff ? 1 : 0)
            << who << " row " << r;
      }
      prev = t;
    }
  };
  pattern(real, 2, "real take");
  pattern(ours, 0, "mien");

  // The eye rule applied to the real take's curves gives back its angles (pitch within
  // 0.01 rad, yaw within 0.1: the yaw fit's rms is 0.05).
  const ev::LiveLinkAngles a;
  for (std::size_t r = 0; r < real.rows.size(); ++r)
    for (const char* eye : {"Left", "Right"}) {
      const std::string e(eye);
      const double out = real.value(r, "EyeLookOut" + e), in = real.value(r, "EyeLookIn" + e);
      const double yaw = e == "Left" ? a.eye_in * in - a.eye_out * out : a.eye_out * out - a.eye_in * in;
      const double pitch = a.eye_down * real.value(r, "EyeLookDown" + e) - a.eye_up * real.value(r, "EyeLookUp" + e);
      EXPECT_NEAR(real.value(r, e + "EyeYaw"), yaw, 0.1) << eye << " row " << r;
      EXPECT_NEAR(real.value(r, e + "EyePitch"), pitch, 0.01) << eye << " row " << r;
    }
}

TEST(LiveLink, BadInputIsRefusedWithOneLine) {
  const OpenBank ob(prototypes());  // four variants per emotion
  try {
    (void)ev::livelink_take(ob.bank, mien::Emotion::Anger, 4);
    FAIL() << "variant 4 of 4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 anger variants (0..3)"), std::string::npos) << e.what();
  }
  mien::bank::PrototypeOptions only;
  only.emotions = {mien::Emotion::Anger};
  const OpenBank anger(mien::bank::prototype_bank(only));
  try {
    (void)ev::livelink_take(anger.bank, mien::Emotion::Sadness, 0);
    FAIL() << "a missing emotion accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no sadness variants"), std::string::npos) << e.what();
  }
  for (int fps : {0, -5, ev::kLiveLinkMaxFps + 1}) {
    ev::LiveLinkOptions o;
    o.fps = fps;
    EXPECT_THROW((void)ev::livelink_take(ob.bank, mien::Emotion::Anger, 0, o), std::invalid_argument) << fps;
  }
}

// The command itself, as a user runs it.
TEST(LiveLink, CommandWritesTheFileAndNamesTheFaults) {
  const std::filesystem::path exe = MIEN_EVOLVER_EXE;
  ASSERT_TRUE(std::filesystem::exists(exe)) << exe << " is not built";
  TempDir dir;
  const auto bank = dir / "p.mienbank", out = dir / "anger.csv";
  mien::bank::save_bank(bank, prototypes());
  const auto run = [&](const std::string& args, std::string& output) {
    const auto r = mien::test::run_command(exe.string() + " export livelink " + args);
    output = r.out + r.err;
    return r.exit_code;
  };
  std::string o;
  ASSERT_EQ(run("--bank " + bank.string() + " --emotion angry --variant 3 -o " + out.string(), o), 0) << o;
  std::ifstream f(out);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header, kAppHeader);

  EXPECT_EQ(run("--bank " + bank.string() + " --emotion anger --variant 9 -o " + out.string(), o), 1);
  EXPECT_NE(o.find(bank.string()), std::string::npos) << o;
  EXPECT_NE(o.find("4 anger variants"), std::string::npos) << o;
  EXPECT_EQ(std::count(o.begin(), o.end(), '\n'), 1) << o;

  EXPECT_EQ(run("--bank " + (dir / "missing.mienbank").string() + " --emotion anger -o " + out.string(), o), 1);
  EXPECT_NE(o.find("missing.mienbank"), std::string::npos) << o;
  EXPECT_EQ(run("--bank " + bank.string() + " --emotion anger --fps 29.97 -o " + out.string(), o), 2);
  EXPECT_NE(o.find("--fps"), std::string::npos) << o;
  EXPECT_EQ(run("--bank " + bank.string() + " --emotion calm -o " + out.string(), o), 2);
  EXPECT_NE(o.find("calm"), std::string::npos) << o;
}

// Issue 27 item 12: the file is written safely. A FIFO or a symlink at the output path is
// refused (exit 1, nothing written through it); a write that fails part-way (a file-size
// limit, as a full disk would) exits 1 and leaves the good file as it was.
TEST(LiveLink, CommandRefusesUnsafeTargetsAndKeepsTheGoodFileOnAFailedWrite) {
  const std::filesystem::path exe = MIEN_EVOLVER_EXE;
  ASSERT_TRUE(std::filesystem::exists(exe)) << exe << " is not built";
  TempDir dir;
  const auto bank = dir / "p.mienbank", good = dir / "good.csv", victim = dir / "victim.txt";
  mien::bank::save_bank(bank, prototypes());
  const auto run = [&](const std::filesystem::path& out, std::string& output) {
    const auto r = mien::test::run_command(exe.string() + " export livelink --bank " + bank.string() +
                                           " --emotion anger -o " + out.string());
    output = r.out + r.err;
    return r.exit_code;
  };
  std::string o;
  const auto fifo = dir / "take.fifo", link = dir / "take.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  { std::ofstream(victim) << "keep me"; }
  std::filesystem::create_symlink(victim, link);
  EXPECT_EQ(run(fifo, o), 1) << o;
  EXPECT_NE(o.find("it is a FIFO, not a regular file"), std::string::npos) << o;
  EXPECT_TRUE(std::filesystem::is_fifo(std::filesystem::symlink_status(fifo)));
  EXPECT_EQ(run(link, o), 1) << o;
  EXPECT_NE(o.find("it is a symbolic link, not a regular file"), std::string::npos) << o;
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(link)));
  std::ifstream v(victim);
  std::string kept((std::istreambuf_iterator<char>(v)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "keep me");

  ASSERT_EQ(run(good, o), 0) << o;
  const auto size = std::filesystem::file_size(good);
  ASSERT_GT(size, 8192u);
  std::ifstream g0(good);
  const std::string before((std::istreambuf_iterator<char>(g0)), std::istreambuf_iterator<char>());
  // The child inherits a 4 KiB file-size limit (and SIGXFSZ ignored): its write fails.
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const int code = run(good, o);
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(code, 1) << o;
  EXPECT_NE(o.find("good.csv\": write failed: "), std::string::npos) << o;
  EXPECT_EQ(std::count(o.begin(), o.end(), '\n'), 1) << o;
  EXPECT_EQ(o.find("wrote"), std::string::npos) << o;
  std::ifstream g1(good);
  const std::string after((std::istreambuf_iterator<char>(g1)), std::istreambuf_iterator<char>());
  EXPECT_EQ(after, before);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 5u) << "a temporary file was left behind";  // bank, good, victim, fifo, link
}
