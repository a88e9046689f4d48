// Field tables across the language boundary: a C++ parameter struct's fields
// as Python keyword arguments (taken and checked through its table), as a
// dict, and as the descriptors Python reads (_core.FIELDS), so that no
// binding names a field, a default or a range of its own.
#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <optional>
#include <string>

#include "evite/fields/field.hpp"

namespace evite::bindings {

/// Why a value was refused for a field: "must be >= 0, got -1" (a ValueError), or a value of the wrong
/// type (a TypeError).
struct Refusal {
  std::string field;
  std::string problem;  ///< "must be RANGE" or "must be an integer" ...
  bool type_error = false;
};

/// A struct, its field table and its range check: where keyword arguments go.
struct Target {
  void* s;
  fields::List list;
  const char* (*out_of_range)(const void* s);  ///< the struct's check: the first field out of range, or null
};
template <class S>
Target target(S* s) {
  return {s, fields::table_of<S>(), [](const void* p) { return out_of_range(*static_cast<const S*>(p)); }};
}

/// Set field f of target t from a Python value: an int for an integer, a number for a float, a name for an
/// option; a refusal when the value has the wrong type or lies out of the field's range (the struct's check).
std::optional<Refusal> assign(const Target& t, const fields::Field& f, const pybind11::handle& value);

/// Sets from `kwargs` the fields they name of the targets (the first whose table has the key). An unknown key
/// or a value of the wrong type is a TypeError, a value out of range a ValueError "WHAT: NAME must be RANGE,
/// got VALUE" (WHAT omitted when empty), naming the accepted keys or values.
void set_from_kwargs(const pybind11::kwargs& kwargs, std::initializer_list<Target> targets, const std::string& what);

/// Raise the refusal as a TypeError or a ValueError, prefixed by "WHAT: " unless `what` is empty.
[[noreturn]] void raise_refusal(const Refusal& r, const std::string& what, const std::string& value);

/// The Python value of field f of s: an int, a float (an F32's float value) or an option's name.
pybind11::object field_value(const void* s, const fields::Field& f);

/// Every field of s by name, in the table's order.
template <class S>
pybind11::dict as_dict(const S& s) {
  pybind11::dict d;
  for (const fields::Field& f : fields::table_of<S>()) d[f.name] = field_value(&s, f);
  return d;
}

/// The defaults of S: floats as the shortest decimal that reads back as the same value (0.95f: 0.95).
pybind11::dict defaults_of(fields::List list);

/// The descriptors of a table for Python: a tuple of dicts with name, kind ("int", "float" or "option"),
/// default, range (the text "must be" takes), unit, doc, choices (options) and header
/// (the table file's header byte, or None).
pybind11::tuple describe(fields::List list);

/// One line per field for a docstring: "  NAME = DEFAULT (UNIT; RANGE): MEANING".
std::string parameter_list(fields::List list);

/// "NAME must be RANGE, got VALUE" for the field of s a check named (its own range, or the rule its struct adds).
std::string refusal_text(const void* s, const fields::Field& f);

}  // namespace evite::bindings
