#include "geometry/edit.hpp"

#include <algorithm>

namespace froth {
namespace {

int32_t twin(int32_t h) { return h ^ 1; }

}  // namespace

const char* element_name(Element kind) {
  static constexpr const char* kNames[] = {"vertex", "film", "bubble"};  // in Element's order
  return kNames[static_cast<int>(kind)];
}

int slot_of(const Froth& f, int32_t h) {
  const int32_t v = f.he_origin[h];
  for (int j = 0; j < 3; ++j)
    if (f.vertex_he[3 * v + j] == h) return j;
  return -1;
}

void others_ccw(const Froth& f, int32_t h, int32_t& first, int32_t& second) {
  const int32_t v = f.he_origin[h];
  const int j = slot_of(f, h);
  // Slots run clockwise: counter-clockwise after slot j comes slot j+2, then j+1.
  first = f.vertex_he[3 * v + (j + 2) % 3];
  second = f.vertex_he[3 * v + (j + 1) % 3];
}

void FrothEditor::listen(CompactionListener* l) {
  if (std::find(listeners_.begin(), listeners_.end(), l) == listeners_.end()) listeners_.push_back(l);
}

void FrothEditor::unlisten(CompactionListener* l) {
  listeners_.erase(std::remove(listeners_.begin(), listeners_.end(), l), listeners_.end());
}

void FrothEditor::set_vertex(Froth& f, int32_t v, int32_t s0, int32_t s1, int32_t s2) {
  FROTH_ASSERT(v >= 0 && v < f.num_vertices(), "set_vertex: vertex id out of range");
  FROTH_ASSERT(s0 >= 0 && s1 >= 0 && s2 >= 0 && s0 < f.num_halfedges() && s1 < f.num_halfedges() &&
                   s2 < f.num_halfedges(),
               "set_vertex: half-edge id out of range");
  FROTH_ASSERT(s0 != s1 && s1 != s2 && s0 != s2, "set_vertex: a vertex needs three different spokes");
  const int32_t s[3] = {s0, s1, s2};
  for (int j = 0; j < 3; ++j) undo_.set(f.he_origin, s[j], v);
  undo_.set(f.vertex_he, 3 * v + 0, s0);
  undo_.set(f.vertex_he, 3 * v + 1, s2);
  undo_.set(f.vertex_he, 3 * v + 2, s1);
  for (int j = 0; j < 3; ++j) undo_.set(f.he_next, twin(s[j]), s[(j + 2) % 3]);
}

int32_t FrothEditor::last_id(int32_t id, int32_t count) {
  FROTH_ASSERT(id >= 0 && id < count, "remove: element id out of range");
  return count - 1;
}

int32_t FrothEditor::logged_move(Element kind, int32_t from, int32_t to) {
  log_.moves.push_back({kind, from, to});
  return from;
}

int32_t FrothEditor::remove_vertex(Froth& f, int32_t v) {
  const int32_t last = last_id(v, f.num_vertices());
  if (v != last) {
    undo_.copy_each(v, last, f.x, f.y);
    for (int j = 0; j < 3; ++j) {
      const int32_t h = f.vertex_he[3 * last + j];
      undo_.set(f.vertex_he, 3 * v + j, h);
      undo_.set(f.he_origin, h, v);
    }
  }
  undo_.pop_each(f.x, f.y);
  undo_.shrink(f.vertex_he, 3 * static_cast<size_t>(last));
  for (int32_t& w : log_.vertices)
    if (w == last) w = v;
  return logged_move(Element::Vertex, last, v);
}

int32_t FrothEditor::remove_film(Froth& f, int32_t e) {
  const int32_t last = last_id(e, f.num_films());
  if (e != last) {
    for (int side = 0; side < 2; ++side) {
      const int32_t from = 2 * last + side, to = 2 * e + side;
      // Who points at `from`: its predecessor around its bubble (the twin of the spoke
      // counter-clockwise after it at its origin), its vertex slot, its bubble's start.
      const int32_t v = f.he_origin[from];
      const int j = slot_of(f, from);
      const int32_t prev = twin(f.vertex_he[3 * v + (j + 2) % 3]);
      undo_.set(f.he_next, prev, to);
      undo_.set(f.vertex_he, 3 * v + j, to);
      if (f.bubble_he[f.he_bubble[from]] == from) undo_.set(f.bubble_he, f.he_bubble[from], to);
      undo_.set(f.he_origin, to, f.he_origin[from]);
      undo_.set(f.he_bubble, to, f.he_bubble[from]);
      undo_.set(f.he_next, to, f.he_next[from]);
    }
    // A half-edge that followed its own twin (only at a vertex of degree one) cannot occur.
    undo_.copy_each(e, last, f.kappa, f.film_fresh_until);
  }
  undo_.pop_each(f.kappa, f.film_fresh_until);
  undo_.shrink(f.he_origin, 2 * static_cast<size_t>(last));
  undo_.shrink(f.he_next, 2 * static_cast<size_t>(last));
  undo_.shrink(f.he_bubble, 2 * static_cast<size_t>(last));
  return logged_move(Element::Film, last, e);
}

int32_t FrothEditor::remove_bubble(Froth& f, int32_t b) {
  const int32_t last = last_id(b, f.num_bubbles());
  if (b != last) {
    int32_t h = f.bubble_he[last];
    do {
      undo_.set(f.he_bubble, h, b);
      h = f.he_next[h];
    } while (h != f.bubble_he[last]);
    undo_.copy_each(b, last, f.gas, f.bubble_he, f.bubble_id, f.bubble_sides_at_ell, f.bubble_row_area);
  }
  undo_.pop_each(f.gas, f.bubble_he, f.bubble_id, f.bubble_sides_at_ell, f.bubble_row_area);
  return logged_move(Element::Bubble, last, b);
}

void FrothEditor::commit(const Froth& f, EditLog::Mark from) {
  FROTH_ASSERT(from.moves <= log_.moves.size() && from.vertices <= log_.vertices.size(),
               "commit: a mark past the edit log");
  FROTH_ASSERT(sizes_in_step(f), "commit: a process left the froth's arrays out of step");
  undo_.clear();
  for (size_t i = from.moves; i < log_.moves.size(); ++i) {
    const EditLog::Move& m = log_.moves[i];
    for (CompactionListener* l : listeners_) l->compacted(f, m.kind, m.from, m.to);
  }
}

}  // namespace froth
