// Field tables across the language boundary (fields.hpp).
#include "bindings/fields.hpp"

#include <cmath>
#include <cstring>

#include "evite/fields/text.hpp"

namespace py = pybind11;
using evite::fields::Field;
using evite::fields::Kind;

namespace evite::bindings {

namespace {

bool is_integer_kind(const Field& f) { return f.kind == Kind::U32 || f.kind == Kind::I32; }

}  // namespace

namespace {

// whether f's type holds v (an integer's whole values in its type's span, a float's finite values in its own)
bool representable(const Field& f, double v) {
  if (!(v == v)) return false;
  switch (f.kind) {
    case Kind::U32:
      return v >= 0 && v <= 4294967295.0 && v == static_cast<double>(static_cast<long long>(v));
    case Kind::I32:
      return v >= -2147483648.0 && v <= 2147483647.0 && v == static_cast<double>(static_cast<long long>(v));
    case Kind::F32:
      return std::fabs(v) <= 3.4028234663852886e38;
    case Kind::F64:
      return std::isfinite(v);
    case Kind::Option:
      return v >= 0 && v < f.option_count;
  }
  return false;
}

}  // namespace

std::optional<Refusal> assign(const Target& t, const Field& f, const py::handle& value) {
  double v = 0;
  if (f.kind == Kind::Option) {
    if (!py::isinstance<py::str>(value)) return Refusal{f.name, "must be a name: " + fields::range_text(f), true};
    const int code = fields::option_code(f, value.cast<std::string>().c_str());
    if (code < 0) return Refusal{f.name, "must be " + fields::range_text(f)};
    v = code;
  } else if (is_integer_kind(f)) {
    if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr())) return Refusal{f.name, "must be an integer", true};
    const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
    v = PyLong_AsDouble(i.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      v = HUGE_VAL;
    }
  } else {
    if (py::isinstance<py::str>(value) || py::isinstance<py::bool_>(value) || !PyNumber_Check(value.ptr()))
      return Refusal{f.name, "must be a number", true};
    v = PyFloat_AsDouble(value.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      return Refusal{f.name, "must be a number", true};
    }
  }
  if (!representable(f, v)) return Refusal{f.name, "must be " + fields::range_text(f)};
  // set, then the struct's own check, which compares in the field's type; a refused value is taken back
  const double before = fields::get(t.s, f);
  fields::set(t.s, f, v);
  if (const char* bad = t.out_of_range(t.s); bad && std::strcmp(bad, f.name) == 0) {
    fields::set(t.s, f, before);
    return Refusal{f.name, "must be " + fields::range_text(f)};
  }
  return std::nullopt;
}

void raise_refusal(const Refusal& r, const std::string& what, const std::string& value) {
  const std::string msg = (what.empty() ? "" : what + ": ") + r.field + " " + r.problem + ", got " + value;
  if (r.type_error) throw py::type_error(msg);
  throw py::value_error(msg);
}

void set_from_kwargs(const py::kwargs& kwargs, std::initializer_list<Target> targets, const std::string& what) {
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    bool found = false;
    for (const Target& t : targets) {
      for (const Field& f : t.list) {
        if (key != f.name) continue;
        found = true;
        if (auto r = assign(t, f, item.second)) raise_refusal(*r, what, py::repr(item.second));
      }
      if (found) break;
    }
    if (!found) {
      std::string accepted;
      for (const Target& t : targets)
        for (const Field& f : t.list) accepted += (accepted.empty() ? "" : ", ") + std::string(f.name);
      throw py::type_error((what.empty() ? "" : what + ": ") + "unknown keyword argument '" + key + "'; accepted: " +
                           accepted);
    }
  }
}

py::object field_value(const void* s, const Field& f) {
  const double v = fields::get(s, f);
  switch (f.kind) {
    case Kind::U32:
    case Kind::I32:
      return py::int_(static_cast<long long>(v));
    case Kind::F32:
    case Kind::F64:
      return py::float_(v);
    case Kind::Option:
      return py::str(f.option_name(static_cast<int>(v)));
  }
  return py::none();
}

namespace {

// a default as Python should see it: a float parameter as the shortest decimal that reads back as the same float
py::object default_value(const Field& f) {
  if (f.kind == Kind::F32) return py::float_(std::strtod(fields::number_text(f.def, Kind::F32).c_str(), nullptr));
  if (f.kind == Kind::F64) return py::float_(f.def);
  if (f.kind == Kind::Option) return py::str(f.option_name(static_cast<int>(f.def)));
  return py::int_(static_cast<long long>(f.def));
}

}  // namespace

py::dict defaults_of(fields::List list) {
  py::dict d;
  for (const Field& f : list) d[f.name] = default_value(f);
  return d;
}

py::tuple describe(fields::List list) {
  py::tuple out(list.count);
  int k = 0;
  for (const Field& f : list) {
    py::dict d;
    d["name"] = f.name;
    d["kind"] = f.kind == Kind::Option ? "option" : (is_integer_kind(f) ? "int" : "float");
    d["default"] = default_value(f);
    d["range"] = fields::range_text(f);
    d["unit"] = f.unit;
    d["doc"] = f.doc;
    if (f.kind == Kind::Option) {
      py::tuple names(f.option_count);
      for (int c = 0; c < f.option_count; ++c) names[c] = f.option_name(c);
      d["choices"] = names;
    } else {
      d["choices"] = py::none();
    }
    d["header"] = f.header.byte >= 0 ? py::object(py::int_(f.header.byte)) : py::object(py::none());
    out[k++] = d;
  }
  return out;
}

std::string parameter_list(fields::List list) {
  std::string out;
  for (const Field& f : list) {
    const std::string shown = py::repr(default_value(f));
    out += std::string("  ") + f.name + " = " + shown + " (" + (*f.unit ? std::string(f.unit) + "; " : "") +
           fields::range_text(f) + "): " + f.doc + "\n";
  }
  return out;
}

std::string refusal_text(const void* s, const Field& f) { return fields::refusal(f, fields::get(s, f)); }

}  // namespace evite::bindings
