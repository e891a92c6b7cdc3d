#include "run/journal.h"

#include <unistd.h>

#include <boost/crc.hpp>
#include <cerrno>
#include <cstring>

#include "io/input_manifest.h"
#include "io/little_endian.h"
#include "io/proto_io.h"
#include "io/safe_file.h"

namespace bis::host {
namespace {

constexpr char kMagic[] = "BISJOURNAL1\n";
constexpr size_t kMagicSize = sizeof(kMagic) - 1;
// Syncs are batched: at most one per this interval while appending.
constexpr auto kSyncInterval = std::chrono::milliseconds(50);

// What differs between the identity a journal was written for and this
// sweep's: "fingerprint[ shard i/N]\n" and the manifest's lines (journals of
// older versions hold the first line only).
std::string identity_change(const std::string& stored, const std::string& now) {
  const auto first_line = [](const std::string& s) {
    return s.substr(0, s.find('\n'));
  };
  InputManifest before, after;
  const size_t a = stored.find('\n'), b = now.find('\n');
  if (a != std::string::npos && b != std::string::npos &&
      parse_manifest(stored.substr(a + 1), &before) &&
      parse_manifest(now.substr(b + 1), &after)) {
    const std::string change = manifest_change(before, after);
    if (!change.empty()) return change;
  }
  return "fingerprint " + first_line(stored) + ", now " + first_line(now);
}

}  // namespace

uint32_t crc32(const std::string& data) {
  boost::crc_32_type crc;
  crc.process_bytes(data.data(), data.size());
  return crc.checksum();
}

std::filesystem::path Journal::path_for(const std::filesystem::path& out) {
  return out.string() + ".journal";
}

Journal::Journal(std::filesystem::path path, int fd)
    : path_(std::move(path)),
      fd_(fd),
      last_sync_(std::chrono::steady_clock::now()) {}

Journal::Journal(Journal&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(other.fd_),
      last_sync_(other.last_sync_) {
  other.fd_ = -1;
}

Journal::~Journal() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

Journal Journal::create(const std::filesystem::path& path,
                        const std::string& fingerprint, bool replace) {
  Journal j(path, create_new_file(path, replace));
  std::string header(kMagic, kMagicSize);
  put_u32(&header, static_cast<uint32_t>(fingerprint.size()));
  header += fingerprint;
  write_all(j.fd_, header, path);
  j.sync();
  sync_parent_dir(path);
  return j;
}

Journal Journal::resume(
    const std::filesystem::path& path, const std::string& fingerprint,
    size_t total, std::unordered_map<size_t, bis::v1::Episode>* episodes) {
  // One descriptor, opened without following a link, for the reading and
  // the appending, so both are of the same file.
  Journal j(path, open_existing_file(path));
  const std::string data = read_fd_bounded(j.fd_, path, kMaxResultBytes);
  if (data.size() < kMagicSize + 4 || data.compare(0, kMagicSize, kMagic) != 0)
    throw FileError(path.string() +
                    ": not a bis sweep journal (remove it, or pass --force "
                    "without --resume to start over)");
  const size_t fp_size = get_u32(data.data() + kMagicSize);
  if (data.size() < kMagicSize + 4 + fp_size)
    throw FileError(path.string() + ": truncated journal header (remove it)");
  const std::string stored = data.substr(kMagicSize + 4, fp_size);
  if (stored != fingerprint)
    throw FileError(path.string() + ": journal of other inputs (" +
                    identity_change(stored, fingerprint) +
                    "); pass --force without --resume to start over");
  size_t pos = kMagicSize + 4 + fp_size;
  while (data.size() - pos >= 8) {
    const size_t size = get_u32(data.data() + pos);
    const uint32_t crc = get_u32(data.data() + pos + 4);
    if (size < 4 || data.size() - pos - 8 < size) break;
    const std::string payload = data.substr(pos + 8, size);
    if (crc32(payload) != crc) break;
    const size_t index = get_u32(payload.data());
    bis::v1::Episode e;
    if (index >= total ||
        !e.ParseFromArray(payload.data() + 4, static_cast<int>(size - 4)))
      break;
    (*episodes)[index] = std::move(e);
    pos += 8 + size;
  }
  // Drops a record torn by the interruption; appends continue after the
  // last intact one.
  if (::ftruncate(j.fd_, static_cast<off_t>(pos)) != 0 ||
      ::lseek(j.fd_, 0, SEEK_END) < 0)
    throw FileError(path.string() +
                    ": cannot truncate: " + std::strerror(errno));
  j.sync();
  return j;
}

void Journal::append(size_t index, const bis::v1::Episode& episode) {
  std::string payload;
  put_u32(&payload, static_cast<uint32_t>(index));
  payload += serialize_deterministic(episode);
  std::string record;
  put_u32(&record, static_cast<uint32_t>(payload.size()));
  put_u32(&record, crc32(payload));
  record += payload;
  write_all(fd_, record, path_);
  if (std::chrono::steady_clock::now() - last_sync_ >= kSyncInterval) sync();
}

void Journal::sync() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0)
    throw FileError(path_.string() +
                    ": cannot flush to disk: " + std::strerror(errno));
  last_sync_ = std::chrono::steady_clock::now();
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  sync_parent_dir(path_);
}

}  // namespace bis::host
