#pragma once

// What every fuzz target checks: a reader given any bytes either succeeds or throws InputError
// with a short message; anything else (another exception, a message that echoes the input at
// length) is a finding, reported and turned into a crash for libFuzzer.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "nsprc/model/errors.h"

namespace nsprc::fuzz {

// The origin the readers name in their messages.
inline const std::string kWhere = "fuzz input";
// An error message names the input and quotes at most short excerpts of it.
constexpr size_t kMaxMessageLength = 600;

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::abort();
}

// Runs `read`; returns true if it succeeded, false on an acceptable InputError: one of at most
// `max_length` characters that, if `origin` is given, starts with it (the input's name).
template <class Read>
bool ReadsOrRefuses(const char* reader, Read&& read, size_t max_length = kMaxMessageLength,
                    std::string_view origin = {}) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.size() > max_length) {
      Finding(std::string(reader) + ": InputError message of " + std::to_string(message.size()) +
              " characters: " + message.substr(0, 300) + "...");
    }
    if (!message.starts_with(origin)) {
      Finding(std::string(reader) + ": InputError message does not start with the input's name: " +
              message);
    }
    return false;
  } catch (const std::exception& e) {
    Finding(std::string(reader) + " threw an exception other than InputError: " + e.what());
  } catch (...) {
    Finding(std::string(reader) + " threw a non-standard exception");
  }
}

}  // namespace nsprc::fuzz
