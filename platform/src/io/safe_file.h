// The one way bis reads and writes its files. Outputs are written to a
// temporary created exclusively (never through a link planted at its name)
// beside the target and renamed into place; journals are created
// exclusively and reopened without following links; every read is bounded,
// so neither a huge file nor /dev/zero or a FIFO makes bis read without end.
#ifndef BIS_HOST_IO_SAFE_FILE_H_
#define BIS_HOST_IO_SAFE_FILE_H_

#include <climits>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace bis::host {

/// A file that cannot be read, parsed or written; what() is one line naming
/// the file (and line:column and field for text-format errors).
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The most bis reads of a hand-written input (experiment, scenario,
/// imported recording), and of anything that is not a regular file.
inline constexpr size_t kMaxInputBytes = size_t{64} << 20;
/// The most bis reads of a result file or a sweep's journal: protobuf parses
/// no message larger than this.
inline constexpr size_t kMaxResultBytes = INT_MAX;

/// The bytes of `path`: "PATH: no such file", "PATH: is a folder, expected a
/// file" and "PATH: larger than N bytes" (N = `max_bytes`, at most
/// kMaxInputBytes for a device or FIFO) are FileErrors. A FIFO without a
/// writer reads as empty instead of blocking.
std::string read_file_bounded(const std::filesystem::path& path,
                              size_t max_bytes);

/// Writes all of `data` to `fd` (retrying short writes and EINTR); a
/// failure is a FileError "PATH: cannot write: REASON".
void write_all(int fd, const std::string& data,
               const std::filesystem::path& path);

/// Writes `data` to `path` atomically: a temporary of a fresh name in the
/// same folder (O_EXCL|O_NOFOLLOW, so nothing planted at that name is
/// written through) is written, synced and renamed over `path`. Unless
/// `overwrite`, an existing `path` (a symbolic link too, even a dangling
/// one) is refused with "pass --force to replace it"; with it a link at
/// `path` is itself replaced, never the file it points to.
void write_file_atomic(const std::filesystem::path& path,
                       const std::string& data, bool overwrite);

/// Creates `path` as a new, empty file for writing (O_EXCL|O_NOFOLLOW) and
/// returns its descriptor. An existing entry (a link too) is refused, or,
/// if `replace`, removed first (a link itself, not what it points to).
int create_new_file(const std::filesystem::path& path, bool replace);

/// Opens the existing regular file `path` for reading and writing without
/// following a link: a link or a non-regular file there is refused.
int open_existing_file(const std::filesystem::path& path);

/// Reads what is left of `fd` (opened on `path`), refusing more than
/// `max_bytes` as read_file_bounded does.
std::string read_fd_bounded(int fd, const std::filesystem::path& path,
                            size_t max_bytes);

/// Whether `path` is a regular file, not a link (false if it is missing).
bool is_plain_file(const std::filesystem::path& path);

/// The first `max_bytes` of the regular file `path` (not a link), or empty
/// if there is none: for recognising a file bis wrote.
std::string read_head(const std::filesystem::path& path, size_t max_bytes);

/// Syncs the folder that holds `path`, so a rename or removal in it lasts.
void sync_parent_dir(const std::filesystem::path& path);

}  // namespace bis::host

#endif  // BIS_HOST_IO_SAFE_FILE_H_
