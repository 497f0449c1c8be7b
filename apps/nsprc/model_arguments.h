#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "nsprc/api/model_catalogue.h"

namespace nsprc::cli {

// The model and how to configure it: MODEL, --params FILE, --set name=value (repeatable; applied
// after the file, in order).
struct ModelArguments {
  std::string model;
  std::string params_file;
  std::vector<std::string> sets;
  CLI::Option* params_option = nullptr;

  // `default_model` makes MODEL optional.
  void AddTo(CLI::App& command, const char* default_model = nullptr);
  ModelRequest Request() const;  // throws InputError for a malformed --set
};

// --out DIR: the output folder, nsprc-out/MODEL unless given.
struct OutArgument {
  std::string dir;
  CLI::Option* option = nullptr;

  void AddTo(CLI::App& command, const std::string& default_text);
  // Throws InputError for a given but empty --out.
  std::string DirOr(const std::string& default_dir) const;
};

}  // namespace nsprc::cli
