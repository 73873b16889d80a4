// Fuzz target: the scene parser. Any text must load or be refused with InputError; a scene that
// loads must round-trip: the resolved scene.ini a run keeps loads again to the same resolved
// text.
#include <cstdlib>

#include "app/scene.hpp"
#include "fuzz/fuzz_common.hpp"
#include "geometry/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using froth::fuzz::scratch;
  const std::string in = scratch() + "/scene.ini", again = scratch() + "/resolved.ini";
  froth::fuzz::put(in, data, size);
  std::string text;
  try {
    text = froth::resolved_ini(froth::load_scene(in, {}, /*check_input=*/false));
  } catch (const froth::InputError&) {
    return 0;
  }
  froth::fuzz::put(again, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  std::string back;
  try {
    back = froth::resolved_ini(froth::load_scene(again, {}, false));
  } catch (const froth::InputError&) {
    std::abort();  // a scene froth wrote itself must load
  }
  if (back != text) std::abort();
  return 0;
}
