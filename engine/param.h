// Node parameters: declared by name with a kind, a default, a range or choices and a one-line doc,
// so the registry can list them and `key=value` overrides can set them.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace isoring::engine {

enum class ParamKind { integer, real, boolean, string, choice };

std::string kind_name(ParamKind kind);

using ParamValue = std::variant<std::int64_t, double, bool, std::string>;

std::string to_string(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::real;
  ParamValue default_value;
  std::optional<double> min;  // inclusive unless min_exclusive
  std::optional<double> max;  // inclusive
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for ParamKind::choice
  std::string doc;
  // A string param that names a file the node writes in the run folder; the loader refuses names that
  // would overwrite the run's own files or another export. Written only while the boolean param
  // `written_if` (when set) is true.
  bool output_file = false;
  std::string written_if;
  // For a param that names input files: a cheap look at the file system (does the file exist, does
  // the spec parse), run on every point before any node does. Returns the problem, or "".
  std::function<std::string(const std::string& value)> check_input;

  // Text such as "(0, 1]" or "one of [first, second, double]", empty when unconstrained.
  std::string range_text() const;
};

// Parses `text` as this param's kind and checks its range; on failure returns the message.
// Strings are taken verbatim; reals accept integers.
std::variant<ParamValue, std::string> parse_param(const ParamSpec& spec, const std::string& text);

// Resolved parameters of one node: every declared param has a value.
class Params {
 public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  double real(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;  // also for choices
  // A choice param as the enum the code switches on, one case per choice:
  //   p.choice<Spacing>("spacing", {{"exponential", Spacing::exponential}, {"linear", Spacing::linear}})
  // A value with no case (a choice added to the spec and not to the code) throws std::logic_error
  // naming it, where a comparison with one string would have fallen silently to its else branch.
  template <class E>
  E choice(const std::string& name, std::initializer_list<std::pair<const char*, E>> cases) const {
    const std::string& value = string(name);
    for (const auto& [text, e] : cases)
      if (value == text) return e;
    throw std::logic_error("param " + name + " = \"" + value + "\" is a choice the node's code has no case for");
  }
  const std::map<std::string, ParamValue>& all() const { return values_; }

 private:
  const ParamValue& get(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace isoring::engine
