#pragma once

// Choices made by name. Every choice a user makes by name — a filter mode, a boundary, a
// retargeting method, a segmentation method, a batch operation, a file format — is an enum with
// one table of rows next to it: the value, its name as the command line, scene files, batch
// records and reports spell it, and one line of help (plus whatever the choice needs, e.g. the
// function that runs it). The command line's choices and help, the desktop application's combo
// boxes, scene validation, batch and reports all read that table, so adding a choice is one row.
//
// A table is made known by specialising Choices<E>:
//   template <> struct Choices<FilterMode> {
//     static constexpr std::string_view what = "filter mode";
//     static std::span<const FilterModeRow> rows() { return kFilterModes; }
//   };

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/core/error.h"

namespace trajex::core {

template <class E>
struct Choices;

// The row of a choice that needs nothing more than its name and help.
template <class E>
struct ChoiceRow {
  E value;
  std::string_view name;
  std::string_view help;
};

// "a, b or c"
inline std::string joinChoices(const std::vector<std::string>& names,
                               std::string_view last = " or ") {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out.append(i + 1 == names.size() ? last : std::string_view(", "));
    out.append(names[i]);
  }
  return out;
}

template <class E>
auto choiceRows() {
  return Choices<E>::rows();
}

template <class E>
std::vector<std::string> choiceNames() {
  std::vector<std::string> out;
  for (const auto& row : Choices<E>::rows()) out.emplace_back(row.name);
  return out;
}

template <class E>
std::string choiceList() {
  return joinChoices(choiceNames<E>());
}

// The row named `name`, or null.
template <class E>
const auto* findChoice(std::string_view name) {
  for (const auto& row : Choices<E>::rows())
    if (row.name == name) return &row;
  return static_cast<decltype(&Choices<E>::rows()[0])>(nullptr);
}

// The row of `value` (every value has one).
template <class E>
const auto& choiceRow(E value) {
  for (const auto& row : Choices<E>::rows())
    if (row.value == value) return row;
  return Choices<E>::rows()[0];  // unreachable while every value has its row (tested)
}

template <class E>
std::string_view choiceName(E value) {
  return choiceRow(value).name;
}

// The value named `name`; otherwise an InputError naming `where` (an option, a JSON field) and
// the valid names.
template <class E>
E parseChoice(std::string_view name, const std::string& where) {
  if (const auto* row = findChoice<E>(name)) return row->value;
  throw InputError(where, 0,
                   "unknown " + std::string(Choices<E>::what) + " '" + std::string(name) +
                       "'; expected " + choiceList<E>());
}

// "name: help" lines for command-line help.
template <class E>
std::string choiceHelp(std::string_view indent = "  ") {
  std::string out;
  for (const auto& row : Choices<E>::rows()) {
    if (!out.empty()) out += '\n';
    out.append(indent).append(row.name).append(": ").append(row.help);
  }
  return out;
}

}  // namespace trajex::core
