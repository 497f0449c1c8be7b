#pragma once

#include <string>

#include "nsprc/model/option_fields.h"

namespace nsprc {

// Where a result came from: recorded in every summary.json.
struct Provenance {
  std::string tool = "nsprc";
  std::string version;
  std::string command;  // the command line as typed (program name without its directory)
  std::string created_utc;
  // The options the run was given, from their field lists: summary.json's "options", which
  // `nsprc rerun` reads back.
  OptionList options;
};

Provenance MakeProvenance(int argc, const char* const* argv);

}  // namespace nsprc
