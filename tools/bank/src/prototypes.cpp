// prototypes.cpp — see prototypes.hpp. Every variant: the prototype AUs peak at a
// drawn intensity (0.55..1.0), each AU's onset starts 0-1 keys late and ramps over
// 2-4 keys, the apex may relax slightly on the last key, and 0-2 extra target AUs of
// the emotion join at low weight. natural_intensity = mean prototype peak.
#include "mien/bank/prototypes.hpp"

#include <algorithm>
#include <random>

#include "mien/bank/facs_targets.hpp"
#include "mien/facs.hpp"
#include "mien/limits.hpp"

namespace mien::bank {
namespace {

struct Rng {
  std::mt19937_64 g;
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53; }
  int integer(int lo, int hi) { return lo + static_cast<int>(g() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

int control_of(const std::vector<std::string>& controls, int au) {
  const std::string code = "AU" + std::to_string(au);
  for (std::size_t i = 0; i < controls.size(); ++i)
    if (controls[i] == code) return static_cast<int>(i);
  return -1;
}

}  // namespace

BankSpec prototype_bank(const PrototypeOptions& o) {
  if (o.variants_per_emotion < 1) throw BankError("variants per emotion must be >= 1");
  if (o.keys < 1 || o.keys > static_cast<int>(kMaxKeys)) throw BankError("keys must be in 1..64");
  BankSpec spec;
  spec.name = "FACS prototypes (seed " + std::to_string(o.seed) + ")";
  spec.controls = o.controls.empty() ? default_controls() : o.controls;
  const std::vector<Emotion> emotions =
      o.emotions.empty() ? std::vector<Emotion>(kBasicEmotions.begin(), kBasicEmotions.end()) : o.emotions;
  Rng rng{std::mt19937_64(o.seed)};
  const std::string params = "{\"generator\":\"prototype\",\"variants_per_emotion\":" +
                             std::to_string(o.variants_per_emotion) + ",\"keys\":" + std::to_string(o.keys) + "}";
  for (Emotion e : emotions) {
    const auto proto = facs::composite_aus(e);
    const auto targets = facs::target_aus(e);
    for (int au : proto)
      if (control_of(spec.controls, au) < 0)
        throw BankError(std::string(name_of(e)) + " prototype needs control AU" + std::to_string(au));
    for (int v = 0; v < o.variants_per_emotion; ++v) {
      VariantSpec var;
      var.id = std::string(name_of(e)) + "-proto-" + std::to_string(v + 1);
      var.keyframes.assign(static_cast<std::size_t>(o.keys), std::vector<float>(spec.controls.size(), 0.0f));
      const bool relax_apex = rng.uniform(0, 1) < 0.4;
      auto add_au = [&](int au, double peak) {
        const int c = control_of(spec.controls, au);
        if (c < 0) return;
        const int delay = rng.integer(0, 1);
        const double ramp = rng.uniform(2.0, 4.0);
        for (int k = 0; k < o.keys; ++k) {
          double env = std::clamp((k + 1 - delay) / ramp, 0.0, 1.0);
          if (o.keys == 1) env = 1.0;
          if (relax_apex && k == o.keys - 1 && o.keys > 2) env *= 0.9;
          auto& w = var.keyframes[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)];
          w = std::clamp(static_cast<float>(w + peak * env), 0.0f, 1.0f);
        }
      };
      double sum = 0;
      for (int au : proto) {
        const double peak = rng.uniform(0.55, 1.0);
        sum += peak;
        add_au(au, peak);
      }
      const int extras = rng.integer(0, 2);
      for (int x = 0; x < extras; ++x) {
        const int au = targets[static_cast<std::size_t>(rng.integer(0, static_cast<int>(targets.size()) - 1))];
        if (std::find(proto.begin(), proto.end(), au) != proto.end()) continue;
        add_au(au, rng.uniform(0.1, 0.35));
      }
      var.natural_intensity = static_cast<float>(std::clamp(sum / static_cast<double>(proto.size()), 0.3, 1.0));
      var.provenance.strategy = "prototype";
      var.provenance.manual = false;
      var.provenance.parameters_json = params;
      var.provenance.seed = o.seed;
      spec.emotions[e].push_back(std::move(var));
    }
  }
  return spec;
}

}  // namespace mien::bank
