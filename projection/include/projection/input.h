// Reading input files within bounds, and quoting input in one-line messages.
//
// Every file the testbed reads (site, scene, mesh, matrix files) goes through
// readInputFile: a regular file only (a directory, FIFO, device or socket is refused
// before anything is read from it), of at most a stated size, read once into memory.
// Parsers then work on the bytes, never on the path again. The bounds are listed in
// docs/conventions.md ("Bounds").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace projection {

// Largest site, scene or matrix file read (1 MiB; the shipped ones are a few KiB).
inline constexpr size_t kMaxTextFileBytes = size_t(1) << 20;
// Largest mesh file read (1 GiB: about 21 million triangles of binary STL).
inline constexpr size_t kMaxMeshFileBytes = size_t(1) << 30;

// The whole of the regular file `path`, at most maxBytes long. Throws InputError naming
// the file when it does not exist, is not a regular file (a directory, FIFO, device,
// socket), is longer than maxBytes, or cannot be read. `what` names the kind of file in
// the message ("site file").
std::string readInputFile(const std::string& path, std::string_view what, size_t maxBytes);

// `text` made safe to print on one line: control characters, DEL, C1 controls and bytes
// that are not valid UTF-8 become escapes (\n, \t, \r, \xNN); longer than maxChars, it is
// cut there and "... (N more bytes)" says how much was left out.
std::string printable(std::string_view text, size_t maxChars = 64);

// printable(text) in double quotes: how a value from the input appears in a message.
std::string quote(std::string_view text, size_t maxChars = 64);

} // namespace projection
