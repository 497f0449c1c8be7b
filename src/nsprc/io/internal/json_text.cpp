#include "nsprc/io/internal/json_text.h"

#include <fstream>
#include <iterator>
#include <set>
#include <vector>

#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kExcerptLength = 40;
constexpr size_t kMaxNameLength = 100;

// The deepest nesting of arrays and objects, strings skipped; stops counting past the limit.
bool NestedTooDeep(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

// A parser's message with at most an excerpt of the input it quotes: nlohmann's "last read: '...'"
// holds the whole token read so far, which can be the rest of the file.
std::string ShortParseMessage(const std::string& message) {
  static const std::string kLastRead = "last read: '";
  const size_t at = message.find(kLastRead);
  if (at == std::string::npos) return message.substr(0, 4 * kExcerptLength);
  std::string token = message.substr(at + kLastRead.size());
  if (!token.empty() && token.back() == '\'') token.pop_back();
  const bool cut = token.size() > kExcerptLength;
  if (cut) token.resize(kExcerptLength);
  return message.substr(0, at + kLastRead.size()) + token + (cut ? "...'" : "'");
}

}  // namespace

std::string ReadInputFile(const std::filesystem::path& path, const std::string& where) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(where + " is a folder, not a file");
  // A pipe without a writer would block the read for ever, a device such as /dev/zero fill the
  // memory.
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw InputError(where + " is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + " cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(where + " cannot be read");
  return text;
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& where) {
  if (NestedTooDeep(text)) {
    throw InputError(where + " is nested more than " + std::to_string(kMaxDepth) +
                     " levels deep");
  }
  // A key given twice in one object would silently take its last value ({"I": 1.6, "I": 1.7}).
  std::vector<std::set<std::string>> keys;  // of each object being read
  const auto refuse_repeated_keys = [&](int, nlohmann::json::parse_event_t event,
                                        nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      keys.emplace_back();
    } else if (event == Event::object_end) {
      keys.pop_back();
    } else if (event == Event::key && !keys.back().insert(parsed.get<std::string>()).second) {
      throw InputError(where + ": the key " + JsonExcerpt(parsed) + " is given twice in one object");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, refuse_repeated_keys);
  } catch (const nlohmann::json::exception& e) {  // syntax errors, numbers beyond a double
    throw InputError(where + " is not valid JSON: " + ShortParseMessage(e.what()));
  }
}

void CheckNameLength(const std::string& name, const std::string& where) {
  if (name.size() <= kMaxNameLength) return;
  throw InputError(where + ": " + JsonExcerpt(name) + " is too long for a name (" +
                   std::to_string(name.size()) + " characters, at most " +
                   std::to_string(kMaxNameLength) + ")");
}

std::string JsonFileText(const nlohmann::ordered_json& document, int indent) {
  return document.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string JsonExcerpt(const nlohmann::json& value) {
  std::string text = value.dump();  // shallow: the depth was checked on parsing
  if (text.size() > kExcerptLength) text = text.substr(0, kExcerptLength) + "...";
  return text;
}

}  // namespace nsprc
