#pragma once

// Two output folders of the same inputs compared file by file, for the CLI tests of runs that
// must write what another run wrote (rerun, merged shards).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"

namespace nsprc::cli_test {

// The summary without what differs between two runs of the same inputs: where and when it ran
// (provenance) and how long it took.
inline nlohmann::json Reproducible(const nlohmann::json& value) {
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, item] : value.items()) {
      if (key == "provenance" || key == "timing" || key.find("seconds") != std::string::npos) {
        continue;
      }
      out[key] = Reproducible(item);
    }
    return out;
  }
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& item : value) out.push_back(Reproducible(item));
    return out;
  }
  return value;
}

// A table without its "seconds" column (a shard's shard.csv times each point), if it has one.
inline std::string WithoutSeconds(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  std::ptrdiff_t column = -1;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (column < 0) {
      const auto at = std::find(cells.begin(), cells.end(), "seconds");
      if (at == cells.end()) return csv;
      column = at - cells.begin();
    }
    if (column < static_cast<std::ptrdiff_t>(cells.size())) cells.erase(cells.begin() + column);
    for (size_t k = 0; k < cells.size(); ++k) {
      if (k > 0) out += ',';
      out += cells[k];
    }
    out += '\n';
  }
  return out;
}

// Every file of `first` is in `second` with the same bytes; summary.json the same but for what
// Reproducible leaves out, tables but for a "seconds" column; images are gnuplot's own bytes,
// not compared. Returns how many files were compared.
inline int ExpectSameFiles(const std::filesystem::path& first, const std::filesystem::path& second) {
  int compared = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(first)) {
    if (!entry.is_regular_file()) continue;
    const auto relative = std::filesystem::relative(entry.path(), first);
    const auto twin = second / relative;
    EXPECT_TRUE(std::filesystem::exists(twin)) << relative;
    if (!std::filesystem::exists(twin) || relative.extension() == ".png") continue;
    if (relative == "summary.json") {
      EXPECT_EQ(Reproducible(nlohmann::json::parse(ReadFile(entry.path()))),
                Reproducible(nlohmann::json::parse(ReadFile(twin))));
    } else if (relative.extension() == ".csv") {
      EXPECT_EQ(WithoutSeconds(ReadFile(entry.path())), WithoutSeconds(ReadFile(twin))) << relative;
    } else {
      EXPECT_EQ(ReadFile(entry.path()), ReadFile(twin)) << relative;
    }
    ++compared;
  }
  return compared;
}

}  // namespace nsprc::cli_test
