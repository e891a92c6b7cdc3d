// bis.load's C++ side: result files read by the host's own reader (every
// format it reads, upgraded) and handed to Python as NumPy columns, JSON for
// the nested messages, and trace arrays.
#include <google/protobuf/util/json_util.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "export/result_table.h"
#include "io/proto_io.h"
#include "module.h"
#include "results/result_format.h"

namespace py = pybind11;

namespace bis::python {
namespace {

// Integers above 2^53 are not exact in a double: such a column with absent
// cells stays a Python object column rather than losing digits.
constexpr uint64_t kExactInDouble = uint64_t{1} << 53;

// One column of a host table as a NumPy array: float64 (absent: NaN) for
// numbers, uint64 for integers without gaps, str for text (absent: "").
py::object column(const host::Table& t, size_t c) {
  bool text = false, real = false, integer = false, absent = false,
       exact = true;
  for (const auto& row : t.rows) {
    const auto& cell = row[c];
    if (std::holds_alternative<std::monostate>(cell)) absent = true;
    if (std::holds_alternative<std::string>(cell)) text = true;
    if (std::holds_alternative<double>(cell)) real = true;
    if (const auto* u = std::get_if<uint64_t>(&cell)) {
      integer = true;
      exact = exact && *u <= kExactInDouble;
    }
  }
  const size_t n = t.rows.size();
  if (text) {
    py::list values;
    for (const auto& row : t.rows) {
      const auto& cell = row[c];
      if (const auto* s = std::get_if<std::string>(&cell)) {
        values.append(py::str(*s));
      } else if (const auto* d = std::get_if<double>(&cell)) {
        values.append(py::str(std::to_string(*d)));
      } else if (const auto* u = std::get_if<uint64_t>(&cell)) {
        values.append(py::str(std::to_string(*u)));
      } else {
        values.append(py::str(""));
      }
    }
    return py::module_::import("numpy").attr("array")(values, "str");
  }
  if (integer && !real && !absent) {
    py::array_t<uint64_t> a(static_cast<py::ssize_t>(n));
    auto m = a.mutable_unchecked<1>();
    for (size_t i = 0; i < n; ++i)
      m(static_cast<py::ssize_t>(i)) = std::get<uint64_t>(t.rows[i][c]);
    return a;
  }
  if (integer && !exact) {
    py::list values;
    for (const auto& row : t.rows) {
      if (const auto* u = std::get_if<uint64_t>(&row[c])) {
        values.append(py::int_(*u));
      } else if (const auto* d = std::get_if<double>(&row[c])) {
        values.append(py::float_(*d));
      } else {
        values.append(py::none());
      }
    }
    return py::module_::import("numpy").attr("array")(values, "object");
  }
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  auto m = a.mutable_unchecked<1>();
  for (size_t i = 0; i < n; ++i) {
    const auto& cell = t.rows[i][c];
    double v = std::numeric_limits<double>::quiet_NaN();
    if (const auto* d = std::get_if<double>(&cell)) v = *d;
    if (const auto* u = std::get_if<uint64_t>(&cell))
      v = static_cast<double>(*u);
    m(static_cast<py::ssize_t>(i)) = v;
  }
  return a;
}

// A result file held in C++; Python asks for what it needs.
class Result {
 public:
  explicit Result(const std::string& path) : path_(path) {
    host::read_result(path, &file_);
  }

  const bis::v1::ResultFile& file() const { return file_; }

  // The named table of `bis export` as (column names, arrays), in order.
  std::pair<std::vector<std::string>, py::list> table(
      const std::string& name) const {
    host::Table t;
    try {
      t = make_table(name);
    } catch (const host::ExportError& e) {
      throw host::FileError(path_ + ": " + e.what());
    }
    py::list arrays;
    for (size_t c = 0; c < t.columns.size(); ++c) arrays.append(column(t, c));
    return {t.columns, arrays};
  }

  host::Table make_table(const std::string& name) const {
    host::Table t;
    if (name == "episodes") {
      t = host::episode_table(file_);
    } else if (name == "aggregates") {
      t = host::aggregate_table(file_);
    } else if (name == "intervals") {
      t = host::interval_table(file_);
    } else if (name == "methods") {
      t = host::method_table(file_);
    } else {
      throw py::value_error(
          "table: expected episodes, aggregates, "
          "intervals or methods, got '" +
          name + "'");
    }
    return t;
  }

  // The whole file but its episodes, or one episode, as JSON with the
  // .proto field names (what json.loads turns into dicts).
  std::string json(int episode) const {
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    o.always_print_primitive_fields = true;
    std::string out;
    if (episode < 0) {
      bis::v1::ResultFile head = file_;
      head.clear_episodes();
      (void)google::protobuf::util::MessageToJsonString(head, &out, o);
    } else {
      bis::v1::Episode e = file_.episodes(check_episode(episode));
      e.clear_trace();
      (void)google::protobuf::util::MessageToJsonString(e, &out, o);
    }
    return out;
  }

  // The episode's trace: every repeated field of Trace as an array of
  // frame_count rows (one column, or the field's per-frame width).
  py::dict trace(int episode) const {
    const auto& e = file_.episodes(check_episode(episode));
    if (!e.has_trace() || e.trace().frame_count() == 0)
      throw py::value_error(path_ + ": episodes[" + std::to_string(episode) +
                            "] has no trace (sweep with options { trace: "
                            "true } or bis run --trace)");
    const auto& tr = e.trace();
    const auto* d = tr.GetDescriptor();
    const auto* r = tr.GetReflection();
    const int frames = static_cast<int>(tr.frame_count());
    py::dict out;
    using Field = google::protobuf::FieldDescriptor;
    for (int f = 0; f < d->field_count(); ++f) {
      const auto* field = d->field(f);
      if (!field->is_repeated()) {
        if (field->cpp_type() != Field::CPPTYPE_UINT32)
          throw py::value_error("trace." + field->name() +
                                ": a field type this module does not read");
        out[py::str(field->name())] = r->GetUInt32(tr, field);
        continue;
      }
      const int size = r->FieldSize(tr, field);
      if (size == 0) continue;
      if (size % frames != 0)
        throw py::value_error(path_ + ": episodes[" + std::to_string(episode) +
                              "].trace." + field->name() + ": " +
                              std::to_string(size) +
                              " values is not a multiple of " +
                              std::to_string(frames) + " frames");
      const int width = size / frames;
      std::vector<py::ssize_t> shape{frames};
      if (width > 1) shape.push_back(width);
      switch (field->cpp_type()) {
        case Field::CPPTYPE_BOOL:
          out[py::str(field->name())] = repeated<bool>(shape, size, [&](int i) {
            return r->GetRepeatedBool(tr, field, i);
          });
          break;
        case Field::CPPTYPE_UINT32:
          out[py::str(field->name())] = repeated<uint32_t>(
              shape, size,
              [&](int i) { return r->GetRepeatedUInt32(tr, field, i); });
          break;
        case Field::CPPTYPE_DOUBLE:
          out[py::str(field->name())] = repeated<double>(
              shape, size,
              [&](int i) { return r->GetRepeatedDouble(tr, field, i); });
          break;
        default:
          throw py::value_error("trace." + field->name() +
                                ": a field type this module does not read");
      }
    }
    return out;
  }

 private:
  template <class T, class Get>
  static py::array_t<T> repeated(const std::vector<py::ssize_t>& shape,
                                 int size, Get get) {
    py::array_t<T> a(shape);
    T* p = a.mutable_data();
    for (int i = 0; i < size; ++i) p[i] = get(i);
    return a;
  }

  int check_episode(int i) const {
    if (i < 0 || i >= file_.episodes_size())
      throw py::index_error(
          "episode " + std::to_string(i) + " is out of range (" +
          std::to_string(file_.episodes_size()) + " episodes)");
    return i;
  }

  std::string path_;
  bis::v1::ResultFile file_;
};

}  // namespace

void bind_results(py::module_& m) {
  py::class_<Result>(m, "Result")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("table", &Result::table, py::arg("name"))
      .def("json", &Result::json, py::arg("episode") = -1)
      .def("trace", &Result::trace, py::arg("episode"))
      .def_property_readonly("episode_count", [](const Result& r) {
        return r.file().episodes_size();
      });
}

}  // namespace bis::python
