#pragma once

#include <string>

namespace nsprc {

// Where a result came from: recorded in every summary.json.
struct Provenance {
  std::string tool = "nsprc";
  std::string version;
  std::string command;  // the command line as typed (program name without its directory)
  std::string created_utc;
};

Provenance MakeProvenance(int argc, const char* const* argv);

}  // namespace nsprc
