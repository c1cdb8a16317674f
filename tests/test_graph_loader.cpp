// Every refusal of the graph loader, with its message and position: users fix graphs from these.
#include "engine/graph_loader.h"
#include "engine/suggest.h"

#include <doctest/doctest.h>

#include <string>

using namespace isoring::engine;

namespace {

// The loader's message for `text`, or "" when it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_graph_text(text, "g.yaml", overrides);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(graph: good
vars:
  source: builtin:creature
  radius: 0.08
nodes:
  src: {type: load, params: {path: "${source}"}}
  geo: {type: geodesic, in: {mesh: src.mesh}, params: {radius: "${radius}"}}
  desc: {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: "${radius}", rings: 3}}
)";

}  // namespace

TEST_CASE("a good graph loads with vars substituted and defaults filled in") {
  Graph g = load_graph_text(kGood, "g.yaml");
  CHECK(g.name == "good");
  REQUIRE(g.nodes.size() == 3);
  CHECK(g.nodes[0].id == "src");
  CHECK(g.nodes[0].params.string("path") == "builtin:creature");
  CHECK(g.nodes[2].params.real("radius") == doctest::Approx(0.08));
  CHECK(g.nodes[2].params.integer("rings") == 3);
  CHECK(g.nodes[2].params.string("spacing") == "exponential");  // the default
}

TEST_CASE("overrides set vars and node params, unknown ones are refused with a hint") {
  Graph g = load_graph_text(kGood, "g.yaml", {"radius=0.06", "desc.rings=5", "nodes.desc.spacing=linear"});
  CHECK(g.nodes[1].params.real("radius") == doctest::Approx(0.06));
  CHECK(g.nodes[2].params.integer("rings") == 5);
  CHECK(g.nodes[2].params.string("spacing") == "linear");
  CHECK(error_of(kGood, {"radus=0.06"}).find("unknown var \"radus\" (did you mean \"radius\"?)") != std::string::npos);
  CHECK(error_of(kGood, {"desc.rigns=2"}).find("did you mean \"rings\"") != std::string::npos);
  CHECK(error_of(kGood, {"dsc.rings=2"}).find("unknown node \"dsc\" (did you mean \"desc\"?)") != std::string::npos);
  CHECK(error_of(kGood, {"radius"}).find("NAME=VALUE") != std::string::npos);
  CHECK(error_of(kGood, {"desc.rings=0"}).find("command line: error: nodes.desc.params.rings") != std::string::npos);
}

TEST_CASE("unknown keys, types, params and ports name the place and suggest the close name") {
  std::string e = error_of("nodes:\n  src: {type: lod}\n");
  CHECK(e ==
        "g.yaml:2:15: error: nodes.src.type: unknown node type \"lod\" (did you mean \"load\"?); "
        "`isoring nodes` lists them");
  e = error_of("nodes:\n  src: {type: load, params: {pth: x}}\n");
  CHECK(e.find("g.yaml:2:30: error: nodes.src.params.pth: unknown param \"pth\" of node type load (did you mean "
               "\"path\"?)") == 0);
  e = error_of("nodse:\n  src: {type: load}\n");
  CHECK(e.find("g.yaml:1:1: error: nodse: unknown key \"nodse\" (did you mean \"nodes\"?)") == 0);
  e = error_of("nodes:\n  src: {type: load, parms: {}}\n");
  CHECK(e.find("nodes.src.parms: unknown key \"parms\" (did you mean \"params\"?)") != std::string::npos);
  e = error_of("nodes:\n  src: {type: load}\n  geo: {type: geodesic, in: {msh: src.mesh}}\n");
  CHECK(e.find("nodes.geo.in.msh: node type geodesic has no input port \"msh\" (did you mean \"mesh\"?)") !=
        std::string::npos);
}

TEST_CASE("bad values are refused with the expected kind and range") {
  auto graph = [](const std::string& rings, const std::string& extra = "") {
    return "nodes:\n  src: {type: load}\n  geo: {type: geodesic, in: {mesh: src.mesh}}\n"
           "  d: {type: descriptor, in: {geodesics: geo.geodesics}, params: {rings: " +
           rings + extra + "}}\n";
  };
  CHECK(error_of(graph("0")).find("g.yaml:4:73: error: nodes.d.params.rings: expected an integer in [1, 64], got 0") ==
        0);
  CHECK(error_of(graph("many")).find("expected an integer, got \"many\"") != std::string::npos);
  CHECK(error_of(graph("[1, 2]")).find("nodes.d.params.rings: expected a scalar value, got a list") !=
        std::string::npos);
  CHECK(error_of(graph("3", ", radius: -1")).find("nodes.d.params.radius: expected a number in (0, inf), got -1") !=
        std::string::npos);
  CHECK(error_of(graph("3", ", spacing: linaer"))
            .find("expected one of [exponential, linear], got \"linaer\" (did you mean \"linear\"?)") !=
        std::string::npos);
  CHECK(error_of(graph("3", ", radius: nan")).find("expected a finite number") != std::string::npos);
  CHECK(error_of(graph("3", ", radius: \"${r}\"")).find("unknown var \"r\"; the graph declares no vars") !=
        std::string::npos);
}

TEST_CASE("duplicate keys and ids are refused (yaml-cpp would keep the last silently)") {
  std::string e = error_of("nodes:\n  src: {type: load}\n  src: {type: load}\n");
  CHECK(e.find("g.yaml:3:3: error: nodes.src: duplicate key \"src\"") == 0);
  e = error_of("nodes:\n  src: {type: load, params: {path: a, path: b}}\n");
  CHECK(e.find("nodes.src.params.path: duplicate key \"path\"") != std::string::npos);
  e = error_of("nodes:\n  a: {type: load}\n  g: {type: geodesic, in: {mesh: a.mesh, mesh: a.mesh}}\n");
  CHECK(e.find("nodes.g.in.mesh: duplicate key \"mesh\"") != std::string::npos);
}

TEST_CASE("inputs: missing, unknown producers and ports, type mismatches naming both types") {
  CHECK(error_of("nodes:\n  g: {type: geodesic}\n")
            .find("g.yaml:2:3: error: nodes.g.in: missing input \"mesh\" (Mesh) of node type geodesic") == 0);
  CHECK(error_of("nodes:\n  src: {type: load}\n  g: {type: geodesic, in: {mesh: scr.mesh}}\n")
            .find("unknown node \"scr\" (did you mean \"src\"?)") != std::string::npos);
  CHECK(error_of("nodes:\n  src: {type: load}\n  g: {type: geodesic, in: {mesh: src.msh}}\n")
            .find("node \"src\" (load) has no output port \"msh\" (did you mean \"mesh\"?)") != std::string::npos);
  CHECK(error_of("nodes:\n  src: {type: load}\n  g: {type: geodesic, in: {mesh: src}}\n")
            .find("expected NODE.PORT, got \"src\"") != std::string::npos);
  std::string e = error_of("nodes:\n  src: {type: load}\n  d: {type: descriptor, in: {geodesics: src.mesh}}\n");
  CHECK(e.find("nodes.d.in.geodesics: type mismatch: src.mesh gives Mesh, but input \"geodesics\" of descriptor "
               "takes Geodesics") != std::string::npos);
}

TEST_CASE("cycles are refused with the cycle spelled out") {
  std::string e = error_of("nodes:\n  a: {type: scale, in: {mesh: b.mesh}}\n  b: {type: scale, in: {mesh: a.mesh}}\n");
  CHECK(e.find("error: nodes.") != std::string::npos);
  CHECK((e.find("cycle: a -> b -> a") != std::string::npos || e.find("cycle: b -> a -> b") != std::string::npos));
  e = error_of("nodes:\n  a: {type: scale, in: {mesh: a.mesh}}\n");
  CHECK(e.find("cycle: a -> a") != std::string::npos);
}

TEST_CASE("broken files: empty, truncated, a list instead of a map, bad syntax") {
  CHECK(error_of("") == "g.yaml:1:1: error: the graph file is empty; expected a mapping with a \"nodes\" key");
  CHECK(error_of("# only a comment\n").find("the graph file is empty") != std::string::npos);
  CHECK(error_of("- load\n- geodesic\n").find("g.yaml:1:1: error: expected a mapping at the top level") == 0);
  CHECK(error_of("nodes:\n  - {type: load}\n").find("g.yaml:2:3: error: nodes: expected a mapping, got a list") == 0);
  CHECK(error_of("nodes: {src: {type: load, params: {path: x}").find("invalid YAML") != std::string::npos);
  CHECK(error_of("nodes:\n  src: {type: load\n").find("g.yaml:") == 0);
  CHECK(error_of("graph: x\n").find("missing key \"nodes\"") != std::string::npos);
  CHECK(error_of("nodes: {}\n").find("a graph needs at least one node") != std::string::npos);
  CHECK(error_of("nodes:\n  1x: {type: load}\n").find("a node id is letters") != std::string::npos);
  // Found by fuzzing: the duplicate-key pass looped forever on these (yaml-cpp kept returning empty
  // documents); now they are refused like any other malformed file.
  CHECK(error_of(",,,,,,,,,,,,,,,,,,,,,,,,,,,,,,").find("g.yaml:1:1: error:") == 0);
  const char with_nuls[] = "!#######,,,,,,,,,,,,,##########0\0\0\0######";
  CHECK(error_of(std::string(with_nuls, sizeof with_nuls - 1)).find("g.yaml:") == 0);
}

TEST_CASE("graph files that cannot be read name the file") {
  try {
    load_graph_file("/nonexistent/graph.yaml");
    FAIL("expected an error");
  } catch (const GraphError& e) {
    CHECK(std::string(e.what()) == "/nonexistent/graph.yaml: error: no such graph file");
  }
  try {
    load_graph_file("/tmp");
    FAIL("expected an error");
  } catch (const GraphError& e) {
    CHECK(std::string(e.what()).find("is a directory") != std::string::npos);
  }
}

TEST_CASE("did-you-mean only suggests close names") {
  CHECK(closest_match("dubble", {"first", "second", "double"}) == "double");
  CHECK(closest_match("zzzzzz", {"first", "second", "double"}).empty());
  CHECK(edit_distance("kitten", "sitting") == 3);
}

TEST_CASE("the resolved graph reloads to the same graph") {
  Graph g = load_graph_text(kGood, "g.yaml", {"radius=0.05"});
  Graph again = load_graph_text(g.resolved_yaml(), "resolved.yaml");
  REQUIRE(again.nodes.size() == g.nodes.size());
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    CHECK(again.nodes[i].id == g.nodes[i].id);
    CHECK(again.nodes[i].params.all() == g.nodes[i].params.all());
  }
}

TEST_CASE("the key path an error prints works as an override, and command-line vars are named in errors") {
  Graph g = load_graph_text(kGood, "g.yaml", {"nodes.desc.params.rings=4"});
  CHECK(g.nodes[2].params.integer("rings") == 4);
  std::string e = error_of(kGood, {"radius=abc"});
  CHECK(e.find("(from \"${radius}\") (var radius was set on the command line)") != std::string::npos);
}

TEST_CASE("Params::choice maps each choice to its case, and a choice with no case throws rather than falls through") {
  isoring::engine::Params p;
  enum class Spacing { exponential, linear };
  p.set("spacing", std::string("linear"));
  CHECK(p.choice<Spacing>("spacing", {{"exponential", Spacing::exponential}, {"linear", Spacing::linear}}) ==
        Spacing::linear);
  // As if the spec had gained a choice that the node's code was not taught.
  p.set("spacing", std::string("cubic"));
  CHECK_THROWS_WITH_AS(
      p.choice<Spacing>("spacing", {{"exponential", Spacing::exponential}, {"linear", Spacing::linear}}),
      "param spacing = \"cubic\" is a choice the node's code has no case for", std::logic_error);
}
