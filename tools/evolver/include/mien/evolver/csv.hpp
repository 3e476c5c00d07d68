// mien/evolver/csv.hpp — reading comma-separated values (RFC 4180), as jsPsych's
// `jsPsych.data.get().csv()` writes them: the participant page's answers back
// (evaluation_jspsych.hpp, import_jspsych_csv).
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

// The records of `text`: fields separated by commas, records by CRLF or LF; a field in
// double quotes may hold commas, line breaks and "" for a quote. Empty lines are skipped.
// Throws std::invalid_argument "line N: ..." for a quoted field that is not closed, text
// after a closing quote or a quote inside an unquoted field.
std::vector<CsvRecord> parse_csv(std::string_view text);

}  // namespace mien::evolver
