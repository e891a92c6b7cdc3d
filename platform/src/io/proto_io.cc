#include "io/proto_io.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <limits>

namespace bis::host {
namespace {

// Collects the first text-format error with its position.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!has_error) {
      has_error = true;
      this->line = line;
      this->column = column;
      // The parser counts from 0; editors count from 1.
      text = std::to_string(line + 1) + ":" + std::to_string(column + 1) +
             ": " + message;
      // At the end of the input the parser names an empty token.
      if (text.size() >= 5 && text.compare(text.size() - 5, 5, "got: ") == 0)
        text += "end of file";
    }
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber,
                  const std::string&) override {}
  bool has_error = false;
  int line = 0, column = 0;
  std::string text;
};

bool identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_';
}

// The last field name ("name:" or "name {") before (line, column) of `text`,
// skipping comments and strings; empty if there is none.
std::string field_before(const std::string& text, int line, int column) {
  size_t end = 0;
  for (int l = 0; l < line && end < text.size(); ++end)
    if (text[end] == '\n') ++l;
  end = std::min(text.size(), end + static_cast<size_t>(std::max(column, 0)));
  std::string last, word;
  for (size_t i = 0; i < end; ++i) {
    const char c = text[i];
    if (c == '#') {
      while (i < end && text[i] != '\n') ++i;
      word.clear();
    } else if (c == '"' || c == '\'') {
      for (++i; i < end && text[i] != c && text[i] != '\n'; ++i)
        if (text[i] == '\\') ++i;
      word.clear();
    } else if (identifier_char(c)) {
      word += c;
    } else if (c == ':' || c == '{' || c == '<') {
      if (!word.empty()) last = word;
      word.clear();
    } else if (c != ' ' && c != '\t' && c != '\n' && c != '\r') {
      word.clear();
    } else if (!word.empty()) {
      // "name {" and "name :" allow spaces before the separator.
      size_t j = i;
      while (j < end && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j < end && (text[j] == ':' || text[j] == '{' || text[j] == '<')) {
        last = word;
        i = j;
      }
      word.clear();
    }
  }
  return last;
}

}  // namespace

bool is_binary_path(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  return ext == ".binpb" || ext == ".pb";
}

void read_proto(const std::filesystem::path& path,
                google::protobuf::Message* message, size_t max_bytes) {
  // Anything that can be read is read (a pipe or /dev/null too), up to a
  // bound: a missing path, a folder and a file too large are refused.
  const std::string data = read_file_bounded(path, max_bytes);
  message->Clear();
  if (is_binary_path(path)) {
    google::protobuf::io::ArrayInputStream raw(data.data(),
                                               static_cast<int>(data.size()));
    google::protobuf::io::CodedInputStream coded(&raw);
    // Result files of large sweeps exceed protobuf's default 64 MB guard.
    coded.SetTotalBytesLimit(std::numeric_limits<int>::max());
    if (!message->ParseFromCodedStream(&coded) ||
        !coded.ConsumedEntireMessage())
      throw FileError(path.string() + ": not a valid binary " +
                      message->GetTypeName() + " (corrupt or truncated)");
    return;
  }
  parse_text_proto(data, path.string(), message);
}

void parse_text_proto(const std::string& text, const std::string& name,
                      google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, message)) {
    if (!errors.has_error)
      throw FileError(name + ": cannot parse as " + message->GetTypeName());
    std::string what = name + ":" + errors.text;
    // Name the field the error is in (or after), unless the parser did.
    const std::string field = field_before(text, errors.line, errors.column);
    if (!field.empty() && errors.text.find("field named") == std::string::npos)
      what += " (in or after field '" + field + "')";
    throw FileError(what);
  }
}

std::string serialize_deterministic(const google::protobuf::Message& message) {
  std::string out;
  google::protobuf::io::StringOutputStream raw(&out);
  google::protobuf::io::CodedOutputStream coded(&raw);
  coded.SetSerializationDeterministic(true);
  message.SerializeToCodedStream(&coded);
  coded.Trim();
  return out;
}

void write_text_file(const std::filesystem::path& path, const std::string& text,
                     bool overwrite) {
  write_file_atomic(path, text, overwrite);
}

void write_proto(const std::filesystem::path& path,
                 const google::protobuf::Message& message, bool overwrite) {
  std::string data;
  if (is_binary_path(path)) {
    data = serialize_deterministic(message);
  } else {
    google::protobuf::TextFormat::Printer printer;
    printer.PrintToString(message, &data);
  }
  write_text_file(path, data, overwrite);
}

}  // namespace bis::host
