// rater_options.cpp — the simulated raters' key=value option parser (see rater_options.hpp).
#include "mien/evolver/rater_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "mien/text.hpp"

namespace mien::evolver {

namespace {

bool unbounded_low(double v) { return v == std::numeric_limits<double>::lowest(); }
bool unbounded_high(double v) { return v == std::numeric_limits<double>::max(); }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// "in 1..10", ">= 1", "in [0, 1]", "> 0", "" (any).
std::string bounds_text(const RaterOption& o, bool whole) {
  const bool lo = !unbounded_low(o.min), hi = !unbounded_high(o.max);
  const std::string a = number_text(o.min), b = number_text(o.max);
  if (lo && hi && !o.min_exclusive) return whole ? " in " + a + ".." + b : " in [" + a + ", " + b + "]";
  if (lo && hi) return " in (" + a + ", " + b + "]";
  if (lo) return (o.min_exclusive ? " > " : " >= ") + a;
  if (hi) return " <= " + b;
  return {};
}

// std::errc() when all of `v` is a whole number that fits T, result_out_of_range when it
// is one that does not, invalid_argument otherwise.
template <class T>
std::errc whole_number(std::string_view v, T& out) {
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (end != v.data() + v.size()) return std::errc::invalid_argument;
  return ec;
}

}  // namespace

std::string describe_range(const RaterOption& o) {
  std::string s;
  if (std::holds_alternative<std::uint64_t*>(o.field))
    s = unbounded_high(o.max) ? "a whole number >= 0" : "a whole number in 0.." + number_text(o.max);
  else if (std::holds_alternative<int*>(o.field))
    s = unbounded_low(o.min) && unbounded_high(o.max) ? "a whole number" : "a whole number" + bounds_text(o, true);
  else if (std::holds_alternative<double*>(o.field))
    s = unbounded_low(o.min) && unbounded_high(o.max) ? "any number" : "a number" + bounds_text(o, false);
  else
    s = "0 or 1";
  if (!o.note.empty()) s += " (" + std::string(o.note) + ")";
  return s;
}

void parse_rater_options(std::string_view spec, std::string_view kind, std::span<const RaterOption> options) {
  const std::string k(kind);
  spec = trim(spec);
  if (spec == kind) return;
  if (spec.size() <= kind.size() || spec.substr(0, kind.size()) != kind || spec[kind.size()] != ':')
    throw std::invalid_argument("a " + k + " rater is '" + k + "' or '" + k + ":key=value,...'");
  std::string_view rest = spec.substr(kind.size() + 1);
  std::set<std::string_view> seen;
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    const auto eq = item.find('=');
    if (item.empty())
      throw std::invalid_argument(k + " options '" + std::string(spec) + "' hold an empty one (each is key=value)");
    if (eq == std::string_view::npos)
      throw std::invalid_argument(k + " option '" + std::string(item) + "' wants key=value");
    const std::string_view key = trim(item.substr(0, eq)), value = trim(item.substr(eq + 1));
    const RaterOption* o = nullptr;
    for (const RaterOption& c : options)
      if (c.name == key) o = &c;
    if (!o) {
      std::string names;
      for (const RaterOption& c : options) names += (names.empty() ? "" : ", ") + std::string(c.name);
      throw std::invalid_argument("unknown " + k + " option '" + std::string(key) + "' (" + names + ")");
    }
    if (!seen.insert(o->name).second)
      throw std::invalid_argument(k + " option " + std::string(key) + " is given twice");
    const auto fail = [&](const char* why) {
      throw std::invalid_argument(k + " option " + std::string(key) + "=" + std::string(value) + " " + why + ": " +
                                  describe_range(*o));
    };
    const auto in_range = [&](double x) {
      return (o->min_exclusive ? x > o->min : x >= o->min) && x <= o->max;
    };
    if (auto* seed = std::get_if<std::uint64_t*>(&o->field)) {
      std::uint64_t x = 0;
      if (!value.empty() && value[0] == '-') fail("is negative");
      const std::errc ec = whole_number(value, x);
      if (ec == std::errc::result_out_of_range) fail("is out of range");
      if (ec != std::errc()) fail("is not a whole number");
      if (!unbounded_high(o->max) && static_cast<double>(x) > o->max) fail("is out of range");
      **seed = x;
    } else if (auto* whole = std::get_if<int*>(&o->field)) {
      int x = 0;
      const std::errc ec = whole_number(value, x);
      if (ec == std::errc::result_out_of_range) fail("is out of range");
      if (ec != std::errc()) fail("is not a whole number");
      if (!in_range(x)) fail("is out of range");
      **whole = x;
    } else if (auto* number = std::get_if<double*>(&o->field)) {
      double x = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
      if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == value.data() + value.size() && !std::isfinite(x)))
        fail("is out of range");
      if (ec != std::errc() || end != value.data() + value.size()) fail("is not a number");
      if (!in_range(x)) fail("is out of range");
      **number = x;
    } else {
      if (value != "0" && value != "1") fail("is not a switch");
      *std::get<bool*>(o->field) = value == "1";
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
}

}  // namespace mien::evolver
