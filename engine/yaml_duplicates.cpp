#include "engine/yaml_duplicates.h"

#include "engine/graph.h"
#include "engine/graph_loader.h"

#include <fmt/format.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace isoring::engine {

namespace {

struct TooDeep {
  YAML::Mark mark;
};

class DuplicateFinder : public YAML::EventHandler {
 public:
  struct Duplicate {
    YAML::Mark mark;
    std::string path;
    std::string key;
  };
  std::optional<Duplicate> found;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    node(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, nullptr);
    push(mark, Frame{false, true, {}, path(), ""});
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, nullptr);
    push(mark, Frame{true, true, {}, path(), ""});
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Frame {
    bool is_map;
    bool expect_key;
    std::set<std::string> keys;
    std::string path;  // key path of this collection
    std::string last_key;
  };

  std::string path() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (!f.is_map) return f.path;
    return f.path.empty() ? f.last_key : f.path + "." + f.last_key;
  }

  // Every node event passes here before a collection is pushed, so a map frame can tell keys from values.
  void node(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty() || !stack_.back().is_map) return;
    Frame& f = stack_.back();
    if (f.expect_key) {
      f.last_key = scalar ? *scalar : "?";
      if (scalar && !f.keys.insert(*scalar).second && !found)
        found = Duplicate{mark, f.path.empty() ? *scalar : f.path + "." + *scalar, *scalar};
      f.expect_key = false;
    } else {
      f.expect_key = true;
    }
  }

  // Thrown from inside the parse: yaml-cpp's own limit is far deeper, and its message ("bad file") names
  // no place.
  void push(const YAML::Mark& mark, Frame frame) {
    if (static_cast<int>(stack_.size()) >= kMaxGraphDepth) throw TooDeep{mark};
    stack_.push_back(std::move(frame));
  }

  std::vector<Frame> stack_;
};

}  // namespace

void check_duplicate_keys(const std::string& text, const std::string& file_name) {
  std::istringstream in(text);
  DuplicateFinder finder;
  try {
    // One document, as YAML::Load reads: on some invalid input (found by fuzzing: a run of commas)
    // yaml-cpp's parser keeps returning empty documents without consuming any input.
    YAML::Parser parser(in);
    parser.HandleNextDocument(finder);
  } catch (const YAML::Exception&) {
    return;  // the full parse reports syntax errors with their position
  } catch (const TooDeep& deep) {
    throw GraphError(
        SourceLocation{file_name, deep.mark.line + 1, deep.mark.column + 1}, "",
        fmt::format("the YAML is nested more than {} levels deep (a graph needs about six)", kMaxGraphDepth));
  }
  if (finder.found) {
    const auto& d = *finder.found;
    throw GraphError(SourceLocation{file_name, d.mark.line + 1, d.mark.column + 1}, d.path,
                     "duplicate key \"" + d.key + "\" (yaml would silently keep only the last one)");
  }
}

}  // namespace isoring::engine
