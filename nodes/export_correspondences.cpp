// export_correspondences: Correspondences x Metrics -> correspondences.csv (source vertex, target
// vertex, score, error over sqrt(target area)).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

#include <cmath>

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Correspondences> kCorrespondencesIn{"correspondences", "the matches"};
constexpr Input<Metrics> kMetrics{"metrics", "the error node's metrics, for each match's error"};
constexpr Output<Correspondences> kCorrespondencesOut{"correspondences", "the same matches, passed on"};

}  // namespace

NodeType export_correspondences_node_type() {
  NodeType t;
  t.name = "export_correspondences";
  t.doc = "Writes the correspondences with their scores and errors as CSV into the run folder";
  t.inputs = {kCorrespondencesIn, kMetrics};
  t.outputs = {kCorrespondencesOut};
  t.params = {output_file_param("csv", "correspondences.csv", "file name in the run folder")};
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kCorrespondencesIn);
    auto m = ctx.in(kMetrics);
    // Vertex indices are given as in the files the meshes came from, so they match the ground truth.
    std::string out = "source_vertex,target_vertex,score,error\n";
    for (size_t k = 0; k < c->matches.size(); ++k) {
      const Match& x = c->matches[k];
      const double e = k < m->errors.size() ? m->errors[k] : NAN;
      out += fmt::format("{},{},{:.9g},{}\n", c->source->file_index(x.source_vertex),
                         c->target->file_index(x.target_vertex), x.score,
                         std::isfinite(e) ? fmt::format("{:.9g}", e) : "");
    }
    ctx.write_file(ctx.params().string("csv"), out);
    ctx.out(kCorrespondencesOut, std::move(c));
  };
  return t;
}

}  // namespace isoring::nodes
