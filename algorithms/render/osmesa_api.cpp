#include "algorithms/render/osmesa_api.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace isoring::render {

namespace {

struct Loaded {
  OsMesaApi api;
  std::string error;  // empty once every function was found
};

Loaded load() {
  Loaded out;
  // The library found when isoring was configured, then its soname and the plain name.
  void* handle = nullptr;
  std::string tried;
  for (const char* name : {ISORING_OSMESA_LIBRARY, "libOSMesa.so.8", "libOSMesa.so"}) {
    handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (handle) break;
    tried += std::string(tried.empty() ? "" : "; ") + dlerror();
  }
  if (!handle) {
    out.error = "pictures need Mesa's OSMesa library (Debian: libosmesa6), which could not be opened: " + tried;
    return out;
  }
#define ISORING_OSMESA_LOOKUP(name)                                              \
  out.api.name = reinterpret_cast<decltype(out.api.name)>(dlsym(handle, #name)); \
  if (!out.api.name && out.error.empty()) out.error = "the OSMesa library has no function " #name;
  ISORING_OSMESA_FUNCTIONS(ISORING_OSMESA_LOOKUP)
#undef ISORING_OSMESA_LOOKUP
  return out;  // the handle stays open for the process
}

}  // namespace

const OsMesaApi& osmesa() {
  static const Loaded loaded = load();
  if (!loaded.error.empty()) throw std::runtime_error(loaded.error);
  return loaded.api;
}

}  // namespace isoring::render
