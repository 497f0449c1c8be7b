#include "models/sns_chain/sns_chain.h"

#include <charconv>
#include <stdexcept>

namespace nsprc {
namespace {

std::string Joint(int k) {
  std::string name(1, 'j');
  name += std::to_string(k);
  return name;
}

}  // namespace

std::string SnsChainNetworkText(int joints) {
  if (joints < 1 || joints > kLargestSnsChain) {
    throw std::logic_error("SnsChainNetworkText: joints out of range");
  }
  // Appended piece by piece: GCC 12 warns (-Wrestrict, wrongly) on "literal" + std::string.
  const std::string n = std::to_string(joints);
  std::string text = "format = \"nsprc-network 1\"\nname = \"sns-chain-";
  text += n;
  text += "\"\ntitle = \"SNS chain of ";
  text += n;
  text +=
      " hip joints, each gating an excitatory synapse onto the next one's flexor\"\n"
      "definitions = \"\"\"\n"
      "deg = pi/180\n"
      "gated_synapse(angle, u, cm) = g_chain * heav(angle - theta_chain*deg) * (dE_exc - u) / cm\n"
      "\"\"\"\n";
  for (int k = 1; k <= joints; ++k) {
    text += "[instances.";
    text += Joint(k);
    text += "]\nmodel = \"sns-hip\"\n";
  }
  text +=
      "[parameters]\n"
      "dE_exc = { value = 134.0, unit = \"mV\", doc = \"reversal potential of the pathways\" }\n"
      "g_chain = { value = 0.02, unit = \"uS\", domain = \"nonnegative\", doc = \"pathway "
      "conductance\" }\n"
      "theta_chain = { value = 20.0, unit = \"deg\", doc = \"angle above which a joint excites "
      "the next one's flexor\" }\n";
  for (int k = 1; k < joints; ++k) {
    const std::string from = Joint(k), to = Joint(k + 1);
    for (const std::string& piece :
         {std::string("[[coupling]]\nname = \""), from, std::string("_to_"), to,
          std::string("\"\ntarget = \""), to, std::string(".U1\"\nterm = \"gated_synapse("), from,
          std::string(".theta, "), to, std::string(".U1, "), to, std::string(".Cm)\"\n")}) {
      text += piece;
    }
  }
  return text;
}

std::optional<int> SnsChainJoints(std::string_view name) {
  constexpr std::string_view kPrefix = "sns-chain-";
  if (!name.starts_with(kPrefix)) return std::nullopt;
  const std::string_view digits = name.substr(kPrefix.size());
  int n = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (error != std::errc() || end != digits.data() + digits.size() || n < 1 ||
      n > kLargestSnsChain) {
    return std::nullopt;
  }
  return n;
}

}  // namespace nsprc
