// mien/bank/json.hpp — a bank as readable JSON, produced through the schema itself
// (FlatBuffers' text generator), the same output `flatc --json` gives.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace mien::bank {

// The schema text (schemas/bank.fbs), compiled into the tools.
const std::string& schema_text();

// Verifies the blob (mien::Bank::open) and renders it as JSON. Throws BankError.
std::string to_json(std::span<const std::uint8_t> blob, const std::string& what);

}  // namespace mien::bank
