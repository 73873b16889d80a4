// An undo record of in-place edits of a froth's arrays. A topological process writes through
// it; every write saves the element's old value and every pop the element removed, so a
// process that fails is taken back to the very bytes it started from, at the cost of what it
// changed rather than of the froth's size (a copy of a froth of 1e6 bubbles is ~200 MB).
// Marks nest: a process that retries (a T2 after a neighbouring triangle vanished first)
// rolls back to its own mark or to its caller's.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "geometry/froth.hpp"

namespace froth {

class UndoLog {
 public:
  size_t mark() const { return entries_.size(); }

  template <class T>
  void set(std::vector<T>& a, size_t i, std::type_identity_t<T> v) {
    entries_.push_back({&a, tag<T>(), false, i, bits(a[i])});
    a[i] = v;
  }
  template <class T>
  void pop(std::vector<T>& a) {
    FROTH_ASSERT(!a.empty(), "pop: an empty array");
    entries_.push_back({&a, tag<T>(), true, a.size() - 1, bits(a.back())});
    a.pop_back();
  }
  // Element `from` copied into slot `to` of every array given, in order.
  template <class... A>
  void copy_each(size_t to, size_t from, A&... arrays) {
    (set(arrays, to, arrays[from]), ...);
  }
  // The last element popped from every array given, in order.
  template <class... A>
  void pop_each(A&... arrays) {
    (pop(arrays), ...);
  }
  // Pops until a has n elements.
  template <class T>
  void shrink(std::vector<T>& a, size_t n) {
    while (a.size() > n) pop(a);
  }

  // Undoes every edit since `m`, newest first; the froth's topology stamp is renewed (its
  // caches are rebuilt, as after any edit).
  void rollback(Froth& f, size_t m) {
    FROTH_ASSERT(m <= entries_.size(), "rollback: a mark past the undo log");
    while (entries_.size() > m) {
      const Entry& e = entries_.back();
      switch (e.type) {
        case Type::F64: undo<double>(e); break;
        case Type::I32: undo<int32_t>(e); break;
        case Type::I64: undo<int64_t>(e); break;
      }
      entries_.pop_back();
    }
    f.topology.renew();
  }
  // Forgets the edits (they are kept).
  void clear() { entries_.clear(); }
  size_t size() const { return entries_.size(); }

 private:
  enum class Type : uint8_t { F64, I32, I64 };
  struct Entry {
    void* array;
    Type type;
    bool popped;  // the element was removed (push it back) rather than overwritten
    size_t index;
    uint64_t old;
  };
  template <class T>
  static Type tag() {
    if constexpr (sizeof(T) == 8 && std::is_floating_point_v<T>) return Type::F64;
    else if constexpr (sizeof(T) == 4) return Type::I32;
    else return Type::I64;
  }
  template <class T>
  static uint64_t bits(T v) {
    uint64_t b = 0;
    std::memcpy(&b, &v, sizeof v);
    return b;
  }
  template <class T>
  static void undo(const Entry& e) {
    auto& a = *static_cast<std::vector<T>*>(e.array);
    T v;
    std::memcpy(&v, &e.old, sizeof v);
    if (e.popped) a.push_back(v);  // pops are undone newest first: index == a.size()
    else a[e.index] = v;
  }
  std::vector<Entry> entries_;
};

}  // namespace froth
