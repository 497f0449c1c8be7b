#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/accuracy.h"

namespace nsprc::cli {

// The model and how to configure it: MODEL, --params FILE, --set name=value (repeatable; applied
// after the file, in order).
struct ModelArguments {
  std::string model;
  std::string params_file;
  std::vector<std::string> sets;

  void AddTo(CLI::App& command);
  std::unique_ptr<HybridModel> Build() const;  // throws InputError
};

// --rtol, --atol with the library defaults.
struct AccuracyArguments {
  Accuracy accuracy;
  void AddTo(CLI::App& command);
};

std::string DefaultOutputDir(const std::string& model);

}  // namespace nsprc::cli
