// The journal of a sweep: every finished episode, appended and synced as it
// completes, so an interrupted sweep (even kill -9) resumes where it stopped.
//
// Layout: the header "BISJOURNAL1\n", a 4-byte little-endian length and the
// input fingerprint; then one record per episode: payload length (4 bytes),
// CRC-32 of the payload (4 bytes), payload = episode index (4 bytes) and
// the serialised Episode. A torn or corrupt record ends the journal: it and
// anything after it are dropped on resume.
#ifndef BIS_HOST_RUN_JOURNAL_H_
#define BIS_HOST_RUN_JOURNAL_H_

#include <chrono>
#include <filesystem>
#include <string>
#include <unordered_map>

#include "bis/result.pb.h"

namespace bis::host {

class Journal {
 public:
  /// The journal next to an output: "<out>.journal".
  static std::filesystem::path path_for(const std::filesystem::path& out);

  /// Starts a new journal at `path` for `fingerprint`: the sweep's
  /// identity, the input fingerprint on its first line and, after it, its
  /// input manifest's text (io/input_manifest.h), so that a refused resume
  /// names what changed. It is created new (O_EXCL|O_NOFOLLOW): an existing
  /// file or link there is refused, or, if `replace`, removed first (a link
  /// itself, never what it points to).
  static Journal create(const std::filesystem::path& path,
                        const std::string& fingerprint, bool replace);

  /// Opens an existing journal to continue it: checks that it was written
  /// for `fingerprint` (throws FileError naming the file otherwise), fills
  /// `episodes` with its intact records whose index is below `total`, and
  /// cuts off a torn tail. A link at `path` is refused, not followed.
  static Journal resume(const std::filesystem::path& path,
                        const std::string& fingerprint, size_t total,
                        std::unordered_map<size_t, bis::v1::Episode>* episodes);

  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&& other) = delete;
  Journal(const Journal&) = delete;
  ~Journal();

  /// Appends one episode; syncs to disk at most every few milliseconds
  /// (and always on sync()).
  void append(size_t index, const bis::v1::Episode& episode);
  void sync();
  /// Closes and deletes the journal (after the result is safely written).
  void remove();

  const std::filesystem::path& path() const { return path_; }

 private:
  Journal(std::filesystem::path path, int fd);
  std::filesystem::path path_;
  int fd_ = -1;
  std::chrono::steady_clock::time_point last_sync_;
};

/// CRC-32 (IEEE) of `data`.
uint32_t crc32(const std::string& data);

}  // namespace bis::host

#endif  // BIS_HOST_RUN_JOURNAL_H_
