#include "loader/content_hash.h"

#include <boost/uuid/detail/sha1.hpp>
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

std::string content_hash_of_text(const std::string& text) {
  boost::uuids::detail::sha1 sha;
  sha.process_bytes(text.data(), text.size());
  return hex_digest(sha);
}

}  // namespace bis::host
