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

  // `default_model` makes MODEL optional.
  void AddTo(CLI::App& command, const char* default_model = nullptr);
  ModelRequest Request() const;  // throws InputError for a malformed --set
};

// --out DIR, else nsprc-out/MODEL.
std::string OutputDir(const std::string& out, const std::string& model_name);

}  // namespace nsprc::cli
