// The on-disk forms of the port types, for the cache (engine/disk_cache.h). Each write_* puts into the
// stream what the node computed; each read_* takes it back given the upstream values it was computed
// from, which are re-linked rather than stored (a descriptor's geodesics, a map's meshes), and throws
// std::runtime_error when the stream does not fit them. Values read back are equal to the bit to those
// written, so a sweep from a warm cache gives the same rows as a cold one.
#pragma once

#include "engine/registry.h"
#include "nodes/types.h"

#include <istream>
#include <memory>
#include <ostream>

namespace isoring::nodes::persisted {

// A decimated mesh. `input` is the decimate node's input, whose name, path and original surface (the one
// ground truth is given on) the mesh shares; when the mesh has as many vertices as `input`, decimate
// passed its input on, and so does the read.
void write_decimated(std::ostream& out, const Mesh& mesh);
std::shared_ptr<const Mesh> read_decimated(std::istream& in, const std::shared_ptr<const Mesh>& input);

void write_descriptor(std::ostream& out, const Descriptor& d);
std::shared_ptr<const Descriptor> read_descriptor(std::istream& in, const std::shared_ptr<const Geodesics>& geodesics);

void write_features(std::ostream& out, const Features& f);
std::shared_ptr<const Features> read_features(std::istream& in, const std::shared_ptr<const Descriptor>& descriptor);

void write_affinity(std::ostream& out, const Affinity& a);
std::shared_ptr<const Affinity> read_affinity(std::istream& in, const std::shared_ptr<const Features>& source,
                                              const std::shared_ptr<const Features>& target);

void write_scores(std::ostream& out, const Scores& s);
std::shared_ptr<const Scores> read_scores(std::istream& in, const std::shared_ptr<const Affinity>& affinity);

void write_correspondences(std::ostream& out, const Correspondences& c);
std::shared_ptr<const Correspondences> read_correspondences(std::istream& in, const std::shared_ptr<const Mesh>& source,
                                                            const std::shared_ptr<const Mesh>& target);

void write_metrics(std::ostream& out, const Metrics& m);
std::shared_ptr<const Metrics> read_metrics(std::istream& in);

// Input `k` of a node, as the type its port declares.
template <class T>
std::shared_ptr<const T> input(const std::vector<engine::Value>& inputs, size_t k) {
  return std::static_pointer_cast<const T>(inputs.at(k).data);
}

// The persistence of a node with one output of type T: `write(out, const T&)` and
// `read(in, inputs) -> std::shared_ptr<const T>`.
template <class T, class Write, class Read>
engine::Persistence one_output(Write write, Read read) {
  return engine::Persistence{[write](const std::vector<engine::Value>& outputs, std::ostream& out) {
                               write(out, *std::static_pointer_cast<const T>(outputs.at(0).data));
                             },
                             [read](std::istream& in, const std::vector<engine::Value>& inputs, const engine::Params&) {
                               return std::vector<engine::Value>{engine::Value{read(in, inputs), typeid(T)}};
                             }};
}

// The persistence of a node whose outputs are a map and the hypotheses it makes (hypotheses_of): the
// map is kept, the hypotheses made again from it. `meshes(inputs)` gives the map's source and target.
template <class Meshes>
engine::Persistence map_and_hypotheses(Meshes meshes) {
  return engine::Persistence{
      [](const std::vector<engine::Value>& outputs, std::ostream& out) {
        write_correspondences(out, *std::static_pointer_cast<const Correspondences>(outputs.at(0).data));
      },
      [meshes](std::istream& in, const std::vector<engine::Value>& inputs, const engine::Params&) {
        const auto [source, target] = meshes(inputs);
        auto c = read_correspondences(in, source, target);
        auto h = hypotheses_of(*c);
        return std::vector<engine::Value>{engine::Value{std::move(c), typeid(Correspondences)},
                                          engine::Value{std::move(h), typeid(Hypotheses)}};
      }};
}

}  // namespace isoring::nodes::persisted
