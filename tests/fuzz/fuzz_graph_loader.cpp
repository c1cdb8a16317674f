// libFuzzer target for the graph loader and the sweep planner: any text must load or be refused with
// a GraphError; anything else (a crash, a sanitizer report, another exception type, a hang) is a bug.
#include "engine/graph_loader.h"
#include "engine/sweep_plan.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    isoring::engine::load_graph_text(text, "fuzz.yaml", {"radius=0.06"});
  } catch (const isoring::engine::GraphError&) {
  }
  try {
    isoring::engine::plan_sweep_text(text, "fuzz.yaml", {}, isoring::engine::Registry::global(), 64);
  } catch (const isoring::engine::GraphError&) {
  }
  return 0;
}
