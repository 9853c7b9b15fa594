#include "app/strict_yaml.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

namespace augur::app {

namespace {

struct Found {
  std::string message;
};

// Follows the parse events with a stack of open mappings and sequences: each
// mapping remembers its keys (and their lines), each sequence its index, so a
// repeated key is named by its path (materials[0].density_kg_m3).
class StrictHandler : public YAML::EventHandler {
 public:
  explicit StrictHandler(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ == 2) second_line_ = mark.line + 1;
    stalled_ = documents_ > 1 && mark.pos <= last_pos_;
    last_pos_ = mark.pos;
  }
  // yaml-cpp 0.7 returns empty documents without end on some bad input (",<2", found by fuzz_scenario)
  bool stalled() const { return stalled_; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, "", true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, "*", false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    leaf(mark, value, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Level {
    bool map;
    bool want_key = true;       // map: the next node is a key
    std::size_t index = 0;      // sequence: index of the next item
    std::string key;            // map: the key of the value being read ("?" for a complex key)
    std::map<std::string, int> lines;  // map: line of each scalar key
  };

  // a second document counts once it holds something
  void in_document(const YAML::Mark& mark, bool null) {
    if (documents_ >= 2 && !(null && stack_.empty()))
      throw Found{file_ + ":" + std::to_string(second_line_ ? second_line_ : mark.line + 1) +
                  ": a second YAML document (after '---'); a scenario is one document: remove the '---' line and "
                  "what follows it, or merge it into the first"};
  }

  // a scalar, alias or null: a key of the enclosing map, or a value
  void leaf(const YAML::Mark& mark, const std::string& text, bool null) {
    in_document(mark, null);
    if (!stack_.empty() && stack_.back().map && stack_.back().want_key) {
      Level& m = stack_.back();
      const int line = mark.line + 1;
      if (!null && text != "*") {
        const auto [at, fresh] = m.lines.emplace(text, line);
        if (!fresh)
          throw Found{file_ + ":" + std::to_string(line) + ": " + path(text) + ": duplicate key (first given at line " +
                      std::to_string(at->second) + "; YAML would silently keep only that one); remove one of them"};
      }
      m.key.assign(null ? std::string_view("~") : std::string_view(text));
      m.want_key = false;
      return;
    }
    value_done();
  }

  void open(const YAML::Mark& mark, bool map) {
    in_document(mark, false);
    bool as_key = false;
    if (!stack_.empty() && stack_.back().map && stack_.back().want_key) {
      stack_.back().key.assign(1, '?');  // a mapping or sequence used as a key: not compared
      as_key = true;
    }
    stack_.push_back(Level{map, true, 0, {}, {}});
    key_of_.push_back(as_key);
  }
  void close() {
    stack_.pop_back();
    const bool as_key = key_of_.back();
    key_of_.pop_back();
    if (as_key)
      stack_.back().want_key = false;
    else
      value_done();
  }

  // a complete value: the enclosing map wants a key next, the sequence its next item
  void value_done() {
    if (stack_.empty()) return;
    Level& l = stack_.back();
    if (l.map)
      l.want_key = true;
    else
      ++l.index;
  }

  // key path of `key` in the innermost open map: materials[0].name
  std::string path(const std::string& key) const {
    std::string p;
    for (std::size_t k = 0; k + 1 < stack_.size(); ++k) {
      const Level& l = stack_[k];
      if (l.map)
        p.append(p.empty() ? "" : ".").append(l.key);
      else
        p.append("[").append(std::to_string(l.index)).append("]");
    }
    return p.append(p.empty() ? "" : ".").append(key);
  }

  std::string file_;
  int documents_ = 0, second_line_ = 0, last_pos_ = -1;
  bool stalled_ = false;
  std::vector<Level> stack_;
  std::vector<bool> key_of_;  // per open level: it is a key of its parent map
};

std::string size_message(const std::string& file, std::uintmax_t bytes) {
  std::ostringstream m;
  m << file << ": " << bytes << " bytes; a scenario is at most " << (kMaxScenarioBytes >> 10)
    << " kB (the shipped ones are under 10 kB): check that this is the scenario file";
  return m.str();
}

}  // namespace

std::optional<std::string> strict_yaml_error(const std::string& text, const std::string& file) {
  if (text.size() > kMaxScenarioBytes) return size_message(file, text.size());
  std::istringstream in(text);
  StrictHandler h(file);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(h) && !h.stalled()) {
    }
  } catch (const Found& f) {
    return f.message;
  } catch (const YAML::Exception&) {
    // not valid YAML: the loader's parse reports it with its line
  }
  return std::nullopt;
}

std::optional<std::string> scenario_file_error(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxScenarioBytes) return size_message(path, bytes);
  return std::nullopt;
}

}  // namespace augur::app
