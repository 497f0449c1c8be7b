#include "nsprc/io/provenance.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <utility>

#include "nsprc/version.h"

namespace nsprc {

Provenance MakeProvenance(std::string command) {
  Provenance p;
  p.version = kVersion;
  p.command = std::move(command);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = buffer;
  return p;
}

Provenance MakeProvenance(int argc, const char* const* argv) {
  std::string command;
  for (int i = 0; i < argc; ++i) {
    std::string word = i == 0 ? std::filesystem::path(argv[0]).filename().string() : argv[i];
    if (word.find_first_of(" \t\"'") != std::string::npos) word = "'" + word + "'";
    command += (i ? " " : "") + word;
  }
  return MakeProvenance(std::move(command));
}

}  // namespace nsprc
