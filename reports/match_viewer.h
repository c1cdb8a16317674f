// The report's interactive view of a picture_matches scene (its .view.json): a canvas that turns
// with the mouse, drawn with the 2D canvas API in a few dozen lines of plain JavaScript, so the
// report stays one offline file with no library to fetch.
#pragma once

#include <string>

namespace isoring::reports {

// A canvas and the scene it shows; `scene_json` is the file's content.
std::string match_viewer_html(const std::string& id, const std::string& scene_json);
// The script that brings every such canvas to life (once per page).
const char* match_viewer_script();

}  // namespace isoring::reports
