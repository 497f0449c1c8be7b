#pragma once

// Internal to the io layer: reading a JSON document that a user gave, safely.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace nsprc {

// The whole of a file the user named (`where` names it in messages); throws InputError if it is a
// folder or cannot be read.
std::string ReadInputFile(const std::filesystem::path& path, const std::string& where);

// Parses `text` from the file `where` names; throws InputError naming it if the text is not JSON
// or is nested deeper than any nsprc file needs (which would exhaust the stack of whatever walks
// it recursively).
nlohmann::json ParseJsonText(const std::string& text, const std::string& where);

// Throws InputError naming `where` if `name` (a key, or a value that names something: a model, a
// choice's value) is longer than any name nsprc knows, quoting only an excerpt: the messages of
// the layers it is passed on to quote a name whole.
void CheckNameLength(const std::string& name, const std::string& where);

// `document` as the text of a file nsprc writes, indented by `indent`. Text that is not UTF-8 (a
// path's bytes: Linux allows any) is written with U+FFFD in place of each bad byte, as JSON
// must be UTF-8; nlohmann's dump throws on it, after the run's work was done.
std::string JsonFileText(const nlohmann::ordered_json& document, int indent = 2);

// At most a short excerpt of a value, for an error message (never the whole input).
std::string JsonExcerpt(const nlohmann::json& value);

}  // namespace nsprc
