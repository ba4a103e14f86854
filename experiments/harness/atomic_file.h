// Atomic file output: content goes to "<path>.tmp.<pid>" which is fsync'ed and renamed over
// `path`, so a reader (or a resumed run) sees either the old file or the complete new one, never
// a partial write. Parent folders are created. Throws std::runtime_error naming the path on failure.
#pragma once

#include <string>

namespace ttlab::experiments {

void writeFileAtomically(const std::string& path, const std::string& content);

// Whole file as a string; throws std::runtime_error naming the path if it cannot be read.
std::string readFile(const std::string& path);

}  // namespace ttlab::experiments
