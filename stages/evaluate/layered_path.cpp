#include "evaluate/layered_path.hpp"

#include <algorithm>
#include <utility>

namespace pipegrasp::evaluate {

double dijkstra_layered_path(std::span<const int> layer_begin,
                             const std::function<double(int, int)>& vertex_cost,
                             const std::function<double(int, int, int)>& edge_cost,
                             const std::function<bool(int, int, int)>& usable,
                             std::vector<int>& path) {
  const int layers = static_cast<int>(layer_begin.size()) - 1;
  const int total = layer_begin[static_cast<std::size_t>(layers)];
  std::vector<int> layer_of(static_cast<std::size_t>(total));
  for (int i = 0; i < layers; ++i) {
    for (int v = layer_begin[static_cast<std::size_t>(i)]; v < layer_begin[static_cast<std::size_t>(i) + 1]; ++v) {
      layer_of[static_cast<std::size_t>(v)] = i;
    }
  }
  double best = kInfinity;
  for (int start = layer_begin[0]; start < layer_begin[1]; ++start) {
    std::vector<double> dist(static_cast<std::size_t>(total), kInfinity);
    std::vector<int> parent(static_cast<std::size_t>(total), -1);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    dist[static_cast<std::size_t>(start)] = 0;
    queue.emplace(0.0, start);
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[static_cast<std::size_t>(u)]) continue;
      const int i = layer_of[static_cast<std::size_t>(u)] + 1;
      if (i >= layers) continue;
      const int prev_begin = layer_begin[static_cast<std::size_t>(i) - 1];
      const int begin = layer_begin[static_cast<std::size_t>(i)];
      for (int v = begin; v < layer_begin[static_cast<std::size_t>(i) + 1]; ++v) {
        if (!usable(i, u - prev_begin, v - begin)) continue;
        const double c = d + edge_cost(i, u - prev_begin, v - begin) + vertex_cost(i, v - begin);
        if (c < dist[static_cast<std::size_t>(v)]) {
          dist[static_cast<std::size_t>(v)] = c;
          parent[static_cast<std::size_t>(v)] = u;
          queue.emplace(c, v);
        }
      }
    }
    for (int v = layer_begin[static_cast<std::size_t>(layers) - 1]; v < total; ++v) {
      if (dist[static_cast<std::size_t>(v)] < best) {
        best = dist[static_cast<std::size_t>(v)];
        path.assign(static_cast<std::size_t>(layers), -1);
        int w = v;
        for (int i = layers; i-- > 0;) {
          path[static_cast<std::size_t>(i)] = w - layer_begin[static_cast<std::size_t>(i)];
          w = parent[static_cast<std::size_t>(w)];
        }
      }
    }
  }
  return best;
}

}  // namespace pipegrasp::evaluate
