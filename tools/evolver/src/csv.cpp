// csv.cpp — RFC 4180 records (mien/evolver/csv.hpp).
#include "mien/evolver/csv.hpp"

#include <stdexcept>
#include <utility>

namespace mien::evolver {

namespace {

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw std::invalid_argument("line " + std::to_string(line) + ": " + what);
}

}  // namespace

std::vector<CsvRecord> parse_csv(std::string_view s) {
  if (s.size() > kMaxCsvBytes)
    throw std::invalid_argument(std::to_string(s.size()) + " bytes, more than the " +
                                std::to_string(kMaxCsvBytes >> 20) + " MiB a CSV may have");
  std::vector<CsvRecord> out;
  std::size_t i = 0, line = 1;
  while (i < s.size()) {
    if (out.size() == kMaxCsvRecords)
      fail(line, "more than " + std::to_string(kMaxCsvRecords) + " rows, the most a CSV may have");
    CsvRecord r;
    r.line = line;
    for (;;) {
      std::string field;
      if (i < s.size() && s[i] == '"') {
        const std::size_t opened = line;
        ++i;
        for (;;) {
          if (i >= s.size()) fail(opened, "a quoted field is not closed");
          if (s[i] == '"') {
            if (i + 1 < s.size() && s[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (s[i] == '\n') ++line;
          field += s[i++];
        }
        if (i < s.size() && s[i] != ',' && s[i] != '\r' && s[i] != '\n') fail(line, "text after a closing quote");
      } else {
        while (i < s.size() && s[i] != ',' && s[i] != '\r' && s[i] != '\n') {
          if (s[i] == '"') fail(line, "a quote inside an unquoted field");
          field += s[i++];
        }
      }
      r.fields.push_back(std::move(field));
      if (i < s.size() && s[i] == ',') {
        ++i;
        continue;
      }
      if (i < s.size() && s[i] == '\r') ++i;
      if (i < s.size() && s[i] == '\n') ++i;
      ++line;
      break;
    }
    if (!(r.fields.size() == 1 && r.fields[0].empty())) out.push_back(std::move(r));
  }
  return out;
}

std::string csv_field(std::string_view v) {
  std::string s;
  s.reserve(v.size() + 3);
  // OWASP, CSV Injection: prefix the cell with a single quote when it starts with a
  // character a spreadsheet reads as a formula (= + - @) or one that can hide one (tab, CR).
  if (!v.empty() && (v[0] == '=' || v[0] == '+' || v[0] == '-' || v[0] == '@' || v[0] == '\t' || v[0] == '\r'))
    s += '\'';
  s.append(v);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace mien::evolver
