// rules.cpp — parsing and matching of the dialogue rules (see rules.hpp).
#include "rules.hpp"

#include <array>
#include <cmath>

#include <cctype>
#include <charconv>
#include <cstdlib>

#include "mien/text.hpp"

namespace mien::eca {
namespace {

float parse_number(std::string_view s, const std::string& where, const char* what) {
  s = trim(s);
  std::string str(s);
  char* end = nullptr;
  const float v = std::strtof(str.c_str(), &end);
  if (str.empty() || end != str.c_str() + str.size())
    throw RulesError(where + ": " + what + " must be a number, got '" + str + "'");
  return v;
}

Emotion parse_basic_emotion(std::string_view s, const std::string& where) {
  const auto e = parse_emotion(trim(s));
  if (!e || *e == Emotion::Neutral)
    throw RulesError(where + ": unknown emotion '" + std::string(trim(s)) +
                     "' (happiness, sadness, anger, fear, surprise, disgust)");
  return *e;
}

}  // namespace

std::string normalise_phrase(std::string_view text) {
  std::string out = " ";
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
    else if (out.back() != ' ') out += ' ';
  }
  if (out.back() != ' ') out += ' ';
  return out;
}

const Rule& Rules::match(std::string_view line) const {
  const std::string said = normalise_phrase(line);
  for (const Rule& r : rules)
    for (const std::string& p : r.patterns)
      if (said.find(p) != std::string::npos) return r;
  return fallback;
}

Rules parse_rules(std::string_view text, const std::string& source) {
  Rules out;
  enum class Section { None, Settings, Event, Rule, Default } section = Section::None;
  bool have_default = false;
  int line_no = 0;
  int last_line = 0;  // the last line with content, for errors found at the end
  Rule* rule = nullptr;
  Event* event = nullptr;
  // Event names used by rules are resolved at the end, so rules may come first.
  std::vector<std::pair<std::size_t, std::string>> pending;  // (rule index or -1 default, name)
  std::vector<std::string> pending_where;

  auto finish_rule = [&](const std::string& where) {
    if (!rule) return;
    if (rule->reply.empty()) throw RulesError(where + ": the rule that starts on line " +
                                              std::to_string(rule->line) + " has no reply");
    if (section == Section::Rule && rule->patterns.empty())
      throw RulesError(where + ": the rule that starts on line " + std::to_string(rule->line) + " has no match");
  };

  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    // LF or CRLF line ends; a carriage return anywhere else would be quoted back into a
    // message as a line break of its own.
    const std::size_t cr = raw.find('\r');
    if (cr != std::string_view::npos && cr + 1 != raw.size())
      throw RulesError(where + ": a carriage return inside the line (save the file with LF or CRLF line ends)");
    const std::string_view line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    last_line = line_no;

    if (line.front() == '[') {
      if (line.back() != ']') throw RulesError(where + ": section header must end with ']'");
      finish_rule(where);
      rule = nullptr;
      event = nullptr;
      const std::string_view head = trim(line.substr(1, line.size() - 2));
      if (head == "settings") {
        section = Section::Settings;
      } else if (head == "rule") {
        section = Section::Rule;
        out.rules.push_back(Rule{});
        rule = &out.rules.back();
        rule->line = line_no;
      } else if (head == "default") {
        if (have_default) throw RulesError(where + ": a second [default] section");
        have_default = true;
        section = Section::Default;
        rule = &out.fallback;
        rule->line = line_no;
      } else if (head.rfind("event", 0) == 0 && (head.size() == 5 || head[5] == ' ')) {
        const std::string name(trim(head.substr(5)));
        if (name.empty()) throw RulesError(where + ": [event] needs a name, e.g. [event insult]");
        for (const auto& e : out.events)
          if (e.name == name) throw RulesError(where + ": event '" + name + "' is defined twice");
        section = Section::Event;
        out.events.push_back(Event{name, {}});
        event = &out.events.back();
      } else {
        throw RulesError(where + ": unknown section [" + std::string(head) +
                         "] (settings, event NAME, rule, default)");
      }
      continue;
    }

    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) throw RulesError(where + ": expected 'key = value'");
    const std::string key(trim(line.substr(0, eq)));
    const std::string_view value = trim(line.substr(eq + 1));
    switch (section) {
      case Section::None:
        throw RulesError(where + ": '" + key + "' outside any section");
      case Section::Settings:
        if (key == "half_life") {
          out.settings.half_life = parse_number(value, where, "half_life");
          if (!(out.settings.half_life > 0.0f)) throw RulesError(where + ": half_life must be > 0");
        } else if (key == "threshold") {
          out.settings.threshold = parse_number(value, where, "threshold");
          if (!(out.settings.threshold >= 0.0f && out.settings.threshold < 1.0f))
            throw RulesError(where + ": threshold must be in [0, 1)");
        } else {
          throw RulesError(where + ": unknown setting '" + key + "' (half_life, threshold)");
        }
        break;
      case Section::Event: {
        const Emotion e = parse_basic_emotion(key, where);
        const float amount = parse_number(value, where, "the amount");
        if (!(amount >= -1.0f && amount <= 1.0f)) throw RulesError(where + ": amount must be in [-1, 1]");
        event->effect.delta[index_of(e)] = amount;
        break;
      }
      case Section::Rule:
      case Section::Default:
        if (key == "match") {
          if (section == Section::Default) throw RulesError(where + ": [default] takes no match");
          std::size_t start = 0;
          const std::string v(value);
          while (start <= v.size()) {
            const std::size_t bar = v.find('|', start);
            const std::string p = normalise_phrase(v.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
            if (p == " ") throw RulesError(where + ": empty pattern in match");
            rule->patterns.push_back(p);
            if (bar == std::string::npos) break;
            start = bar + 1;
          }
        } else if (key == "reply") {
          if (value.empty()) throw RulesError(where + ": empty reply");
          rule->reply = std::string(value);
        } else if (key == "event") {
          pending.emplace_back(section == Section::Default ? SIZE_MAX : out.rules.size() - 1, std::string(value));
          pending_where.push_back(where);
        } else if (key == "emotion") {
          const std::size_t sp = value.find_last_of(" \t");
          if (sp == std::string_view::npos) throw RulesError(where + ": emotion wants 'EMOTION LEVEL', e.g. anger 0.7");
          const Emotion e = parse_basic_emotion(value.substr(0, sp), where);
          const float level = parse_number(value.substr(sp + 1), where, "the level");
          if (!(level > 0.0f && level <= 1.0f)) throw RulesError(where + ": level must be in (0, 1]");
          rule->push = std::make_pair(e, level);
        } else if (key == "look") {
          // YAW PITCH SECONDS, whitespace-separated.
          std::array<float, 3> v{};
          std::size_t at = 0;
          for (std::size_t i = 0; i < 3; ++i) {
            while (at < value.size() && (value[at] == ' ' || value[at] == '\t')) ++at;
            std::size_t end = at;
            while (end < value.size() && value[end] != ' ' && value[end] != '\t') ++end;
            if (at == end) throw RulesError(where + ": look wants 'YAW PITCH SECONDS', e.g. look = 30 -5 1.5");
            v[i] = parse_number(value.substr(at, end - at), where, i == 0 ? "the yaw" : i == 1 ? "the pitch" : "the seconds");
            at = end;
          }
          if (trim(value.substr(at)).size()) throw RulesError(where + ": look wants 'YAW PITCH SECONDS' and nothing more");
          if (!(std::fabs(v[0]) <= 90.0f && std::fabs(v[1]) <= 60.0f))
            throw RulesError(where + ": look's yaw must be in [-90, 90] and pitch in [-60, 60] degrees");
          if (!(v[2] > 0.0f && v[2] <= 30.0f)) throw RulesError(where + ": look's seconds must be in (0, 30]");
          rule->look = Look{v[0], v[1], v[2]};
        } else if (key == "bml") {
          // One or more <bml> blocks on this line; their errors point at this line. The
          // rules are written for mien: what a partial realizer would skip is refused here.
          try {
            rule->bml = parse_bml(value, source);
          } catch (const BmlError& e) {
            throw RulesError(where + ": bml: " + e.message);
          }
          for (const BmlBlock& b : rule->bml)
            if (!b.warnings.empty())
              throw RulesError(where + ": bml: " + (b.warnings[0].element.empty() ? "" : "<" + b.warnings[0].element + "> ") +
                               b.warnings[0].message);
        } else {
          throw RulesError(where + ": unknown key '" + key + "' (match, reply, event, emotion, look, bml)");
        }
        break;
    }
  }
  const std::string end = source + ":" + std::to_string(last_line);
  finish_rule(end);
  if (!have_default) out.fallback.reply = "...";
  if (out.rules.empty()) throw RulesError(source + ": no [rule] sections");
  for (std::size_t i = 0; i < pending.size(); ++i) {
    const auto& [which, name] = pending[i];
    std::size_t found = SIZE_MAX;
    for (std::size_t e = 0; e < out.events.size(); ++e)
      if (out.events[e].name == name) found = e;
    if (found == SIZE_MAX) throw RulesError(pending_where[i] + ": unknown event '" + name + "'");
    (which == SIZE_MAX ? out.fallback : out.rules[which]).events.push_back(found);
  }
  return out;
}

}  // namespace mien::eca
