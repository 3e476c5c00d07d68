// cli/args.cpp — see args.hpp.
#include "args.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>

namespace mien::cli {

std::vector<std::string> with_short_out(std::vector<std::string> words) {
  for (auto& w : words)
    if (w == "-o") w = "--out";
  return words;
}

Args::Args(std::vector<std::string> words, std::initializer_list<std::string_view> switches) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.size() > 2 && w.rfind("--", 0) == 0) {
      const auto eq = w.find('=');
      std::string name = w.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      const bool is_switch = std::find(switches.begin(), switches.end(), name) != switches.end();
      if (is_switch) {
        if (eq != std::string::npos) throw UsageError("option --" + name + " takes no value");
        switches_given_.push_back(name);
      } else if (eq != std::string::npos) {
        values_[name] = w.substr(eq + 1);
      } else {
        if (i + 1 >= words.size()) throw UsageError("option --" + name + " needs a value");
        values_[name] = words[++i];
      }
    } else {
      positional_.push_back(w);
    }
  }
}

std::optional<std::string> Args::get(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::get_or(std::string_view name, std::string fallback) const {
  auto v = get(name);
  return v ? *v : std::move(fallback);
}

std::optional<double> Args::number(std::string_view name) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || end != v->c_str() + v->size())
    throw UsageError("option --" + std::string(name) + " wants a number, got '" + *v + "'");
  return d;
}

std::optional<long long> Args::integer(std::string_view name) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  long long x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc{} || p != v->data() + v->size())
    throw UsageError("option --" + std::string(name) + " wants a whole number, got '" + *v + "'");
  return x;
}

bool Args::has(std::string_view name) const {
  return values_.count(std::string(name)) > 0 ||
         std::find(switches_given_.begin(), switches_given_.end(), name) != switches_given_.end();
}

void Args::allow_only(std::initializer_list<std::string_view> known) const {
  auto ok = [&](std::string_view n) { return std::find(known.begin(), known.end(), n) != known.end(); };
  for (const auto& [k, v] : values_)
    if (!ok(k)) throw UsageError("unknown option --" + k);
  for (const auto& k : switches_given_)
    if (!ok(k)) throw UsageError("unknown option --" + k);
}

}  // namespace mien::cli
