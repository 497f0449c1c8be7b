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

namespace {

// `word` as a POSIX shell reads it back: as it is if every character is one a shell leaves alone,
// else in single quotes (a quote in it as '\''; a line break stays inside the quotes), so that
// the command recorded can be pasted into a shell.
std::string ShellWord(const std::string& word) {
  constexpr const char* kPlain =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_@%+=:,./-";
  if (!word.empty() && word.find_first_not_of(kPlain) == std::string::npos) return word;
  std::string quoted(1, '\'');
  for (const char c : word) {
    if (c == '\'') {
      quoted.append("'\\''");
    } else {
      quoted.push_back(c);
    }
  }
  quoted.push_back('\'');
  return quoted;
}

}  // namespace

Provenance MakeProvenance(int argc, const char* const* argv) {
  std::string command;
  for (int i = 0; i < argc; ++i) {
    const std::string word = i == 0 ? std::filesystem::path(argv[0]).filename().string() : argv[i];
    if (i > 0) command.push_back(' ');
    command.append(ShellWord(word));
  }
  return MakeProvenance(std::move(command));
}

}  // namespace nsprc
