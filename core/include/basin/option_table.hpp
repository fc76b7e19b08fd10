#pragma once
// The option tables' vocabulary: one descriptor per field of an options struct (SegmentOptions,
// CreaseMergeOptions, DecimateOptions), read by every front end, so a field's name, flag, doc, unit, default
// and range are written once. The tables themselves are in segment_options.hpp and decimate_options.hpp.
//
// A field's value goes through a double both ways: reals as they are, integers (every count fits in 2^53),
// bools as 0 / 1 and enums as the index of their name in `choices`. Its default is never written in a table:
// it is get(Options{}), the struct's in-class default.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "basin/error.hpp"

namespace basin {

enum class OptionType {
  kReal,
  kInteger,
  kBool,
  kChoice,  ///< an enum, named by `choices` in enum order
};

/// The values a numeric field admits. A closed infinite end admits infinity (max_error); an open one asks for
/// a finite number. NaN is never admitted.
struct OptionRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = true;
  bool or_zero = false;  ///< 0 is admitted too (a value that turns something off)

  static OptionRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// [lo, hi], or 0.
  static OptionRange zero_or(double lo, double hi) { return {lo, hi, false, false, true}; }
  /// (lo, hi]
  static OptionRange above(double lo, double hi) { return {lo, hi, true, false}; }
  /// [lo, hi)
  static OptionRange below(double lo, double hi) { return {lo, hi, false, true}; }
  /// A finite number >= lo.
  static OptionRange at_least(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, true};
  }

  bool admits(double v) const {
    return (or_zero && v == 0) || ((min_open ? v > min : v >= min) && (max_open ? v < max : v <= max));
  }
};

template <class Options>
struct OptionField {
  const char* name;  ///< snake_case: the C API's field, the Python keyword, the key `basin batch` records
  const char* flag;  ///< the CLI's flag ("--threshold")
  const char* short_flag;  ///< its short form ("-T"), or ""
  const char* doc;         ///< one line, for --help and the Python docstrings
  const char* unit;        ///< "" when the value has none
  OptionType type;
  OptionRange range;                 ///< numeric fields
  std::vector<const char*> choices;  ///< kChoice: the names, in enum order
  /// The range's minimum (0) means "not set: another field decides" (target_faces, regions). Front ends where
  /// an option can be left out (a CLI flag, a Python keyword) refuse it: leaving the option out says that.
  bool min_is_unset = false;
  double (*get)(const Options&);
  void (*set)(Options&, double);
  /// The output is the same for any value (threads): `basin batch` need not redo a file when it changes.
  bool same_output_for_any = false;

  double default_value() const { return get(Options{}); }
};

namespace option_detail {
template <class M>
struct MemberOf;
template <class C, class T>
struct MemberOf<T C::*> {
  using Class = C;
  using Type = T;
};
}  // namespace option_detail

/// get and set of the field `Member` (a member pointer) through a double.
template <auto Member>
double option_get(const typename option_detail::MemberOf<decltype(Member)>::Class& o) {
  using T = typename option_detail::MemberOf<decltype(Member)>::Type;
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<int>(o.*Member));
  } else {
    return static_cast<double>(o.*Member);
  }
}
template <auto Member>
void option_set(typename option_detail::MemberOf<decltype(Member)>::Class& o, double v) {
  using T = typename option_detail::MemberOf<decltype(Member)>::Type;
  if constexpr (std::is_same_v<T, bool>) {
    o.*Member = v != 0;
  } else if constexpr (std::is_enum_v<T>) {
    o.*Member = static_cast<T>(static_cast<int>(v));
  } else {
    o.*Member = static_cast<T>(v);
  }
}

/// The class whose member `Member` is.
template <auto Member>
using OptionClass = typename option_detail::MemberOf<decltype(Member)>::Class;

/// Row builders: the field's member pointer gives get and set, the rest is named at the call.
template <auto Member>
OptionField<OptionClass<Member>> option_row(const char* name, const char* flag, OptionType type,
                                            const char* doc, const char* unit = "", OptionRange range = {},
                                            std::vector<const char*> choices = {}) {
  return {name,
          flag,
          "",
          doc,
          unit,
          type,
          range,
          std::move(choices),
          false,
          option_get<Member>,
          option_set<Member>};
}
template <auto Member>
OptionField<OptionClass<Member>> real_row(const char* name, const char* flag, const char* doc,
                                          const char* unit, OptionRange range) {
  return option_row<Member>(name, flag, OptionType::kReal, doc, unit, range);
}
template <auto Member>
OptionField<OptionClass<Member>> integer_row(const char* name, const char* flag, const char* doc,
                                             const char* unit, OptionRange range) {
  return option_row<Member>(name, flag, OptionType::kInteger, doc, unit, range);
}
template <auto Member>
OptionField<OptionClass<Member>> bool_row(const char* name, const char* flag, const char* doc) {
  return option_row<Member>(name, flag, OptionType::kBool, doc);
}
template <auto Member>
OptionField<OptionClass<Member>> choice_row(const char* name, const char* flag, const char* doc,
                                            std::vector<const char*> choices) {
  return option_row<Member>(name, flag, OptionType::kChoice, doc, "", {}, std::move(choices));
}
/// A row with a short flag, a "not set" minimum, an output the same for any value.
template <class Options>
OptionField<Options> with_short_flag(OptionField<Options> row, const char* short_flag) {
  row.short_flag = short_flag;
  return row;
}
template <class Options>
OptionField<Options> min_is_unset(OptionField<Options> row) {
  row.min_is_unset = true;
  return row;
}
template <class Options>
OptionField<Options> same_output_for_any(OptionField<Options> row) {
  row.same_output_for_any = true;
  return row;
}

/// A value as the tables print it: shortest round trip for the usual values ("0.03", "40", "inf").
inline std::string format_option_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

/// ">= 0", "in [0, 1]", "in 1..10000": what a number of `type` (kReal or kInteger) in `r` may be.
inline std::string describe_range(OptionType type, const OptionRange& r) {
  if (r.or_zero) {
    OptionRange rest = r;
    rest.or_zero = false;
    return "0 or " + describe_range(type, rest);
  }
  const bool integer = type == OptionType::kInteger;
  const double lo = integer && r.min_open ? r.min + 1 : r.min;
  if (std::isinf(r.max) && r.max_open) {
    return (r.min_open && !integer ? "> " : ">= ") + format_option_value(lo) + (integer ? "" : " (finite)");
  }
  if (integer)
    return "in " + format_option_value(lo) + ".." + format_option_value(r.max_open ? r.max - 1 : r.max);
  return std::string("in ") + (r.min_open ? "(" : "[") + format_option_value(r.min) + ", " +
         format_option_value(r.max) + (r.max_open ? ")" : "]");
}

/// Whether a number of `type` (kReal or kInteger: then it must be whole) in `r` admits `v`.
inline bool range_admits(OptionType type, const OptionRange& r, double v) {
  return r.admits(v) && (type != OptionType::kInteger || v == std::floor(v));
}

/// "in [0, 1]", ">= 0", "in 1..10000", "one of a, b": what the field admits.
template <class Options>
std::string describe_range(const OptionField<Options>& f) {
  if (f.type == OptionType::kBool) return "0 or 1";
  if (f.type == OptionType::kChoice) {
    std::string s = "one of ";
    for (size_t i = 0; i < f.choices.size(); ++i) s += (i ? ", " : "") + std::string(f.choices[i]);
    return s;
  }
  return describe_range(f.type, f.range);
}

/// Whether the field admits `v` (integers must be whole, choices an index of a name).
template <class Options>
bool option_admits(const OptionField<Options>& f, double v) {
  switch (f.type) {
    case OptionType::kBool:
      return v == 0 || v == 1;
    case OptionType::kChoice:
      return v >= 0 && v < static_cast<double>(f.choices.size()) && v == std::floor(v);
    default:
      return range_admits(f.type, f.range, v);
  }
}

/// Throws OptionError "NAME must be RANGE (got V)" for the first field of `table` whose value in `o` is out
/// of its range: what each library calls on entry.
template <class Options>
void validate_fields(const std::vector<OptionField<Options>>& table, const Options& o) {
  for (const OptionField<Options>& f : table) {
    const double v = f.get(o);
    if (!option_admits(f, v)) {
      throw OptionError(std::string(f.name) + " must be " + describe_range(f) + " (got " +
                        format_option_value(v) + ")");
    }
  }
}

/// The field called `name` in `table`, or nullptr.
template <class Options>
const OptionField<Options>* find_option(const std::vector<OptionField<Options>>& table,
                                        const std::string& name) {
  for (const OptionField<Options>& f : table) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

}  // namespace basin
