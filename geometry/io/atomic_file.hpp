// Atomic file output: write to PATH.tmp, make it durable (fsync), then rename over PATH, so
// that neither an interruption nor a full disk ever leaves a half-written file under the real
// name or replaces a good file by a bad one.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace froth {

// Calls write(tmp_path), which must throw if it could not write everything; then fsyncs
// tmp_path, renames it to path and fsyncs the directory. On any failure the temporary is
// removed, path is untouched and the error propagates (throw_write_error's types).
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Writes size bytes to the file at path (created or truncated), every write and the close
// checked; errors name `name` (throw_write_error's types).
void write_bytes(const std::string& path, const std::string& name, const char* data, size_t size);

// fsyncs the file at path: what was written to it is on disk when this returns.
void sync_file(const std::string& path);

// Writes text to path atomically, every write checked.
void write_text_atomically(const std::string& path, const std::string& text);

// The same for text too large to hold in memory (an export of 1e6 bubbles is gigabytes):
// write(out) streams it to the temporary file through a buffer whose every write is checked,
// so that a full disk is reported with its cause instead of being lost in the stream's state.
void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace froth
