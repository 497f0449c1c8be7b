#pragma once

#include <string>

namespace nsprc {

// Shortest text that reads back as the same double ("nan", "inf", "-inf" for non-finite values).
// Used for CSV cells and for values quoted in error messages (std::to_string would print 1e-20
// as 0.000000).
std::string FormatNumber(double value);

// A unit per another: "ms/mV", "ms/(rad/s)", "(rad/s)/A"; a dimensionless denominator ("1") drops
// out.
std::string PerUnit(const std::string& numerator, const std::string& denominator);

}  // namespace nsprc
