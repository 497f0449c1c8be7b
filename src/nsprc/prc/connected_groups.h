#pragma once

#include <utility>
#include <vector>

namespace nsprc {

// The nodes 0 .. n-1 in groups that no link joins (the connected components of the links, each
// a pair of nodes; a pair with a negative node joins nothing): each group's nodes ascending, the
// groups by their first node.
std::vector<std::vector<int>> ConnectedGroups(int n, const std::vector<std::pair<int, int>>& links);

}  // namespace nsprc
