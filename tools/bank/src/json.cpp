// json.cpp — bank -> JSON through FlatBuffers' schema parser and text generator.
#include "mien/bank/json.hpp"

#include <flatbuffers/idl.h>

#include "mien/bank.hpp"
#include "mien/bank/writer.hpp"

namespace mien::bank {

const std::string& schema_text() {
  static const std::string text =
#include "schema_text.inc"
      ;
  return text;
}

std::string to_json(std::span<const std::uint8_t> blob, const std::string& what) {
  std::vector<std::uint8_t> aligned(blob.begin(), blob.end());
  const auto opened = mien::Bank::open(aligned.data(), aligned.size());
  if (!opened) throw BankError(what + ": " + std::string(opened.error().what()));
  flatbuffers::IDLOptions opts;
  opts.strict_json = true;
  opts.indent_step = 2;
  opts.output_default_scalars_in_json = true;
  flatbuffers::Parser parser(opts);
  if (!parser.Parse(schema_text().c_str()))
    throw BankError("built-in bank schema does not parse: " + parser.error_);
  std::string json;
  if (!flatbuffers::GenerateText(parser, aligned.data(), &json))
    throw BankError(what + ": FlatBuffers could not render the bank as JSON");
  return json;
}

}  // namespace mien::bank
