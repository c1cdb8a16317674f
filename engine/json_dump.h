// JSON text for the files a run writes. Error messages can quote bytes from a user's file that are not
// UTF-8; those are replaced (U+FFFD) rather than letting the dump throw and hide the real error.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace isoring::engine {

inline std::string dump_json(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace isoring::engine
