// The library's front door (include/isoring/isoring.h): the same load and execute the command line
// uses, with the registry and the graph kept alive beside the outputs.
#include "isoring/isoring.h"

#include "engine/disk_cache.h"
#include "engine/graph_loader.h"
#include "engine/log.h"

namespace isoring {

engine::Registry builtin_registry() { return engine::Registry::global(); }

Experiment Experiment::from_file(const std::string& path, const std::vector<std::string>& overrides,
                                 const engine::Registry& registry) {
  Experiment e;
  e.registry_ = std::make_shared<const engine::Registry>(registry);
  e.graph_ = std::make_shared<const engine::Graph>(engine::load_graph_file(path, overrides, *e.registry_));
  return e;
}

Experiment Experiment::from_text(const std::string& yaml, const std::string& name,
                                 const std::vector<std::string>& overrides, const engine::Registry& registry) {
  Experiment e;
  e.registry_ = std::make_shared<const engine::Registry>(registry);
  e.graph_ = std::make_shared<const engine::Graph>(engine::load_graph_text(yaml, name, overrides, *e.registry_));
  return e;
}

std::vector<std::string> Experiment::node_ids() const {
  std::vector<std::string> ids;
  for (const auto& node : graph_->nodes) ids.push_back(node.id);
  return ids;
}

Result Experiment::run(const RunSettings& settings) const {
  std::unique_ptr<engine::DiskCache> cache;
  if (!settings.cache_dir.empty()) cache = std::make_unique<engine::DiskCache>(settings.cache_dir);
  engine::Log log(settings.log);
  engine::RunOptions options;
  options.threads = settings.threads;
  options.run_dir = settings.run_dir;
  options.command_line = "(library) " + graph_->file;
  options.log = &log;
  options.stop = settings.stop;
  options.cache = cache.get();
  return Result(registry_, graph_, engine::execute(*graph_, options));
}

std::shared_ptr<const Correspondences> Result::reported(const std::string& consumer_type,
                                                        const std::string& port) const {
  const auto& nodes = graph_->nodes;
  for (const auto& node : nodes)
    if (node.type->name == consumer_type)
      for (const auto& in : node.inputs) {
        const auto& value = run_.outputs[in.producer][in.producer_port_index];
        if (value.type == typeid(Correspondences)) return std::static_pointer_cast<const Correspondences>(value.data);
      }
  for (size_t i = nodes.size(); i-- > 0;) {
    const auto& outs = nodes[i].type->outputs;
    for (size_t k = 0; k < outs.size(); ++k)
      if (outs[k].name == port && run_.outputs[i][k].type == typeid(Correspondences))
        return std::static_pointer_cast<const Correspondences>(run_.outputs[i][k].data);
  }
  return nullptr;
}

std::shared_ptr<const Correspondences> Result::correspondences() const {
  return reported("export_correspondences", "correspondences");
}

std::shared_ptr<const Correspondences> Result::dense_map() const { return reported("export_dense_map", "dense_map"); }

std::vector<int> Result::dense_targets() const {
  auto map = dense_map();
  if (!map) return {};
  std::vector<int> targets(map->source->surface.n_vertices(), -1);
  for (const Match& m : map->matches) targets[m.source_vertex] = m.target_vertex;
  return targets;
}

}  // namespace isoring
