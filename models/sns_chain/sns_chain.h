#pragma once

// The N-joint SNS chain (models/sns_chain/README.md): N copies of the sns-hip joint, joint k's
// angle gating an excitatory synapse onto joint k+1's flexor neuron. For scaling measurements;
// N = 1 is the sns-hip model itself.

#include <optional>
#include <string>
#include <string_view>

namespace nsprc {

inline constexpr int kLargestSnsChain = 64;

// The network file of the chain of `joints` (1 to kLargestSnsChain) joints.
std::string SnsChainNetworkText(int joints);

// N for a name "sns-chain-N" with N in range, else nullopt.
std::optional<int> SnsChainJoints(std::string_view name);

}  // namespace nsprc
