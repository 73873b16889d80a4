// Atomic file output: write to PATH.tmp, then rename over PATH, so an interrupted program never
// leaves a half-written file under the real name.
#pragma once

#include <functional>
#include <string>

namespace froth {

// Calls write(tmp_path), then renames tmp_path to path. On an exception the temporary is
// removed and the exception propagates; path is untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Writes text to path atomically. Throws InputError if the file cannot be written.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace froth
