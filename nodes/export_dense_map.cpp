// export_dense_map: a dense map (Correspondences with one match per source vertex, in vertex order, as
// the zoomout node's dense_map output) -> dense_map.csv, the file a user loads as the map.
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Correspondences> kMapIn{"map", "one match per source vertex, in vertex order (zoomout's dense_map)"};
constexpr Output<Correspondences> kMapOut{"map", "the same map, passed on"};

}  // namespace

NodeType export_dense_map_node_type() {
  NodeType t;
  t.name = "export_dense_map";
  t.doc =
      "Writes a dense map as CSV into the run folder: header source,target, one row per source vertex in vertex "
      "order, 0-based vertex ids of the files the meshes came from (.vts files are 1-based)";
  t.inputs = {kMapIn};
  t.outputs = {kMapOut};
  t.params = {output_file_param("csv", "dense_map.csv", "file name in the run folder")};
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kMapIn);
    const int n = c->source->surface.n_vertices();
    if (static_cast<int>(c->matches.size()) != n)
      throw NodeError(fmt::format("a dense map has one match per source vertex: {} has {} vertices, the map {} matches",
                                  c->source->name, n, c->matches.size()));
    std::string out = "source,target\n";
    out.reserve(static_cast<size_t>(n) * 14);
    for (int v = 0; v < n; ++v) {
      const Match& m = c->matches[static_cast<size_t>(v)];
      if (m.source_vertex != v)
        throw NodeError(
            fmt::format("a dense map lists the source vertices in order: row {} is vertex {}", v, m.source_vertex));
      out += fmt::format("{},{}\n", c->source->file_index(v), c->target->file_index(m.target_vertex));
    }
    ctx.write_file(ctx.params().string("csv"), out);
    ctx.out(kMapOut, std::move(c));
  };
  return t;
}

}  // namespace isoring::nodes
