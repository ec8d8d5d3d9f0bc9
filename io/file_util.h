// File access shared by every reader and writer: checked whole-file reads and atomic
// writes, so that each format reports a missing/empty file the same way and no reader or
// writer ever leaves a half-written output behind.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace bodyskel {

// Size of a regular, non-empty file. Throws InputError ("no such file", "is a
// directory", "file is empty", ...) otherwise.
uint64_t checked_file_size(const std::string& path);

// The whole file as bytes, after the checks of checked_file_size.
std::string read_file(const std::string& path);

// Lower-case extension with the dot (".obj"), or "" when the name has none.
std::string lower_extension(const std::string& path);

// Writes `path + ".tmp"` through `write`, then renames it onto `path`, so a reader never
// sees a partial file. Throws OutputError on any failure (and removes the temporary);
// exceptions from `write` propagate after the temporary is removed.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace bodyskel
