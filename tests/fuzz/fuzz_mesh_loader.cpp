// libFuzzer target for the mesh loader: the input's first byte picks the format (OFF, PLY, OBJ), the
// rest is the file. Any input must load or be refused with a MeshError; anything else (a crash, a
// sanitizer report, another exception type, a hang) is a bug.
#include "algorithms/io/mesh_io.h"

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kExtensions[] = {".off", ".ply", ".obj"};
  const std::string path = "/tmp/isoring-fuzz-mesh-" + std::to_string(::getpid()) + kExtensions[data[0] % 3];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    isoring::mesh_io::LoadOptions options;
    options.max_elements = 1 << 16;  // keep each input cheap; the limit itself is tested elsewhere
    isoring::mesh_io::read_mesh(path, options);
  } catch (const isoring::mesh_io::MeshError&) {
  }
  return 0;
}
