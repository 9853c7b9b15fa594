// A typed machine state as the flat numbers of a checkpoint, and back.
//
// A state struct lists its fields once, in `template <class Archive> void
// visit(Archive& ar)`: ar(name, field) per double, int or bool field.  The
// numbers are the fields in that order (bool 1 or 0, int exactly), and their
// count is the number of fields, so save() and load() cannot disagree.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace augur::machine {

struct NumbersWriter {
  std::vector<double> numbers;
  void operator()(const char*, double x) { numbers.push_back(x); }
  void operator()(const char*, int x) { numbers.push_back(static_cast<double>(x)); }
  void operator()(const char*, bool x) { numbers.push_back(x ? 1.0 : 0.0); }
};

struct NumbersReader {
  const std::vector<double>& numbers;
  std::size_t next = 0;
  void operator()(const char*, double& x) { x = numbers[next++]; }
  void operator()(const char*, int& x) { x = static_cast<int>(numbers[next++]); }
  void operator()(const char*, bool& x) { x = numbers[next++] != 0; }
};

struct FieldCounter {
  std::size_t fields = 0;
  template <class T>
  void operator()(const char*, const T&) { ++fields; }
};

// the number of fields a state struct visits
template <class S>
std::size_t field_count() {
  S s{};
  FieldCounter c;
  s.visit(c);
  return c.fields;
}

template <class S>
std::vector<double> to_numbers(S s) {  // by value: visit() takes the fields mutable
  NumbersWriter w;
  s.visit(w);
  return w.numbers;
}

// Fills s from numbers; s gives the shape (a state whose fields depend on its contents, as
// ShaftTrainState with one state per part).  `what` names the state in the message of a wrong
// count: "drive-train state: expected 15 numbers, got 14"
template <class S>
void read_numbers(S& s, const std::vector<double>& v, const char* what) {
  FieldCounter c;
  s.visit(c);
  if (v.size() != c.fields)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(c.fields) + " numbers, got " +
                                std::to_string(v.size()));
  NumbersReader r{v};
  s.visit(r);
}

// A state of the default shape from numbers.
template <class S>
S from_numbers(const std::vector<double>& v, const char* what) {
  S s{};
  read_numbers(s, v, what);
  return s;
}

}  // namespace augur::machine
