#include "nsprc/prc/connected_groups.h"

#include <algorithm>

namespace nsprc {

std::vector<std::vector<int>> ConnectedGroups(int n,
                                              const std::vector<std::pair<int, int>>& links) {
  std::vector<int> group(n);
  for (int i = 0; i < n; ++i) group[i] = i;
  // Relabel until every link's two nodes share the smaller label (networks are small).
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [a, b] : links) {
      if (a < 0 || b < 0 || group[a] == group[b]) continue;
      const int from = std::max(group[a], group[b]);
      const int to = std::min(group[a], group[b]);
      for (int& g : group) g = g == from ? to : g;
      changed = true;
    }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> index(n, -1);
  for (int i = 0; i < n; ++i) {
    if (index[group[i]] < 0) {
      index[group[i]] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[index[group[i]]].push_back(i);
  }
  return groups;
}

}  // namespace nsprc
