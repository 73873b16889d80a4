// What topological processes changed in a froth, for the caches kept beside it (the rate
// evaluator's layout, the contact screen, the local-check index) to catch up locally.
#pragma once

#include <cstdint>
#include <vector>

namespace froth {

// What the processes since the last clear() changed, for the contact screen to catch up
// locally: the vertices they moved or made (final ids), and the compaction moves in the order
// done (element `from`, the last one, moved into slot `to`, then the last slot dropped).
struct TopoChanges {
  std::vector<int32_t> vertices;
  struct Move {
    char kind;  // 'v' vertex, 'e' film, 'b' bubble
    int32_t from, to;
  };
  std::vector<Move> moves;
  void clear() {
    vertices.clear();
    moves.clear();
  }
};

}  // namespace froth
