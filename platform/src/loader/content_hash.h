// Content hashes of plugin files, for the provenance of results.
#ifndef BIS_HOST_LOADER_CONTENT_HASH_H_
#define BIS_HOST_LOADER_CONTENT_HASH_H_

#include <filesystem>
#include <string>

namespace bis::host {

/// "sha1:<40 hex digits>" of the file's bytes. Uses Boost's SHA-1 (already a
/// dependency) rather than adding a crypto library: the hash identifies a
/// build, it does not authenticate it.
std::string content_hash(const std::filesystem::path& file);

/// "sha1:<40 hex digits>" of the bytes of the open file `fd` (read with
/// pread from offset 0; the descriptor's offset is left alone). Empty when
/// the file cannot be read.
std::string content_hash_of_descriptor(int fd);

/// "sha1:<40 hex digits>" of a string's bytes.
std::string content_hash_of_text(const std::string& text);

}  // namespace bis::host

#endif  // BIS_HOST_LOADER_CONTENT_HASH_H_
