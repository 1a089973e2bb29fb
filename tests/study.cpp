// The study table and the controller registry: unique case ids, shards that partition, overrides
// that load, bad names rejected.
#include "apfc/study/study.hpp"

#include <gtest/gtest.h>

#include <set>

#include "apfc/scenario/scenario.hpp"
#include "apfc/study/case_runner.hpp"
#include "apfc/study/controller_registry.hpp"
#include "test_support.hpp"

using namespace apfc::study;

TEST(ControllerRegistry, NamesTheSixComparisonControllers) {
  std::vector<std::string> names;
  for (const auto& e : controllerRegistry()) names.push_back(e.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"paper", "paper_model_multiplier", "paper_momentum_observer",
                                      "reduced_state", "adaptive_sensor", "impedance"}));
  EXPECT_EQ(parseControllerList("").size(), 6u);
  EXPECT_EQ(parseControllerList("paper,impedance").size(), 2u);
  EXPECT_THROW(parseControllerList("paper,nope"), std::invalid_argument);
  EXPECT_THROW(parseControllerList("paper,paper"), std::invalid_argument);
}

TEST(ControllerRegistry, PaperVariantsLoadOnThePaperScenario) {
  for (const char* name : {"paper", "paper_model_multiplier", "paper_momentum_observer"}) {
    const auto sc = apfc::loadScenario(apfc::test::sourcePath("scenarios/paper_2link.yaml"),
                                       findController(name)->overrides);
    EXPECT_EQ(sc->controller_type, "paper") << name;
  }
}

TEST(Studies, CaseIdsAreUniqueAndEveryCaseLoads) {
  for (const auto& name : studyNames()) {
    const Study s = makeStudy(name);
    EXPECT_FALSE(s.cases.empty()) << name;
    std::set<std::string> ids;
    for (const auto& c : s.cases) {
      EXPECT_TRUE(ids.insert(c.id).second) << name << ": " << c.id;
      EXPECT_EQ(c.params.size(), s.params.size()) << c.id;
      for (char ch : c.id)
        EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) ||
                    std::string("_.+-").find(ch) != std::string::npos)
            << c.id;
    }
    CaseRunOptions opt;
    opt.base = apfc::test::sourcePath("scenarios/paper_2link.yaml");
    EXPECT_NO_THROW(loadCases(opt, s.cases)) << name;
  }
}

TEST(Studies, ShardsPartitionTheCases) {
  for (int n = 1; n <= 5; ++n) {
    std::vector<int> owner(23, 0);
    for (int k = 1; k <= n; ++k) {
      const Shard sh = parseShard(std::to_string(k) + "/" + std::to_string(n));
      for (size_t i = 0; i < owner.size(); ++i) owner[i] += sh.contains(i) ? 1 : 0;
    }
    for (int o : owner) EXPECT_EQ(o, 1);
  }
  for (const char* bad : {"0/1", "2/1", "1/0", "-1/2", "1", "1/2/3", "a/2", "1/2x", ""})
    EXPECT_THROW(parseShard(bad), StudyError) << bad;
}

TEST(Studies, UnknownNamesAreStudyErrors) {
  EXPECT_THROW(makeStudy("nope"), StudyError);
  EXPECT_THROW(makeStudy("kf", {"paper", "nope"}), StudyError);
}
