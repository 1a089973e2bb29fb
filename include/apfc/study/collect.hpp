// The tables of a study or a comparison, built from the case directories' summary.json files
// only (whoever ran them: the thread pool, GNU parallel or a Slurm array).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apfc/study/study.hpp"

namespace apfc::study {

// Reads DIR/cases/<id>/summary.json for every case of the study. Throws StudyError listing the
// missing cases if any summary is absent, std::runtime_error on an unreadable one.
nlohmann::json collectStudy(const Study& study, const std::string& dir, const std::string& base,
                            const std::vector<std::string>& sets);
// study.md from collectStudy's JSON.
std::string studyMarkdown(const nlohmann::json& study);

// The comparison of controllers run into dirs[i] (one per name): every metric row of
// comparison.md plus each run's status and controller timing.
nlohmann::json collectComparison(const std::vector<std::string>& names,
                                 const std::vector<std::string>& dirs, const std::string& base,
                                 const std::vector<std::string>& sets);
// comparison.md from collectComparison's JSON.
std::string comparisonMarkdown(const nlohmann::json& cmp);

// Keys of a table's JSON that hold wall-clock measurements (they differ between runs).
const std::vector<std::string>& wallTimeKeys();

}  // namespace apfc::study
