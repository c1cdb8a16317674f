#include "engine/param.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace isoring::engine {

std::string kind_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::integer:
      return "integer";
    case ParamKind::real:
      return "number";
    case ParamKind::boolean:
      return "boolean";
    case ParamKind::string:
      return "string";
    case ParamKind::choice:
      return "choice";
  }
  return "?";
}

std::string to_string(const ParamValue& value) {
  struct Visitor {
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return fmt::format("{}", v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return v; }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::range_text() const {
  if (kind == ParamKind::choice) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    return "one of [" + list + "]";
  }
  if (!min && !max) return "";
  std::string lo = min ? fmt::format("{}", *min) : "-inf";
  std::string hi = max ? fmt::format("{}", *max) : "inf";
  return fmt::format("{}{}, {}{}", (min && !min_exclusive) ? "[" : "(", lo, hi, max ? "]" : ")");
}

namespace {

bool parse_double(const std::string& text, double& out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

bool parse_int(const std::string& text, std::int64_t& out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end;
}

std::string check_range(const ParamSpec& spec, double v, const std::string& text) {
  bool low = spec.min && (spec.min_exclusive ? v <= *spec.min : v < *spec.min);
  bool high = spec.max && v > *spec.max;
  const char* what = spec.kind == ParamKind::integer ? "an integer" : "a number";
  if (low || high) return fmt::format("expected {} in {}, got {}", what, spec.range_text(), text);
  return "";
}

}  // namespace

std::variant<ParamValue, std::string> parse_param(const ParamSpec& spec, const std::string& text) {
  switch (spec.kind) {
    case ParamKind::integer: {
      std::int64_t v = 0;
      if (!parse_int(text, v)) return fmt::format("expected an integer, got \"{}\"", text);
      if (auto err = check_range(spec, static_cast<double>(v), text); !err.empty()) return err;
      return ParamValue{v};
    }
    case ParamKind::real: {
      double v = 0;
      if (!parse_double(text, v)) return fmt::format("expected a finite number, got \"{}\"", text);
      if (auto err = check_range(spec, v, text); !err.empty()) return err;
      return ParamValue{v};
    }
    case ParamKind::boolean:
      if (text == "true" || text == "yes" || text == "on") return ParamValue{true};
      if (text == "false" || text == "no" || text == "off") return ParamValue{false};
      return fmt::format("expected true or false, got \"{}\"", text);
    case ParamKind::string:
      return ParamValue{text};
    case ParamKind::choice:
      for (const auto& c : spec.choices)
        if (c == text) return ParamValue{text};
      return fmt::format("expected {}, got \"{}\"", spec.range_text(), text);
  }
  return std::string("unknown parameter kind");
}

const ParamValue& Params::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("node asked for undeclared param '" + name + "'");
  return it->second;
}

double Params::real(const std::string& name) const {
  const auto& v = get(name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
std::int64_t Params::integer(const std::string& name) const { return std::get<std::int64_t>(get(name)); }
bool Params::boolean(const std::string& name) const { return std::get<bool>(get(name)); }
const std::string& Params::string(const std::string& name) const { return std::get<std::string>(get(name)); }

}  // namespace isoring::engine
