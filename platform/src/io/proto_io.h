// Reading and writing protocol files: text format for hand-written files,
// binary for large ones, chosen by extension, with errors that name the file.
#ifndef BIS_HOST_IO_PROTO_IO_H_
#define BIS_HOST_IO_PROTO_IO_H_

#include <google/protobuf/message.h>

#include <filesystem>
#include <string>

#include "io/safe_file.h"

namespace bis::host {

/// True for the binary extensions (.binpb, .pb); text is .txtpb, .textproto,
/// .pbtxt, .experiment and anything else.
bool is_binary_path(const std::filesystem::path& path);

/// Parses `path` into `message` (cleared first), by its extension; a text
/// file that fails to parse as text is reported with file:line:column. A
/// file larger than `max_bytes` is refused unread (read_file_bounded).
void read_proto(const std::filesystem::path& path,
                google::protobuf::Message* message,
                size_t max_bytes = kMaxInputBytes);

/// Parses text-format `text` into `message` (cleared first); an error is
/// reported as "<name>:line:column: message".
void parse_text_proto(const std::string& text, const std::string& name,
                      google::protobuf::Message* message);

/// Writes `message` to `path` atomically (write_file_atomic): a temporary
/// file in the same folder is written, flushed to disk and renamed, so a
/// reader never sees half a file. Refuses to replace an existing file unless
/// `overwrite`.
void write_proto(const std::filesystem::path& path,
                 const google::protobuf::Message& message, bool overwrite);

/// Writes `text` to `path` atomically, as write_proto does.
void write_text_file(const std::filesystem::path& path, const std::string& text,
                     bool overwrite);

/// Deterministic serialisation (map order fixed) of a message.
std::string serialize_deterministic(const google::protobuf::Message& message);

}  // namespace bis::host

#endif  // BIS_HOST_IO_PROTO_IO_H_
