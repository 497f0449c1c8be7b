// Inputs that once crashed, hung or misled the model-file loader, and others of their kind: each
// must end in a model or an InputError naming the file, quickly (a few milliseconds each).

#include <gtest/gtest.h>

#include <string>

#include "nsprc/model/errors.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc {
namespace {

const std::string kFile = "m.toml";

// A model file with states x and y, parameter a, the given equations and extra TOML before them.
std::string ModelText(const std::string& equations, const std::string& before = "") {
  std::string text = "format = \"nsprc-model 1\"\nname = \"m\"\n";
  text += "state = [{ name = \"x\", init = 1 }, { name = \"y\", init = 0 }]\n\n";
  text += "[parameters]\na = 0.5\n\n";
  text += before;
  text += "[dynamics]\nequations = \"\"\"\n";
  text += equations;
  text += "\n\"\"\"\n\n[phase]\nsurface = \"x\"\n";
  return text;
}

// The InputError message of loading `text` ("" if it loads).
std::string RefusalOf(const std::string& text) {
  try {
    ModelFromText(text, kFile);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectRefused(const std::string& text, const std::string& part) {
  const std::string message = RefusalOf(text);
  EXPECT_EQ(message.rfind(kFile + ":", 0), 0u) << message;
  EXPECT_NE(message.find(part), std::string::npos) << message;
  EXPECT_LT(message.size(), 400u) << message;
}

}  // namespace

// A long cycle among definitions names only the definitions on it, and not all of them.
TEST(ModelFileRobustness, LongCycleMessageIsShort) {
  std::string equations = "x' = y\ny' = -d0 + e0\ne0 = 1\n";
  for (int i = 0; i < 300; ++i) {
    equations += 'd';  // appended: GCC 12 warns falsely on "d" + text
    equations += std::to_string(i);
    equations += " = d";
    equations += std::to_string((i + 1) % 300);
    equations += " + 1\n";
  }
  ExpectRefused(ModelText(equations), "cycle: d0 -> d1 -> d2 -> d3 -> (293 more) -> d297 -> d298 -> "
                                       "d299 -> d0");
}

TEST(ModelFileRobustness, CycleNamesOnlyItsDefinitions) {
  ExpectRefused(ModelText("x' = y\ny' = -p\np = q + 1\nq = r*2\nr = q - x"),
                "cycle: q -> r -> q");
}

}  // namespace nsprc
