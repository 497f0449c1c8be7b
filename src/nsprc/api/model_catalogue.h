#pragma once

// The model catalogue: every way into a model instance, so that a front end never builds one by
// hand. Today the built-in models by name; model files come in through the same call.

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

struct CatalogueEntry {
  std::string name;  // as typed on the command line
  std::string title;
};

// The built-in models, in the order `nsprc models` lists them.
std::vector<CatalogueEntry> CatalogueModels();

// A built-in model by name, or a model file by path (docs/model-files.md: a path ends in .toml or
// contains a '/'). Throws InputError naming the unknown model (listing the known ones) or the
// file's problem at file:line:column.
std::unique_ptr<HybridModel> MakeModel(std::string_view name_or_path);

// A model and what to set on it, applied in order: a JSON parameter file, then NAME=VALUE
// settings (a parameter's number or a choice's value), as --params and --set give them.
struct ModelRequest {
  std::string model;
  std::string parameter_file;  // empty: none
  std::vector<std::pair<std::string, std::string>> settings;
};

// Throws InputError naming the problem (unknown model, parameter or choice, bad value or file).
std::unique_ptr<HybridModel> LoadModel(const ModelRequest& request);

// "gfb=0.2" as a setting; throws InputError naming `option` if there is no '=' or no name.
std::pair<std::string, std::string> ParseSetting(const std::string& text, const std::string& option);

}  // namespace nsprc
