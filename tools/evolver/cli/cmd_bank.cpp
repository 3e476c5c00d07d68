// cli/cmd_bank.cpp — `mien-evolver bank`: inspect, verify, lint, to-json and prototypes.
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "open_bank.hpp"
#include "mien/bank.hpp"
#include "mien/bank/json.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_edit.hpp"
#include "mien/evolver/apex.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/signature.hpp"

namespace mien::cli {
namespace {

constexpr const char* kBankUsage =
    "usage: mien-evolver bank inspect FILE      controls, emotions, variant counts, ratings\n"
    "       mien-evolver bank verify FILE...    check each file; exit 1 if any is bad\n"
    "       mien-evolver bank lint FILE         implausible faces (the plausibility table) in every\n"
    "                                           variant's keyframes, and variants whose apex lacks\n"
    "                                           their emotion's signature; exit 1 if any\n"
    "       mien-evolver bank to-json FILE      the bank as JSON (same as flatc --json)\n"
    "       mien-evolver bank prototypes -o FILE [--seed N] [--variants N] [--keys N]\n"
    "                                           a bank of FACS-prototype variants\n"
    "       mien-evolver bank merge -o OUT IN...  one bank from several (controls united by name)\n"
    "       mien-evolver bank remove FILE ID...   remove variants by id (atomic rewrite)\n";

int inspect(const std::string& path) {
  const OpenedBank ob = open_bank(path);
  const mien::Bank& b = ob.bank;
  std::printf("%s: mien bank, format %u, %zu bytes\n", path.c_str(), b.format_version(), ob.bytes.size());
  if (!b.name().empty()) std::printf("name: %.*s\n", static_cast<int>(b.name().size()), b.name().data());
  std::printf("timing: %g fps, %u frames per key, hold %u frames\n", double(b.timing().fps),
              b.timing().frames_per_key, b.timing().hold_frames);
  std::printf("controls (%zu):", b.control_count());
  for (std::size_t i = 0; i < b.control_count(); ++i)
    std::printf(" %.*s", static_cast<int>(b.control(i).size()), b.control(i).data());
  std::printf("\n%-10s %8s %10s %10s %10s  %s\n", "emotion", "variants", "rated", "mean", "best", "strategies");
  for (Emotion e : kBasicEmotions) {
    const std::size_t n = b.variant_count(e);
    if (n == 0) continue;
    double sum = 0, best = 0;
    std::size_t rated = 0;
    std::string strategies;
    for (std::size_t i = 0; i < n; ++i) {
      const VariantView v = b.variant(e, i);
      if (v.rating > 0) {
        ++rated;
        sum += v.rating;
        best = std::max(best, double(v.rating));
      }
      const std::string s(v.provenance.strategy.empty() ? "?" : v.provenance.strategy);
      if (strategies.find(s) == std::string::npos) strategies += (strategies.empty() ? "" : ",") + s;
    }
    char mean[16] = "-", top[16] = "-";
    if (rated) {
      std::snprintf(mean, sizeof mean, "%.2f", sum / double(rated));
      std::snprintf(top, sizeof top, "%.0f", best);
    }
    std::printf("%-10s %8zu %10zu %10s %10s  %s\n", std::string(name_of(e)).c_str(), n, rated, mean, top,
                strategies.c_str());
  }
  return 0;
}

int verify(const std::vector<std::string>& paths) {
  int bad = 0;
  for (const auto& p : paths) {
    try {
      const OpenedBank ob = open_bank(p);
      std::printf("%s: ok (%zu controls, %zu variants)\n", p.c_str(), ob.bank.control_count(),
                  ob.bank.total_variants());
    } catch (const Failure& e) {
      std::fprintf(stderr, "mien-evolver bank verify: %s\n", e.what());
      ++bad;
    }
  }
  return bad ? 1 : 0;
}

// Every keyframe of every variant against the plausibility table, for the variant's
// own emotion, and every variant's apex (the face at its strongest) against its
// emotion's signature (signature.hpp): one line per finding, then a summary; 1 when any
// variant has one.
int lint(const std::string& path) {
  const OpenedBank ob = open_bank(path);
  const mien::Bank& b = ob.bank;
  std::vector<std::string> controls;
  for (std::size_t c = 0; c < b.control_count(); ++c) controls.emplace_back(b.control(c));
  std::size_t variants = 0, flagged = 0, unsigned_ = 0;
  std::vector<float> face(controls.size());
  for (Emotion e : kBasicEmotions) {
    const evolver::SignatureChecker signature(controls, e);
    for (std::size_t i = 0; i < b.variant_count(e); ++i) {
      const VariantView v = b.variant(e, i);
      ++variants;
      bool any = false;
      std::vector<std::vector<float>> keys;
      for (std::size_t k = 0; k < v.key_count; ++k) {
        for (std::size_t c = 0; c < controls.size(); ++c) face[c] = v.weight(k, c, controls.size());
        keys.push_back(face);
        for (const auto& viol : evolver::violations(controls, face, e)) {
          std::printf("%.*s key %zu: %s\n", static_cast<int>(v.id.size()), v.id.data(), k, viol.describe().c_str());
          any = true;
        }
      }
      if (any) ++flagged;
      if (keys.empty()) continue;
      const auto missed = signature.missing(evolver::apex_pose(controls, keys));
      for (const auto* clause : missed)
        std::printf("%.*s: lacks the %s signature: %s (%s)\n", static_cast<int>(v.id.size()), v.id.data(),
                    std::string(name_of(e)).c_str(), clause->describe().c_str(), clause->source.c_str());
      if (!missed.empty()) ++unsigned_;
    }
  }
  std::printf("%zu variant%s, %zu with violations, %zu without their emotion's signature\n", variants,
              variants == 1 ? "" : "s", flagged, unsigned_);
  return flagged || unsigned_ ? 1 : 0;
}

int to_json(const std::string& path) {
  const OpenedBank ob = open_bank(path);
  try {
    std::cout << bank::to_json(ob.bytes, path);
  } catch (const bank::BankError& e) {
    throw Failure(e.what());
  }
  return 0;
}

int prototypes(const Args& a) {
  a.allow_only({"o", "seed", "variants", "keys"});
  const auto out = a.get("o");
  if (!out) throw UsageError("prototypes needs -o FILE (--o FILE)");
  bank::PrototypeOptions o;
  if (auto s = a.integer("seed")) o.seed = static_cast<std::uint64_t>(*s);
  if (auto v = a.integer("variants")) o.variants_per_emotion = static_cast<int>(*v);
  if (auto k = a.integer("keys")) o.keys = static_cast<int>(*k);
  try {
    bank::save_bank(*out, bank::prototype_bank(o));
  } catch (const bank::BankError& e) {
    throw Failure(e.what());
  }
  std::printf("wrote %s: %d variants for each of 6 emotions (seed %llu)\n", out->c_str(), o.variants_per_emotion,
              static_cast<unsigned long long>(o.seed));
  return 0;
}

// bank merge -o OUT IN... (evolver helper's addition)
int merge(const Args& a) {
  a.allow_only({"o"});
  const auto out = a.get("o");
  if (!out) throw UsageError("merge needs -o OUT");
  if (a.positional().empty()) throw UsageError("merge needs at least one input bank");
  try {
    std::vector<bank::BankSpec> in;
    for (const auto& f : a.positional()) in.push_back(bank::load_bank(f));
    evolver::MergeReport rep;
    bank::save_bank(*out, evolver::merge_banks(in, a.positional(), &rep));
    std::printf("wrote %s: %d variants (%d duplicates dropped, %d ids renamed)\n", out->c_str(), rep.variants,
                rep.duplicates, rep.renamed);
  } catch (const bank::BankError& e) {
    throw Failure(e.what());
  }
  return 0;
}

// bank remove FILE ID... (evolver helper's addition)
int remove(const Args& a) {
  a.allow_only({});
  const auto& w = a.positional();
  if (w.size() < 2) throw UsageError("remove needs FILE and at least one variant ID");
  try {
    auto spec = bank::load_bank(w[0]);
    const int n = evolver::remove_variants(spec, std::vector<std::string>(w.begin() + 1, w.end()), w[0]);
    bank::save_bank(w[0], spec);
    std::printf("removed %d variant%s from %s\n", n, n == 1 ? "" : "s", w[0].c_str());
  } catch (const bank::BankError& e) {
    throw Failure(e.what());
  }
  return 0;
}

}  // namespace

int cmd_bank(std::vector<std::string> words) {
  if (words.empty() || words[0] == "--help" || words[0] == "-h") {
    std::fputs(kBankUsage, words.empty() ? stderr : stdout);
    return words.empty() ? 2 : 0;
  }
  const std::string sub = words[0];
  words.erase(words.begin());
  for (auto& w : words)
    if (w == "-o") w = "--o";
  const Args a(words);
  if (sub == "prototypes") return prototypes(a);
  if (sub == "merge") return merge(a);
  if (sub == "remove") return remove(a);
  a.allow_only({});
  const auto& files = a.positional();
  if (sub == "verify") {
    if (files.empty()) throw UsageError("verify needs at least one FILE");
    return verify(files);
  }
  if (sub == "inspect" || sub == "to-json" || sub == "lint") {
    if (files.size() != 1) throw UsageError(sub + " needs exactly one FILE");
    if (sub == "lint") return lint(files[0]);
    return sub == "inspect" ? inspect(files[0]) : to_json(files[0]);
  }
  throw UsageError("unknown bank command '" + sub + "' (inspect, verify, lint, to-json, prototypes, merge, remove)");
}

}  // namespace mien::cli
