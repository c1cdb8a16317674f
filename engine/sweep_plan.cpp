#include "engine/sweep_plan.h"

#include "engine/graph_loader.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace isoring::engine {

namespace {

const char* kCommandLine = "command line";
constexpr std::uintmax_t kMaxPairsFileBytes = 64 << 20;

SourceLocation at(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

// Shortest text that reads back as the same number, without float noise such as 0.30000000000000004.
std::string number_text(double x) { return fmt::format("{:.10g}", x); }

double number(const YAML::Node& n, const std::string& file, const std::string& path) {
  double x = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, x) || !std::isfinite(x))
    throw GraphError(at(n, file), path, "expected a number");
  return x;
}

std::vector<std::string> values_of(const YAML::Node& n, const std::string& file, const std::string& path) {
  std::vector<std::string> out;
  if (n.IsSequence()) {
    for (const auto& v : n) {
      if (!v.IsScalar()) throw GraphError(at(v, file), path, "a sweep list holds scalar values");
      out.push_back(v.Scalar());
    }
  } else if (n.IsMap()) {
    if (n.size() != 1)
      throw GraphError(at(n, file), path, "a range is one of {linspace: [a, b, n]} or {logspace: [a, b, n]}");
    const std::string kind = n.begin()->first.Scalar();
    const YAML::Node args = n.begin()->second;
    if (kind != "linspace" && kind != "logspace")
      throw GraphError(at(n.begin()->first, file), path + "." + kind,
                       fmt::format("unknown range \"{}\"; expected linspace or logspace", kind));
    if (!args.IsSequence() || args.size() != 3)
      throw GraphError(at(args, file), path + "." + kind, "expected [first, last, count]");
    const double a = number(args[0], file, path + "." + kind), b = number(args[1], file, path + "." + kind);
    const double count = number(args[2], file, path + "." + kind);
    if (count < 1 || count > 10000 || count != std::floor(count))
      throw GraphError(at(args[2], file), path + "." + kind, "the count is a whole number from 1 to 10000");
    const int m = static_cast<int>(count);
    for (int i = 0; i < m; ++i) {
      const double t = m == 1 ? 0.0 : static_cast<double>(i) / (m - 1);
      const double x = a + (b - a) * t;
      out.push_back(number_text(kind == "logspace" ? std::pow(10.0, x) : x));
    }
  } else if (n.IsScalar()) {
    out.push_back(n.Scalar());
  } else {
    throw GraphError(at(n, file), path, "expected a list of values or a range");
  }
  if (out.empty()) throw GraphError(at(n, file), path, "an axis needs at least one value");
  return out;
}

SweepAxis value_axis(const std::string& name, const YAML::Node& n, const std::string& file) {
  SweepAxis axis;
  axis.name = name;
  axis.where = at(n, file);
  // "a,b" sets a and b to the same value: both halves of the graph, say.
  std::vector<std::string> keys;
  for (size_t start = 0;;) {
    const size_t comma = name.find(',', start);
    keys.push_back(name.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (const auto& k : keys)
    if (k.empty()) throw GraphError(axis.where, "sweep." + name, "an empty name in a comma-separated axis");
  for (const auto& v : values_of(n, file, "sweep." + name)) {
    axis.labels.push_back(v);
    std::vector<std::string> settings;
    for (const auto& k : keys) settings.push_back(k + "=" + v);
    axis.settings.push_back(std::move(settings));
  }
  return axis;
}

// {a} and {b} are the pair's names, {dir} the pairs file's folder (or the `dir` given).
std::string fill(std::string t, const std::string& a, const std::string& b, const std::string& dir) {
  for (const auto& [k, v] : {std::pair{"{a}", a}, {"{b}", b}, {"{dir}", dir}})
    for (size_t p = t.find(k); p != std::string::npos; p = t.find(k, p + v.size())) t.replace(p, std::strlen(k), v);
  return t;
}

// The TOSCA protocol's layout (../shared/data/tosca5k): meshes beside the list, .vts maps in corres/.
const std::vector<std::pair<std::string, std::string>> kPairTemplates = {
    {"source", "{dir}/{a}.off"},
    {"target", "{dir}/{b}.off"},
    {"truth", "vts:{dir}/corres/{a}.vts,{dir}/corres/{b}.vts"},
    {"truth_sym", "vts:{dir}/corres/{a}.vts,{dir}/corres/{b}.sym.vts"},
};

SweepAxis pairs_axis(const YAML::Node& n, const std::string& file) {
  SweepAxis axis;
  axis.name = "pairs";
  axis.where = at(n, file);
  std::string list, dir;
  auto templates = kPairTemplates;
  if (n.IsScalar()) {
    list = n.Scalar();
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!it->second.IsScalar()) throw GraphError(at(it->second, file), "sweep.pairs." + key, "expected a string");
      if (key == "file" || key == "dir") {
        (key == "file" ? list : dir) = it->second.Scalar();
        continue;
      }
      bool replaced = false;
      for (auto& [var, t] : templates)
        if (var == key) t = it->second.Scalar(), replaced = true;
      if (!replaced) templates.emplace_back(key, it->second.Scalar());
    }
    if (list.empty()) throw GraphError(axis.where, "sweep.pairs", "missing key \"file\" (the pairs list)");
  } else {
    throw GraphError(axis.where, "sweep.pairs", "expected a pairs file, or {file: F, VAR: TEMPLATE, ...}");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(list, ec))
    throw GraphError(axis.where, "sweep.pairs", fmt::format("cannot read the pairs file \"{}\": not a file", list));
  if (std::filesystem::file_size(list, ec) > kMaxPairsFileBytes)
    throw GraphError(axis.where, "sweep.pairs", fmt::format("the pairs file \"{}\" is over 64 MiB", list));
  std::ifstream in(list);
  if (!in) throw GraphError(axis.where, "sweep.pairs", fmt::format("cannot read the pairs file \"{}\"", list));
  if (dir.empty()) dir = std::filesystem::path(list).parent_path().string();
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string a, b, extra;
    if (!(words >> a)) continue;
    if (!(words >> b) || (words >> extra))
      throw GraphError(SourceLocation{list, line_no, 1}, "", "a pairs line is two mesh names: SOURCE TARGET");
    std::vector<std::string> settings;
    for (const auto& [var, t] : templates) settings.push_back(var + "=" + fill(t, a, b, dir.empty() ? "." : dir));
    axis.labels.push_back(a + "->" + b);
    axis.settings.push_back(std::move(settings));
  }
  if (axis.labels.empty()) throw GraphError(SourceLocation{list, 0, 0}, "", "the pairs file lists no pairs");
  return axis;
}

SweepAxis axis_from(const std::string& name, const YAML::Node& n, const std::string& file) {
  return name == "pairs" ? pairs_axis(n, file) : value_axis(name, n, file);
}

// "nodes.x.params.p", "nodes.x.p" and "x.p" name the same thing.
std::string canonical_key(std::string key) {
  if (key.rfind("nodes.", 0) == 0) key = key.substr(6);
  if (auto p = key.find(".params."); p != std::string::npos) key.erase(p, 7);
  return key;
}

}  // namespace

std::vector<std::string> expand_values(const std::string& yaml_text, const std::string& axis) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw GraphError(SourceLocation{kCommandLine, 0, 0}, axis, "invalid YAML value: " + e.msg);
  }
  return values_of(n, kCommandLine, axis);
}

SweepPlan plan_sweep(const std::string& file, const std::vector<std::string>& arguments, const Registry& registry,
                     size_t max_points) {
  return plan_sweep_text(read_graph_file(file), file, arguments, registry, max_points);
}

SweepPlan plan_sweep_text(const std::string& text, const std::string& file, const std::vector<std::string>& arguments,
                          const Registry& registry, size_t max_points) {
  // The whole file is checked first (keys, duplicates, types) by loading its base graph.
  load_graph_text(text, file, {}, registry);
  SweepPlan plan;
  plan.file = file;
  plan.text = text;
  const YAML::Node root = YAML::Load(text);
  if (const YAML::Node sweep = root["sweep"]; sweep && !sweep.IsNull()) {
    if (!sweep.IsMap()) throw GraphError(at(sweep, file), "sweep", "expected a mapping of axis: values");
    for (auto it = sweep.begin(); it != sweep.end(); ++it)
      plan.axes.push_back(axis_from(it->first.Scalar(), it->second, file));
  }

  for (const auto& arg : arguments) {
    const size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
      throw GraphError(SourceLocation{kCommandLine, 0, 0}, arg,
                       "an argument is NAME=VALUE, NAME=[a, b, ...] or pairs=FILE");
    const std::string name = arg.substr(0, eq), value = arg.substr(eq + 1);
    auto same = [&](const SweepAxis& a) { return canonical_key(a.name) == canonical_key(name); };
    std::erase_if(plan.axes, same);
    const bool is_axis = name == "pairs" || (!value.empty() && (value[0] == '[' || value[0] == '{'));
    if (!is_axis) {
      // A pinned value; "a,b=v" pins both.
      for (size_t start = 0;;) {
        const size_t comma = name.find(',', start);
        plan.base_overrides.push_back(name.substr(start, comma - start) + "=" + value);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      continue;
    }
    YAML::Node n;
    try {
      n = name == "pairs" && value[0] != '{' ? YAML::Node(value) : YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw GraphError(SourceLocation{kCommandLine, 0, 0}, name, "invalid YAML value: " + e.msg);
    }
    plan.axes.push_back(axis_from(name, n, kCommandLine));
  }

  // The pinned values alone, then each axis alone, so a bad name or value is reported where the axis
  // is written, also when the value is a var's that is used further up the file.
  load_graph_text(text, file, plan.base_overrides, registry);
  for (const auto& a : plan.axes)
    for (size_t v = 0; v < a.settings.size(); ++v) {
      std::vector<std::string> overrides = plan.base_overrides;
      overrides.insert(overrides.end(), a.settings[v].begin(), a.settings[v].end());
      try {
        load_graph_text(text, file, overrides, registry);
      } catch (const GraphError& e) {
        std::string message = e.message();
        // The loader takes an axis's value for a command-line override; here it is the axis's.
        if (const size_t note = message.find(" (var ");
            note != std::string::npos && message.find("was set on the command line)", note) != std::string::npos)
          message.erase(note, message.find(')', note) + 1 - note);
        std::string used_at;
        if (e.where().file != kCommandLine && e.where().line > 0)
          used_at = fmt::format(" (used at {}:{}:{})", e.where().file, e.where().line, e.where().column);
        throw GraphError(a.where, "sweep." + a.name,
                         fmt::format("value {}: {}: {}{}", a.labels[v], e.key_path(), message, used_at));
      }
    }

  size_t total = 1;
  for (const auto& a : plan.axes) {
    total *= a.settings.size();
    if (total > max_points)
      throw GraphError(a.where, "sweep." + a.name,
                       fmt::format("the sweep has over {} points; split it into several sweeps", max_points));
  }

  // The cartesian product, the last axis varying fastest.
  std::vector<size_t> digit(plan.axes.size(), 0);
  for (size_t p = 0; p < total; ++p) {
    SweepPoint point;
    point.index = static_cast<int>(p);
    point.overrides = plan.base_overrides;
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      const auto& axis = plan.axes[a];
      for (const auto& s : axis.settings[digit[a]]) point.overrides.push_back(s);
      point.values.emplace_back(axis.name, axis.labels[digit[a]]);
      point.id += (point.id.empty() ? "" : ";") + axis.name + "=" + axis.labels[digit[a]];
    }
    try {
      point.graph = load_graph_text(text, file, point.overrides, registry);
    } catch (const GraphError& e) {
      std::string which = point.id.empty() ? "the sweep" : "sweep point " + point.id;
      throw GraphError(e.where(), e.key_path(), which + ": " + e.message());
    }
    plan.points.push_back(std::move(point));
    for (size_t a = plan.axes.size(); a-- > 0;) {
      if (++digit[a] < plan.axes[a].settings.size()) break;
      digit[a] = 0;
    }
  }
  return plan;
}

}  // namespace isoring::engine
