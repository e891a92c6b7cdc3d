// Unsigned integers as little-endian bytes: the framing of the journal's
// records, the worker processes' pipes and the MPI ranks' messages, which
// must read the same on every host whatever its byte order.
#ifndef BIS_HOST_IO_LITTLE_ENDIAN_H_
#define BIS_HOST_IO_LITTLE_ENDIAN_H_

#include <cstdint>
#include <string>

namespace bis::host {

/// Appends `v` as 4 bytes, least significant first.
inline void put_u32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}

/// The 4 bytes at `p` (put_u32's layout) as a number.
inline uint32_t get_u32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

/// Appends `v` as 8 bytes, least significant first (its low 32 bits, then
/// its high 32 bits, each as put_u32 writes them).
inline void put_u64(std::string* out, uint64_t v) {
  put_u32(out, static_cast<uint32_t>(v & 0xffffffffu));
  put_u32(out, static_cast<uint32_t>(v >> 32));
}

/// The 8 bytes at `p` (put_u64's layout) as a number.
inline uint64_t get_u64(const char* p) {
  return get_u32(p) | (uint64_t{get_u32(p + 4)} << 32);
}

}  // namespace bis::host

#endif  // BIS_HOST_IO_LITTLE_ENDIAN_H_
