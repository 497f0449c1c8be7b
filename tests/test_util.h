#pragma once

// Shared helpers for the test suite.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <ostream>

#include <gtest/gtest.h>

#include <string>

#include "nsprc/model/errors.h"
#include "nsprc/sim/simulate.h"

namespace nsprc::testing {

// Step for a central finite difference of a smooth function at x: the error is
// O(h^2 f''') + O(eps f / h), balanced at h ~ cbrt(eps) |x|.
inline double CentralStep(double x) {
  return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x));
}

// Runs `action`, expects an InputError and returns its message ("" and a failure otherwise).
template <class Action>
std::string InputErrorMessage(Action action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return "";
}

// The whole file at `path` ("" if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A path in the test's temporary folder, "PREFIX_NAME_PID", with nothing left there from an
// earlier run.
inline std::filesystem::path FreshTempPath(const std::string& prefix, const std::string& name) {
  const auto path = std::filesystem::path(::testing::TempDir()) /
                    (prefix + "_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(path);
  return path;
}

}  // namespace nsprc::testing

namespace nsprc {
// Readable gtest output for statuses.
inline void PrintTo(SimulationStatus status, std::ostream* os) { *os << ToString(status); }
}  // namespace nsprc
