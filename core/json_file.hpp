#pragma once
/// \file Reading a JSON file with errors that name it: the one "parse JSON or fail" of gangue.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace core {

/// Parses the JSON file `file`; `what` names its role for the message ("the shape library").
/// \throws std::runtime_error "FILE: cannot open WHAT" when it cannot be read;
/// std::invalid_argument "FILE: not valid JSON: ..." when it does not parse.
nlohmann::json read_json_file(const std::filesystem::path& file, std::string_view what);

/// Parses JSON text; `where` (a file name) starts the message.
/// \throws std::invalid_argument "WHERE: not valid JSON: ...".
nlohmann::json parse_json(const std::string& text, std::string_view where);

}  // namespace core
