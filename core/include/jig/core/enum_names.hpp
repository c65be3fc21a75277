#pragma once
// One table per enum of the names it has in files and on the command line,
// so that to_string and parsing cannot disagree:
//   constexpr EnumNames<Kind, 2> kKindNames{{{{Kind::a, "a"}, {Kind::b, "b"}}}};
#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace jig {

template <class E, std::size_t N>
struct EnumNames {
  std::array<std::pair<E, const char*>, N> table;

  // The name of e; "?" for a value outside the table (a bug of the caller).
  constexpr const char* name(E e) const {
    for (const auto& [value, text] : table)
      if (value == e) return text;
    return "?";
  }
  // The value named `text`, or nullopt.
  constexpr std::optional<E> parse(std::string_view text) const {
    for (const auto& [value, name] : table)
      if (text == name) return value;
    return std::nullopt;
  }
};

}  // namespace jig
