// OpenMesh's readers print to its own streams (omerr, omlog, omout), which go to stderr by default:
// "Unsupported keyword", "Material file not found" would appear even under -q and never reach run.log.
// Here they are taken off stderr for good and collected, so the loader can hand them on as the mesh's
// warnings, through isoring's log.
#pragma once

#include <string>
#include <vector>

namespace isoring::mesh_io {

// Disconnects OpenMesh's streams from the standard ones (once) and drops anything collected so far.
void start_collecting_openmesh_messages();

// The lines OpenMesh printed since the last call, blank ones left out.
std::vector<std::string> take_openmesh_messages();

}  // namespace isoring::mesh_io
