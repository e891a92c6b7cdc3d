// Writing a Table as CSV or JSON text, numbers in exact round-trip form.
#ifndef BIS_HOST_EXPORT_TABLE_FORMAT_H_
#define BIS_HOST_EXPORT_TABLE_FORMAT_H_

#include <string>

#include "export/table.h"

namespace bis::host {

/// A double in its shortest form that parses back to the same value
/// (std::to_chars), e.g. "0.1", "12", "-3.5e-07"; "nan", "inf", "-inf" for
/// the non-finite values.
std::string number_text(double value);

/// RFC 4180 CSV: a header row of the column names, then one line per row,
/// each ended by "\n". A field is quoted (with inner quotes doubled) when
/// it contains a comma, a double quote, a CR or LF, or starts or ends with
/// a space; absent cells are empty fields; numbers as number_text.
std::string to_csv(const Table& table);

/// A JSON array with one object per row, keys the column names in column
/// order, one compact object per line: "[\n{...},\n{...}\n]\n" ("[]\n" when
/// there are no rows), written by io/json.h. Absent cells are null; finite
/// numbers are JSON numbers that read back as the same double (json_number:
/// integral values as integers, "12"; others in the shortest form, "0.1");
/// non-finite ones, which JSON cannot hold, are the strings "nan", "inf",
/// "-inf". Strings are escaped per RFC 8259 (UTF-8 passes through
/// unchanged).
std::string to_json(const Table& table);

}  // namespace bis::host

#endif  // BIS_HOST_EXPORT_TABLE_FORMAT_H_
