// mien/evolver/csv.hpp — comma-separated values (RFC 4180): reading them as jsPsych's
// `jsPsych.data.get().csv()` writes them (the participant page's answers back,
// evaluation_jspsych.hpp, import_jspsych_csv), and the one way every CSV mien writes
// puts a field in (csv_field), safe to open in a spreadsheet.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mien::evolver {

struct CsvRecord {
  std::size_t line = 0;  // the line it starts on, from 1
  std::vector<std::string> fields;
};

// What a CSV mien reads may hold (issue 27 item 9: a 10^6-row file took 1.18 GB): a
// study's answers are about 50 rows per participant, so 100,000 rows is 2,000
// participants in one file, and 16 MiB more than that many rows of jsPsych's text.
inline constexpr std::size_t kMaxCsvBytes = std::size_t(16) << 20;
inline constexpr std::size_t kMaxCsvRecords = 100000;

// The records of `text`: fields separated by commas, records by CRLF or LF; a field in
// double quotes may hold commas, line breaks and "" for a quote. Empty lines are skipped.
// Throws std::invalid_argument "line N: ..." for a quoted field that is not closed, text
// after a closing quote or a quote inside an unquoted field, and for text longer than
// kMaxCsvBytes or with more than kMaxCsvRecords records (before reading them all).
std::vector<CsvRecord> parse_csv(std::string_view text);

// One field of a CSV mien writes. Text that a spreadsheet would run as a formula (a
// first character of = + - @, a tab or a carriage return: OWASP "CSV Injection", e.g. a
// participant id "=HYPERLINK(...)" or "=cmd|...") gets a single quote in front, so
// Excel, LibreOffice and Sheets show it as text; then a field holding a comma, a quote
// or a line break is quoted with "" for a quote (RFC 4180). Every user-supplied field of
// every CSV writer goes through it (answers_csv: participant ids, variant ids).
std::string csv_field(std::string_view text);

}  // namespace mien::evolver
