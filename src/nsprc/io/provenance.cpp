#include "nsprc/io/provenance.h"

#include <chrono>
#include <ctime>
#include <filesystem>

#include "nsprc/version.h"

namespace nsprc {

Provenance MakeProvenance(int argc, const char* const* argv) {
  Provenance p;
  p.version = kVersion;
  for (int i = 0; i < argc; ++i) {
    std::string word = i == 0 ? std::filesystem::path(argv[0]).filename().string() : argv[i];
    if (word.find_first_of(" \t\"'") != std::string::npos) word = "'" + word + "'";
    p.command += (i ? " " : "") + word;
  }
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = buffer;
  return p;
}

}  // namespace nsprc
