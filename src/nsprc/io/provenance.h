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

// The command line as typed, words with spaces or quotes quoted.
Provenance MakeProvenance(int argc, const char* const* argv);
// For a front end without a command line: `command` is recorded as given, e.g.
// "python: nsprc.iprc('sns-hip', phases=100)".
Provenance MakeProvenance(std::string command);

}  // namespace nsprc
