#include "loader/content_hash.h"

#include <unistd.h>

#include <boost/uuid/detail/sha1.hpp>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <vector>

namespace bis::host {

namespace {

std::string hex_digest(boost::uuids::detail::sha1& sha) {
  boost::uuids::detail::sha1::digest_type digest;
  sha.get_digest(digest);
  std::string hex = "sha1:";
  char part[9];
  for (unsigned word : digest) {
    std::snprintf(part, sizeof(part), "%08x", word);
    hex += part;
  }
  return hex;
}

}  // namespace

std::string content_hash(const std::filesystem::path& file) {
  boost::uuids::detail::sha1 sha;
  std::ifstream in(file, std::ios::binary);
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.gcount() > 0)
      sha.process_bytes(buffer.data(), static_cast<size_t>(in.gcount()));
  }
  return hex_digest(sha);
}

std::string content_hash_of_descriptor(int fd) {
  boost::uuids::detail::sha1 sha;
  std::vector<char> buffer(1 << 16);
  off_t offset = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buffer.data(), buffer.size(), offset);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "";
    if (n == 0) break;
    sha.process_bytes(buffer.data(), static_cast<size_t>(n));
    offset += n;
  }
  return hex_digest(sha);
}

std::string content_hash_of_text(const std::string& text) {
  boost::uuids::detail::sha1 sha;
  sha.process_bytes(text.data(), text.size());
  return hex_digest(sha);
}

}  // namespace bis::host
