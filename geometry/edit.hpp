// Edits of a froth's network that keep every per-element array in step, each write through
// the undo log (undo.hpp) so that a failed topological process is taken back to the very
// bytes it started from, and a record of what they changed for the caches kept beside the
// froth (the rate evaluator's layout, the contact screen's budgets, the local-check index).
//
// Compaction (after a T2) removes an element no live element refers to by moving the last one
// of its kind into its slot. Whoever keeps per-element data beside the froth registers as a
// CompactionListener and is told of every move of a committed process, in order, with the
// element's kind, so that its arrays permute as the froth's did. A try that is rolled back
// tells no one: its moves never happened.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/assert.hpp"
#include "geometry/froth.hpp"
#include "geometry/undo.hpp"

namespace froth {

enum class Element : uint8_t { Vertex, Film, Bubble };

// "vertex", "film", "bubble".
const char* element_name(Element kind);

class CompactionListener {
 public:
  virtual ~CompactionListener() = default;
  // Element `from` of this kind (the last one) moved into slot `to`; the last slot is gone.
  // f is the froth after the whole process.
  virtual void compacted(const Froth& f, Element kind, int32_t from, int32_t to) = 0;
};

// What edits since the last clear() changed: the vertices they moved or made (final ids),
// and the compaction moves in the order done.
struct EditLog {
  struct Move {
    Element kind;
    int32_t from, to;
  };
  std::vector<int32_t> vertices;
  std::vector<Move> moves;
  struct Mark {
    size_t vertices = 0, moves = 0;
  };
  Mark mark() const { return {vertices.size(), moves.size()}; }
  // Back to an earlier mark (a try that was rolled back).
  void truncate(Mark m) {
    FROTH_ASSERT(m.vertices <= vertices.size() && m.moves <= moves.size(), "truncate: a mark past the log");
    vertices.resize(m.vertices);
    moves.resize(m.moves);
  }
  void clear() { truncate({}); }
};

// The slot j (0..2) of half-edge h at its origin, or -1 if the vertex does not list it.
int slot_of(const Froth& f, int32_t h);
// The other two spokes at the origin of h, counter-clockwise starting after h.
void others_ccw(const Froth& f, int32_t h, int32_t& first, int32_t& second);

// The edits of one froth's network, through one undo log, recorded in one edit log, told to
// the registered listeners when a process commits. Not copyable: listeners register with one.
class FrothEditor {
 public:
  FrothEditor() = default;
  FrothEditor(const FrothEditor&) = delete;
  FrothEditor& operator=(const FrothEditor&) = delete;

  UndoLog& undo() { return undo_; }
  EditLog& log() { return log_; }
  const EditLog& log() const { return log_; }

  // Listeners are told in the order they registered; each registers once.
  void listen(CompactionListener* l);
  void unlisten(CompactionListener* l);

  // Makes v a three-fold vertex with spokes s0, s1, s2 counter-clockwise: their origins, the
  // clockwise slots and the next pointers of the incoming half-edges
  // (next(twin(s_j)) = the clockwise next).
  void set_vertex(Froth& f, int32_t v, int32_t s0, int32_t s1, int32_t s2);

  // Compaction: removes an element no live element refers to, moving the last one into its
  // slot and updating every reference to it; the move is logged (and the logged vertices
  // renumbered). Each returns the id the moved element had.
  int32_t remove_vertex(Froth& f, int32_t v);
  int32_t remove_film(Froth& f, int32_t e);
  int32_t remove_bubble(Froth& f, int32_t b);

  // A process has succeeded: the listeners are told of its moves (those logged since `from`),
  // in order, and the undo log is forgotten.
  void commit(const Froth& f, EditLog::Mark from);

 private:
  // The id of the last of `count` elements, which moves into `id`'s slot (id must be one).
  static int32_t last_id(int32_t id, int32_t count);
  // Logs that element `from` of `kind` moved to `to`; returns `from`.
  int32_t logged_move(Element kind, int32_t from, int32_t to);

  UndoLog undo_;
  EditLog log_;
  std::vector<CompactionListener*> listeners_;
};

}  // namespace froth
