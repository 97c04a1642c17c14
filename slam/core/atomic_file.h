#pragma once
// Writing outputs so that a crash or an error never leaves a half-written file: content goes to
// "<path>.tmp.<pid>" in the same folder and is renamed over the target only when complete.
#include <string>

namespace tessera::core {

/// Writes `content` to `path` atomically. Throws core::InputError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

/// Creates the folder and its parents if needed. Throws core::InputError on failure.
void ensureDirectory(const std::string& path);

/// Name of the temporary file used for `path` (for writers that produce the file themselves,
/// such as image encoders): write there, then call commitTemporary().
std::string temporaryPathFor(const std::string& path);
/// Renames the temporary file over `path`; removes the temporary and throws on failure.
void commitTemporary(const std::string& tmp, const std::string& path);

}  // namespace tessera::core
