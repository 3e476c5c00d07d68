// cli/args.hpp — the small command-line parser every mien-evolver subcommand uses:
// "--flag value" and "--flag=value" options, bare "--switch"es and positionals, with
// a one-line UsageError for anything unknown or malformed.
#pragma once

#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mien::cli {

// Thrown for bad command lines; main() prints "mien-evolver: <what>" and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown for bad input files or failed work; main() prints it and exits 1.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The words with each "-o" spelled "--out", for commands whose output file is --out.
std::vector<std::string> with_short_out(std::vector<std::string> words);

class Args {
 public:
  // `words` are the arguments after the subcommand name. `switches` lists the flags
  // that take no value; every other "--x" consumes the next word (or "=value").
  Args(std::vector<std::string> words, std::initializer_list<std::string_view> switches = {});

  // Value of "--name"; nullopt when absent.
  std::optional<std::string> get(std::string_view name) const;
  std::string get_or(std::string_view name, std::string fallback) const;
  // Parsed numbers; a malformed one is a UsageError naming the flag.
  std::optional<double> number(std::string_view name) const;
  std::optional<long long> integer(std::string_view name) const;
  bool has(std::string_view name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // UsageError naming the first option not in `known` (switches count as known).
  void allow_only(std::initializer_list<std::string_view> known) const;

 private:
  std::map<std::string, std::string, std::less<>> values_;
  std::vector<std::string> switches_given_;
  std::vector<std::string> positional_;
};

}  // namespace mien::cli
