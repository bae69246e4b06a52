#pragma once

#include <string>

namespace visual_collision_learning {

/// Writes `bytes` to `path` through "<path>.tmp.<pid>" in the same folder (so that rename() is atomic: the
/// same file system), flushed and fsync'ed, then renamed over `path`. A reader, or a crash, sees either the
/// old file whole or the new one whole, never half of one; the temporary is removed on failure.
/// @throws std::runtime_error naming `path` and the system's reason.
void writeFileAtomically(const std::string& path, const std::string& bytes);

/// writeFileAtomically, after making the file's folder when it is missing: a model file of a results folder not made
/// yet (the phases that would have made it skipped with models_dir) is written, rather than the model lost.
/// @throws std::runtime_error naming `path` when the folder cannot be made or the file written.
void writeModelFile(const std::string& path, const std::string& bytes);

/// The whole file as bytes. @throws std::runtime_error naming `path` when it cannot be opened or read.
std::string readWholeFile(const std::string& path);

}  // namespace visual_collision_learning
