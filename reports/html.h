// Building blocks of the self-contained HTML reports: escaping, base64 data URIs, and the page frame,
// whose script records load errors and broken images in <body data-status>, so a headless browser
// can tell that a report rendered cleanly.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace isoring::reports {

std::string html_escape(std::string_view text);
std::string base64(std::string_view bytes);

// A metric as a table cell shows it: numbers to 4 significant digits, strings as they are.
std::string display_value(const nlohmann::json& value);

// A whole page: `body` goes inside <body>, `script` (JavaScript) runs after it has loaded.
std::string html_page(const std::string& title, const std::string& body, const std::string& script = "");

}  // namespace isoring::reports
