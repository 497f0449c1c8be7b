#pragma once

// XPPAUT .ode files converted to nsprc model files: text in, text out (docs/model-files.md,
// "XPPAUT subset", lists what is converted and what is refused).

#include <string>
#include <string_view>
#include <vector>

namespace nsprc {

struct OdeImport {
  std::string toml;  // the model file
  std::vector<std::string>
      notes;  // what the conversion chose, defaulted or left out, one line each
  // Per line of `toml`, "FILE:LINE:COLUMN" of the .ode statement (or expression) it came from;
  // "" for a line of none (comments, headers, the phase).
  std::vector<std::string> origins;
};

// Converts the text of an .ode file. `file_name` names it in messages and in the model's title;
// `model_name` (letters, digits, '-' and '_') is the model's name. Throws InputError
// "FILE:LINE:COLUMN: problem" for anything outside the supported subset.
OdeImport ImportOde(std::string_view text, const std::string& file_name,
                    const std::string& model_name);

// A message of loading `import.toml` under the name `converted`, "CONVERTED:LINE:COLUMN:
// problem", placed at the .ode statement that line came from: "FILE:LINE:COLUMN: problem" (the
// message as it is if its line came from none).
std::string AtOdeStatement(const OdeImport& import, const std::string& converted,
                           const std::string& message);

// The same for a file on disk, named `model_name` (empty: the file's name without .ode, with '_'
// for each character a model name cannot have). A missing or unreadable file is an InputError.
OdeImport ImportOdeFile(const std::string& path, const std::string& model_name = "");

}  // namespace nsprc
