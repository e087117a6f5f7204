// An experiment given as JSON values, one per key of the experiment file
// ({"evolution.population": 16, "controller.instructions": {"MOVE": 1}, ...}), written as the
// experiment file's TOML text by the key table (config::ExperimentKeys), so that a client (the
// dashboard's form) never writes TOML itself. Only the JSON types are checked here; the text is
// then read by config::ParseExperiment like any other, which checks ranges and rules.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace sigel::server {

// the TOML text of `values`: only the keys given, in the file's order (top-level keys, then each
// table's, a key's own table such as [controller.instructions] after its table's other keys).
// A value by the key's type: a string; an integer as a JSON integer or a string of decimal digits
// (a 64-bit seed does not survive a JavaScript number); a number as a JSON number or a string
// holding one; true or false; an array of strings; for weights and durations an object of
// mnemonic -> integer or number. Throws ApiError 400 naming the key for an unknown key or a value
// of another type.
std::string ExperimentText(const nlohmann::json& values);

}  // namespace sigel::server
