#pragma once

// What the model-file and network-file readers share: a TOML document with its text, so that
// every error names file:line:column, and the typed getters that say what a key must be.

#include <initializer_list>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "nsprc/model/model_spec.h"
#include "nsprc/model_file/source_text.h"

namespace nsprc::model_file {

class TomlReader {
 public:
  TomlReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  // The document; a syntax error is an InputError at its place.
  toml::table Parse() const;

  std::string Where(const toml::source_position& p) const;
  [[noreturn]] void Fail(const toml::node& node, const std::string& message) const;
  [[noreturn]] void FailAtKey(const toml::key& key, const std::string& message) const;

  // A string value as a source text: where its first character sits in the file, past the
  // quotes (and the line break that may follow opening triple quotes).
  SourceText Source(const toml::node& node) const;
  // A number or a string expression, as source text ("init = 0.5" reads as the text "0.5");
  // `what` names it where a number is not finite (TOML's nan and inf).
  SourceText NumberOrExpression(const toml::node& node, const std::string& what) const;
  // An empty source text placed at a key or node, for errors about what it names.
  SourceText PlaceOf(const toml::source_position& p) const;

  void CheckKeys(const toml::table& table, std::initializer_list<const char*> known) const;
  const toml::node& RequiredNode(const toml::table& t, const char* key, const toml::node& where) const;
  std::string RequiredString(const toml::table& t, const char* key, const toml::node& where) const;
  std::string OptionalString(const toml::table& t, const char* key, std::string fallback) const;
  double OptionalNumber(const toml::table& t, const char* key, double fallback) const;
  // The `t_end` key: a positive run length within kShortestTEnd to kLongestTEnd.
  double TEnd(const toml::table& root, double fallback) const;
  const toml::table& RequiredTable(const toml::table& t, const char* key, const toml::node& where) const;
  // `node` as a table, or nullptr if absent; any other type is an error saying what it must be.
  const toml::table* OptionalTable(const toml::table& t, const char* key, const char* what) const;
  // The `format` key, which must be `expected` (checked before any other: a network file's keys
  // are not a model's).
  void CheckFormat(const toml::table& root, const char* expected) const;
  // Letters, digits and _ (and - with `dashes`), starting with a letter or _.
  void CheckName(const toml::node& node, const std::string& name, bool dashes) const;
  // A model's or network's name: CheckName with dashes, at most kLongestModelName characters.
  void CheckModelName(const toml::node& node, const std::string& name) const;
  static constexpr size_t kLongestModelName = 200;

  // [parameters]: NAME = number or { value, unit, domain, doc }, appended to spec.parameters in
  // file order; a name already a state is an error.
  // Throws at `node` (the value's) when p.value lies outside p.domain.
  void CheckInDomain(const toml::node& node, const ParameterInfo& p) const;
  void ReadParameters(const toml::node& node, ModelSpec& spec) const;

  // Table entries in file order (toml++ iterates tables by key).
  static std::vector<std::pair<const toml::key*, const toml::node*>> InFileOrder(const toml::table& t);

  const std::string& file() const { return file_; }

 private:
  size_t OffsetOf(const toml::source_position& p) const;

  std::string_view text_;
  std::string file_;
};

}  // namespace nsprc::model_file
