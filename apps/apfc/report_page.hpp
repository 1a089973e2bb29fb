// The report page as HTML text: the embedded bundle (web/, esbuild) and the run data inlined.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace apfc::cli::report {

// False when this apfc was built without the page's script (APFC_WITH_REPORT=OFF).
bool havePageAssets();
// The whole page for data (report_data.hpp's reportData).
std::string pageHtml(const nlohmann::json& data);

}  // namespace apfc::cli::report
