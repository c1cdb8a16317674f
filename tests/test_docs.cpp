// The docs cannot rot: every graph file under graphs/ and every ```yaml block in docs/*.md loads (types,
// params and ports validated), and docs/nodes.md is what the registry renders.
//
// After changing a node type, regenerate docs/nodes.md with
//   ISORING_WRITE_NODES_MD=1 build/isoring_tests -tc="docs/nodes.md*"
#include "node_runner.h"

#include "engine/describe.h"
#include "engine/graph_loader.h"
#include "nodes/types.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace isoring;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// The files with extension `ext` under `dir`, sorted so that failures come in a stable order.
std::vector<fs::path> files_under(const fs::path& dir, const std::string& ext, bool recursive) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  auto take = [&](const fs::directory_entry& e) {
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  };
  if (recursive)
    for (const auto& e : fs::recursive_directory_iterator(dir)) take(e);
  else
    for (const auto& e : fs::directory_iterator(dir)) take(e);
  std::sort(out.begin(), out.end());
  return out;
}

struct FencedBlock {
  std::string language;  // the info string after the opening fence, e.g. "yaml"
  int fence_line = 0;    // 1-based line of the opening fence
  std::string text;      // the lines between the fences, with the fence's indentation removed
  bool closed = true;
};

// The ``` fenced code blocks of a Markdown text.
std::vector<FencedBlock> fenced_blocks(const std::string& markdown) {
  std::vector<FencedBlock> blocks;
  const std::vector<std::string> lines = split_lines(markdown);
  for (size_t i = 0; i < lines.size(); ++i) {
    const size_t indent = lines[i].find_first_not_of(' ');
    if (indent == std::string::npos || lines[i].compare(indent, 3, "```") != 0) continue;
    FencedBlock block;
    block.fence_line = static_cast<int>(i) + 1;
    block.language = lines[i].substr(indent + 3);
    block.language.erase(block.language.find_last_not_of(' ') + 1);
    block.closed = false;
    for (++i; i < lines.size(); ++i) {
      const size_t k = lines[i].find_first_not_of(' ');
      if (k != std::string::npos && lines[i].compare(k, 3, "```") == 0 &&
          lines[i].find_first_not_of("` ", k) == std::string::npos) {
        block.closed = true;
        break;
      }
      const size_t strip = std::min(indent, k == std::string::npos ? lines[i].size() : k);
      block.text += lines[i].substr(strip) + "\n";
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

// Whether `isoring` itself has this node type. The test binary's global registry also has the example
// node of examples/scale_node.cpp, which is compiled into the tests only (the tests' fake types are in
// registries of their own).
bool in_isoring_binary(const std::string& type_name) { return type_name != "scale"; }

// What `isoring nodes --markdown` prints: the reference of the registry without the example type.
std::string isoring_reference_markdown() {
  const engine::Registry& global = engine::Registry::global();
  engine::Registry registry;
  for (const auto& name : global.names())
    if (in_isoring_binary(name)) registry.add(*global.find(name));
  return engine::node_reference_markdown(registry);
}

}  // namespace

TEST_CASE("graph files: every *.yaml under graphs/ loads, and is named after its file") {
  const fs::path root = testing::source_dir();
  const std::vector<fs::path> files = files_under(root / "graphs", ".yaml", /*recursive=*/true);
  CHECK_MESSAGE(files.size() >= 2, "expected graphs/paper.yaml and graphs/features.yaml at least");
  for (const auto& file : files) {
    const std::string relative = fs::relative(file, root).string();
    CAPTURE(relative);
    try {
      const engine::Graph graph = engine::load_graph_file(file.string());
      CHECK_MESSAGE(graph.name == file.stem().string(),
                    (relative + ": `graph: " + graph.name + "` should be the file's stem, " + file.stem().string()));
    } catch (const engine::GraphError& e) {
      FAIL_CHECK(e.what());
    }
  }
}

// Each ablation is graphs/paper.yaml with one change, so that a change to the paper graph cannot leave
// the ablations behind: it loads to the same nodes, params and inputs as the paper graph with these
// overrides, less the nodes it drops and with the inputs it rewires. (thesis.yaml differs in many places
// on purpose.)
TEST_CASE("graph files: each ablation is graphs/paper.yaml with one change") {
  struct Ablation {
    std::string stem;
    std::vector<std::string> overrides;
    std::set<std::string> dropped_nodes = {};
    std::map<std::string, std::string> rewired = {};  // an input as paper.yaml has it -> as the ablation has it
    std::set<std::string> dropped_vars = {};
  };
  const fs::path root = testing::source_dir();
  const std::set<std::string> wide_radius = {"desc_w_src", "desc_w_tgt", "feat_w_src", "feat_w_tgt", "affinity_w",
                                             "spectral_w", "match_w",    "refine_w",   "starts_w",   "all_starts"};
  const std::vector<Ablation> ablations = {
      // The change applies to both feature radii's chains (the _w nodes are the wide radius's).
      {"linear",
       {"desc_src.spacing=linear", "desc_tgt.spacing=linear", "desc_w_src.spacing=linear",
        "desc_w_tgt.spacing=linear"}},
      {"first_order", {"affinity.order=first", "affinity_w.order=first"}},
      {"second_order", {"affinity.order=second", "affinity_w.order=second"}},
      {"greedy", {"match.method=greedy", "match.refine=none", "match_w.method=greedy", "match_w.refine=none"}},
      {"exact", {"geo_src.method=exact", "geo_tgt.method=exact"}},
      {"dijkstra", {"geo_src.method=dijkstra", "geo_tgt.method=dijkstra"}},
      {"partial",
       {"desc_src.area=partial", "desc_tgt.area=partial", "desc_w_src.area=partial", "desc_w_tgt.area=partial"}},
      {"all_pairs", {"geo_src.mode=all_pairs", "geo_tgt.mode=all_pairs", "geo_src.centres=all", "geo_tgt.centres=all"}},
      // The refine nodes and the alternatives nodes that pair their maps with the matchers' go.
      {"no_refine",
       {},
       {"refine", "starts", "refine_w", "starts_w"},
       {{"first=starts.hypotheses", "first=match.hypotheses"},
        {"second=starts_w.hypotheses", "second=match_w.hypotheses"}}},
      // The wide radius's nodes go; the vicinities reach the one radius.
      {"one_radius",
       {"radius=0.05", "geo_src.radius=0.05", "geo_tgt.radius=0.05"},
       wide_radius,
       {{"hypotheses=all_starts.hypotheses", "hypotheses=starts.hypotheses"}},
       {"radius_wide"}},
  };
  auto inputs_of = [](const engine::Graph& g, const engine::GraphNode& node) {
    std::vector<std::string> out;
    for (const auto& in : node.inputs) out.push_back(in.port + "=" + g.nodes[in.producer].id + "." + in.producer_port);
    return out;
  };
  for (const Ablation& a : ablations) {
    const std::string relative = "graphs/ablations/" + a.stem + ".yaml";
    CAPTURE(relative);
    const engine::Graph paper = engine::load_graph_file((root / "graphs" / "paper.yaml").string(), a.overrides);
    const engine::Graph ablation = engine::load_graph_file((root / relative).string());
    auto vars = paper.vars;
    for (const auto& name : a.dropped_vars) vars.erase(name);
    CHECK_MESSAGE(ablation.vars == vars, (relative + ": the vars differ from graphs/paper.yaml's"));
    for (const auto& node : paper.nodes) {
      const int k = ablation.index_of(node.id);
      if (a.dropped_nodes.count(node.id)) {
        CHECK_MESSAGE(k < 0, (relative + ": still has the node " + node.id));
        continue;
      }
      if (k < 0) {
        FAIL_CHECK((relative + ": has no node " + node.id + ", unlike graphs/paper.yaml"));
        continue;
      }
      const engine::GraphNode& other = ablation.nodes[k];
      const std::string where = relative + ": node " + node.id;
      CHECK_MESSAGE(other.type == node.type, (where + " has another type than in graphs/paper.yaml"));
      for (const auto& param : node.params.all()) {
        const std::string& name = param.first;
        const engine::ParamValue& value = param.second;
        const bool same = other.params.has(name) && other.params.all().at(name) == value;
        CHECK_MESSAGE(same, (where + ": param " + name + " is not graphs/paper.yaml's " + engine::to_string(value) +
                             " (with " + std::to_string(a.overrides.size()) + " overrides for this ablation)"));
      }
      std::vector<std::string> want = inputs_of(paper, node);
      for (auto& in : want)
        if (auto it = a.rewired.find(in); it != a.rewired.end()) in = it->second;
      CHECK_MESSAGE(inputs_of(ablation, other) == want, (where + ": its inputs differ from graphs/paper.yaml's"));
    }
    CHECK_MESSAGE(ablation.nodes.size() == paper.nodes.size() - a.dropped_nodes.size(),
                  (relative + ": has nodes that graphs/paper.yaml lacks"));
  }
}

TEST_CASE("docs: every ```yaml block in docs/*.md is a complete graph file") {
  const fs::path root = testing::source_dir();
  int yaml_blocks = 0;
  for (const auto& file : files_under(root / "docs", ".md", /*recursive=*/false)) {
    const std::string relative = fs::relative(file, root).string();
    for (const auto& block : fenced_blocks(read_text(file))) {
      const std::string where = relative + ":" + std::to_string(block.fence_line);
      CHECK_MESSAGE(block.closed, (where + ": this ``` block is never closed"));
      if (block.language != "yaml") continue;
      ++yaml_blocks;
      // Blank lines in front, so that the loader's line numbers are the Markdown file's.
      const std::string text = std::string(static_cast<size_t>(block.fence_line), '\n') + block.text;
      try {
        engine::load_graph_text(text, relative);
      } catch (const engine::GraphError& e) {
        FAIL_CHECK((where + ": the ```yaml block is not a valid graph (use ```text for fragments): " + e.what()));
      }
    }
  }
  CHECK_MESSAGE(yaml_blocks > 0, "no ```yaml block found in docs/*.md");
}

TEST_CASE("docs/nodes.md is what `isoring nodes --markdown` prints") {
  const fs::path path = testing::source_dir() / "docs" / "nodes.md";
  const std::string expected = isoring_reference_markdown();
  if (const char* write = std::getenv("ISORING_WRITE_NODES_MD"); write && std::string(write) != "0") {
    std::ofstream(path, std::ios::binary) << expected;
    MESSAGE(("wrote " + path.string()));
  }
  const std::string actual = fs::exists(path) ? read_text(path) : std::string();
  if (actual == expected) return;
  const std::vector<std::string> want = split_lines(expected), have = split_lines(actual);
  size_t line = 0;
  while (line < want.size() && line < have.size() && want[line] == have[line]) ++line;
  const std::string message = "docs/nodes.md:" + std::to_string(line + 1) + ": differs from the registry; expected \"" +
                              (line < want.size() ? want[line] : "<end of file>") + "\", found \"" +
                              (line < have.size() ? have[line] : "<end of file>") +
                              "\". Regenerate it: ISORING_WRITE_NODES_MD=1 isoring_tests -tc=\"docs/nodes.md*\"";
  FAIL_CHECK(message);
}

// The node test shown in docs/adding-a-node.md, so that the example there compiles and passes.
TEST_CASE("docs/adding-a-node.md: the scale node multiplies coordinates and keeps the faces") {
  auto run = isoring::testing::run_snippet(R"(
  src:    {type: load, params: {path: "builtin:creature"}}
  scaled: {type: scale, in: {mesh: src.mesh}, params: {factor: 2}}
)");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  auto src = run.output<isoring::Mesh>("src", "mesh");
  auto out = run.output<isoring::Mesh>("scaled", "mesh");
  REQUIRE(out);
  CHECK(out->surface.faces == src->surface.faces);
  CHECK(out->surface.positions[7].x() == doctest::Approx(2 * src->surface.positions[7].x()));
  CHECK(out->surface.area == doctest::Approx(4 * src->surface.area));  // areas grow by factor^2

  // factor must be > 0: the graph is refused before anything runs.
  CHECK_THROWS_AS(isoring::testing::run_snippet("  src: {type: load}\n"
                                                "  s: {type: scale, in: {mesh: src.mesh}, params: {factor: 0}}\n"),
                  isoring::engine::GraphError);
}

// The benchmark protocol lives beside the repository (../shared/BENCHMARK.md), not in it: a bare
// "BENCHMARK.md" would send a reader looking for a file the repository does not have.
TEST_CASE("docs and scripts name the benchmark protocol where it is, ../shared/BENCHMARK.md") {
  std::vector<fs::path> files = {isoring::testing::source_dir() / "README.md"};
  for (const char* folder : {"docs", "scripts"})
    for (const auto& f : fs::directory_iterator(isoring::testing::source_dir() / folder))
      if (f.is_regular_file()) files.push_back(f.path());
  for (const auto& file : files) {
    const std::string text = read_text(file);
    for (size_t at = text.find("BENCHMARK.md"); at != std::string::npos; at = text.find("BENCHMARK.md", at + 1)) {
      CAPTURE(file.string());
      CHECK(text.compare(at < 10 ? 0 : at - 10, 10, "../shared/") == 0);
    }
  }
}

TEST_CASE("no test case name holds a semicolon, which ctest's test discovery cuts the name at") {
  // A name cut there matches no test case, so ctest would run nothing for it and report a pass.
  for (const auto& f : fs::directory_iterator(testing::source_dir() / "tests")) {
    if (f.path().extension() != ".cpp") continue;
    std::ifstream in(f.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (size_t at = text.find("TEST_CASE("); at != std::string::npos; at = text.find("TEST_CASE(", at + 1)) {
      if (at > 0 && text[at - 1] != '\n') continue;  // a test case starts a line (this test's own strings do not)
      // The name: the adjacent string literals after the parenthesis.
      std::string name;
      size_t k = at + 10;
      while (true) {
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size() || text[k] != '"') break;
        const size_t end = text.find('"', k + 1);
        name += text.substr(k + 1, end - k - 1);
        k = end + 1;
      }
      CHECK_MESSAGE(name.find(';') == std::string::npos,
                    f.path().filename().string() << ": the test case \"" << name << "\" has a semicolon in its name");
    }
  }
}
