#include "io/safe_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

namespace bis::host {
namespace {

std::string why() { return std::strerror(errno); }

std::filesystem::path parent_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path()
                                : std::filesystem::path(".");
}

void close_quietly(int fd) {
  if (fd >= 0) ::close(fd);
}

// A descriptor closed when it goes out of scope.
struct Fd {
  int fd = -1;
  ~Fd() { close_quietly(fd); }
};

// A name for the temporary of `path` that is new in its folder: the first
// try is ".NAME.tmp.PID", later ones add a random suffix. Exclusive
// creation without following links means a file or link planted at any of
// these names is skipped, never written.
int create_temporary(const std::filesystem::path& path,
                     std::filesystem::path* tmp) {
  static std::atomic<unsigned> counter{0};
  const std::string base =
      "." + path.filename().string() + ".tmp." + std::to_string(::getpid());
  std::random_device seed;
  std::mt19937 random(seed());
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = base;
    if (attempt > 0)
      name += "." + std::to_string(counter++) + "." +
              std::to_string(random() % 1000000);
    *tmp = parent_of(path) / name;
    const int fd =
        ::open(tmp->c_str(),
               O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    if (errno != EEXIST)
      throw FileError(path.string() + ": cannot write: " + why());
  }
  throw FileError(path.string() +
                  ": cannot write: no free temporary name beside it");
}

// Renames `tmp` to `path`; unless `overwrite`, only if nothing is at `path`
// by then (another process may have created it since it was checked).
void rename_into_place(const std::filesystem::path& tmp,
                       const std::filesystem::path& path, bool overwrite) {
  if (!overwrite) {
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, path.c_str(),
                    RENAME_NOREPLACE) == 0)
      return;
    if (errno == EEXIST)
      throw FileError(path.string() +
                      ": already exists (pass --force to replace it)");
    // Filesystems without RENAME_NOREPLACE: the check before has to do.
    if (errno != EINVAL && errno != ENOSYS)
      throw FileError(path.string() + ": cannot rename into place: " + why());
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw FileError(path.string() + ": cannot rename into place: " + why());
}

}  // namespace

void write_all(int fd, const std::string& data,
               const std::filesystem::path& path) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path.string() + ": cannot write: " + why());
    }
    done += static_cast<size_t>(n);
  }
}

std::string read_fd_bounded(int fd, const std::filesystem::path& path,
                            size_t max_bytes) {
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw FileError(path.string() + ": cannot read: " + why());
  if (S_ISDIR(st.st_mode))
    throw FileError(path.string() + ": is a folder, expected a file");
  const bool regular = S_ISREG(st.st_mode);
  // A device or FIFO has no size to check first: it is read to a bound
  // that takes a moment (/dev/zero is refused at once, not after 2 GB).
  const size_t limit =
      regular ? max_bytes : std::min(max_bytes, kMaxInputBytes);
  const auto too_large = [&] {
    return FileError(path.string() + ": larger than " + std::to_string(limit) +
                     " bytes" + (regular ? "" : " (not a regular file)"));
  };
  if (regular && static_cast<unsigned long long>(st.st_size) > limit)
    throw too_large();
  std::string data;
  if (regular) data.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path.string() + ": cannot read: " + why());
    }
    if (n == 0) break;
    if (data.size() + static_cast<size_t>(n) > limit) throw too_large();
    data.append(buf, static_cast<size_t>(n));
  }
  return data;
}

std::string read_file_bounded(const std::filesystem::path& path,
                              size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once (it then
  // reads as empty) instead of waiting for one.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)};
  if (f.fd < 0) {
    if (errno == ENOENT) throw FileError(path.string() + ": no such file");
    throw FileError(path.string() + ": cannot open for reading: " + why());
  }
  const int flags = ::fcntl(f.fd, F_GETFL);
  if (flags >= 0) ::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
  return read_fd_bounded(f.fd, path, max_bytes);
}

void write_file_atomic(const std::filesystem::path& path,
                       const std::string& data, bool overwrite) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw FileError(path.string() + ": is a folder, expected a file");
    // A device or FIFO is never replaced (as root, --out=/dev/null would
    // otherwise become a plain file).
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw FileError(path.string() + ": not a regular file, expected a file");
    if (!overwrite)
      throw FileError(
          path.string() +
          (S_ISLNK(st.st_mode)
               ? ": is a symbolic link (pass --force to replace the link)"
               : ": already exists (pass --force to replace it)"));
  }
  std::error_code ec;
  std::filesystem::create_directories(parent_of(path), ec);
  std::filesystem::path tmp;
  const int fd = create_temporary(path, &tmp);
  try {
    write_all(fd, data, path);
    if (::fsync(fd) != 0)
      throw FileError(path.string() + ": cannot flush to disk: " + why());
    const int closed = ::close(fd);
    if (closed != 0)
      throw FileError(path.string() + ": cannot flush to disk: " + why());
  } catch (...) {
    close_quietly(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  try {
    rename_into_place(tmp, path, overwrite);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  sync_parent_dir(path);
}

int create_new_file(const std::filesystem::path& path, bool replace) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(
        path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    if (errno != EEXIST || !replace || attempt > 0) break;
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw FileError(path.string() + ": is a folder, expected a file");
    // unlink removes a link itself, never what it points to.
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
      throw FileError(path.string() + ": cannot replace: " + why());
  }
  if (errno == EEXIST)
    throw FileError(path.string() +
                    ": already exists (pass --force to replace it)");
  throw FileError(path.string() + ": cannot write: " + why());
}

int open_existing_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ELOOP)
      throw FileError(path.string() +
                      ": is a symbolic link, not a file bis wrote (remove "
                      "it)");
    throw FileError(path.string() + ": cannot open: " + why());
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path.string() + ": not a regular file (remove it)");
  }
  return fd;
}

bool is_plain_file(const std::filesystem::path& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string read_head(const std::filesystem::path& path, size_t max_bytes) {
  Fd f{::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC)};
  struct stat st {};
  if (f.fd < 0 || ::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode)) return {};
  std::string data(std::min<size_t>(max_bytes, st.st_size), '\0');
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::read(f.fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  data.resize(done);
  return data;
}

void sync_parent_dir(const std::filesystem::path& path) {
  const int fd =
      ::open(parent_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace bis::host
