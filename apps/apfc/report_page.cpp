#include "report_page.hpp"

#include <string>

#ifdef APFC_WITH_REPORT
// report_assets.S: the bundle, NUL-terminated
extern "C" const char apfc_report_js[];
extern "C" const char apfc_report_css[];
#endif

namespace apfc::cli::report {

namespace {

// "</" inside a script or style element would end it early; "<\/" reads the same in JS and JSON.
std::string inlineSafe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    out += s[i];
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

bool havePageAssets() {
#ifdef APFC_WITH_REPORT
  return true;
#else
  return false;
#endif
}

std::string pageHtml(const nlohmann::json& data) {
  std::string js, css;
#ifdef APFC_WITH_REPORT
  js = apfc_report_js;
  css = apfc_report_css;
#endif
  std::string html;
  html += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"apfc report\">\n";
  html += "<title>" + escapeHtml(data.value("title", std::string("apfc report"))) + "</title>\n";
  html += "<style>\n" + css + "\n</style>\n</head>\n<body>\n";
  html += "<script id=\"apfc-data\" type=\"application/json\">";
  html += inlineSafe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  html += "</script>\n<script>\n" + inlineSafe(js) + "\n</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace apfc::cli::report
