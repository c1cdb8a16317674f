// Content digests of input files (meshes, ground truth) for cache keys: a file edited in place with
// its size and modification time kept changes its key. Hashing a large mesh costs a fraction of a
// second, so each digest is remembered within the process under the file's identity (device, inode,
// size, modification time), which a sweep asking for the same mesh at every point then reuses.
#pragma once

#include <string>

namespace isoring::engine {

// The SHA-256 of the file's contents in hex, or "" when `path` is not a readable regular file (FIFOs and
// devices are never opened: reading one could block or never end).
std::string file_content_hash(const std::string& path);

}  // namespace isoring::engine
