// credible_faces.cpp — the credible faces of credible_faces.hpp: parsing and validating
// the data file's JSON (compiled in from tools/evolver/data/credible_faces.json).
#include "mien/evolver/credible_faces.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/data/credible_faces_data.hpp"  // generated from data/credible_faces.json
#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

using nlohmann::json;

[[noreturn]] void bad(std::size_t face, const std::string& field, const std::string& what) {
  throw std::invalid_argument("credible faces[" + std::to_string(face) + "]: '" + field + "': " + what);
}

std::string required_text(const json& row, std::size_t i, const char* field) {
  const auto it = row.find(field);
  if (it == row.end()) bad(i, field, "missing");
  if (!it->is_string() || it->get_ref<const std::string&>().empty()) bad(i, field, "must be a non-empty string");
  return it->get<std::string>();
}

bool is_au(int au) {
  return std::any_of(facs::kDefaultControls.begin(), facs::kDefaultControls.end(),
                     [au](const facs::ControlInfo& c) { return c.au == au; });
}

}  // namespace

std::vector<CredibleFace> parse_credible_faces(std::string_view json_text) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("credible faces: not JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("faces") || !doc["faces"].is_array())
    throw std::invalid_argument("credible faces: expected an object with a \"faces\" array");
  static const std::set<std::string> kFields = {"emotion", "name", "aus", "source"};
  std::vector<CredibleFace> out;
  std::set<std::pair<Emotion, std::string>> names;
  const json& rows = doc["faces"];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json& row = rows[i];
    if (!row.is_object()) throw std::invalid_argument("credible faces[" + std::to_string(i) + "]: not an object");
    for (auto it = row.begin(); it != row.end(); ++it)
      if (!kFields.count(it.key())) bad(i, it.key(), "unknown field");
    CredibleFace f;
    const std::string emotion = required_text(row, i, "emotion");
    if (!parse_emotion_name(emotion, f.emotion) || f.emotion == Emotion::Neutral)
      bad(i, "emotion", "unknown emotion '" + emotion + "' (one of the six basic emotions)");
    f.name = required_text(row, i, "name");
    if (!names.insert({f.emotion, f.name}).second)
      bad(i, "name", "'" + f.name + "' is already a face of " + std::string(name_of(f.emotion)));
    const auto aus = row.find("aus");
    if (aus == row.end()) bad(i, "aus", "missing");
    if (!aus->is_object() || aus->empty()) bad(i, "aus", "must be a non-empty object of AU levels");
    for (auto it = aus->begin(); it != aus->end(); ++it) {
      const auto au = facs::parse_au(it.key());
      if (!au || !is_au(*au)) bad(i, "aus", "unknown AU '" + it.key() + "'");
      if (!it->is_number()) bad(i, "aus", it.key() + " must be a number");
      const double level = it->get<double>();
      if (!(level > 0.0 && level <= 1.0)) bad(i, "aus", it.key() + " must be in (0, 1], got " + it->dump());
      if (std::any_of(f.aus.begin(), f.aus.end(), [&](const auto& p) { return p.first == *au; }))
        bad(i, "aus", it.key() + " is given twice");
      f.aus.emplace_back(*au, static_cast<float>(level));
    }
    std::sort(f.aus.begin(), f.aus.end());
    f.source = required_text(row, i, "source");
    out.push_back(std::move(f));
  }
  return out;
}

std::span<const CredibleFace> credible_faces() {
  static const std::vector<CredibleFace> faces = [] {
    try {
      auto v = parse_credible_faces(data::kCredibleFacesJson);
      for (Emotion e : kBasicEmotions)
        if (std::none_of(v.begin(), v.end(), [e](const CredibleFace& f) { return f.emotion == e; }))
          throw std::invalid_argument("no face of " + std::string(name_of(e)));
      return v;
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("the embedded tools/evolver/data/credible_faces.json is malformed: ") +
                               e.what());
    }
  }();
  return faces;
}

std::vector<const CredibleFace*> credible_faces(Emotion e) {
  std::vector<const CredibleFace*> out;
  for (const auto& f : credible_faces())
    if (f.emotion == e) out.push_back(&f);
  return out;
}

std::vector<float> to_weights(const CredibleFace& f, const std::vector<std::string>& controls) {
  std::vector<float> w(controls.size(), 0.0f);
  for (const auto& [au, level] : f.aus) {
    const int i = au_index(controls, au);
    if (i >= 0) w[static_cast<std::size_t>(i)] = level;
  }
  return w;
}

}  // namespace mien::evolver
