#include "reports/html.h"

#include "engine/json_dump.h"

#include <fmt/format.h>

namespace isoring::reports {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], kAlphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

std::string display_value(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return fmt::format("{:.4g}", value.get<double>());
  return engine::dump_json(value);
}

namespace {

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 24px auto; max-width: 1280px; color: #222; padding: 0 16px; }
h1 { font-size: 22px; margin-bottom: 4px; } h2 { font-size: 17px; margin-top: 28px; border-bottom: 1px solid #ddd; }
.sub { color: #666; margin-top: 0; } .failed { color: #b00; font-weight: bold; }
table { border-collapse: collapse; font-size: 13px; } td, th { padding: 3px 10px; border-bottom: 1px solid #eee; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 12px 0; } figure img { max-width: 100%; border: 1px solid #ddd; } figcaption { color: #555; font-size: 13px; }
.plots { display: flex; flex-wrap: wrap; gap: 12px; } code, pre { font-size: 12px; background: #f6f6f6; padding: 2px 4px; }
pre { padding: 8px; overflow-x: auto; white-space: pre-wrap; } canvas.view { border: 1px solid #ddd; cursor: grab; max-width: 100%; }
)";

// Runs first: every error from here on is recorded.
constexpr const char* kErrorTrap = R"(
window.reportErrors = [];
window.addEventListener('error', function (e) {
  var where = e.target && e.target !== window && (e.target.src || e.target.href);
  window.reportErrors.push(where ? 'failed to load ' + String(where).slice(0, 80) : String(e.message) + ' at line ' + e.lineno);
}, true);
)";

// Runs last: images must have decoded and plots must be there.
constexpr const char* kStatusCheck = R"(
window.addEventListener('load', function () {
  var problems = window.reportErrors.slice();
  Array.prototype.forEach.call(document.images, function (img) {
    if (!img.complete || img.naturalWidth === 0) problems.push('image not decoded: ' + (img.alt || '?'));
  });
  var status = problems.length ? 'errors: ' + problems.join('; ') : 'ok';
  document.body.setAttribute('data-status', status);
  document.body.setAttribute('data-images', String(document.images.length));
  document.body.setAttribute('data-plots', String(document.querySelectorAll('svg.plot').length));
});
)";

}  // namespace

std::string html_page(const std::string& title, const std::string& body, const std::string& script) {
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  html_escape(title) + "</title>\n<style>" + kStyle + "</style>\n<script>" + kErrorTrap +
                  "</script>\n</head>\n<body data-status=\"loading\">\n";
  s += body;
  s += "\n<script>\n";
  s += kStatusCheck;
  s += "\ntry {\n" + script + "\n} catch (e) { window.reportErrors.push(String(e)); }\n</script>\n</body>\n</html>\n";
  return s;
}

}  // namespace isoring::reports
