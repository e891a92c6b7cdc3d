// Parameter values are checked against the declarations before any run.
#include "loader/params.h"

#include <gtest/gtest.h>

#include "loader/plugin_registry.h"

namespace bis::host {
namespace {

class Params : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.load_directory(std::string(BIS_BUILD_DIR) + "/lib/bis/plugins");
  }
  std::string error(const std::string& plugin, const std::string& name,
                    const std::string& value) {
    try {
      resolve_params(*registry_.find(plugin), {{name, value}}, "exp.txtpb");
    } catch (const ParamError& e) {
      return e.what();
    }
    return "";
  }
  PluginRegistry registry_;
};

TEST_F(Params, OutOfRangeNamesFileParameterAndRange) {
  const bis_plugin_info& ssa = *registry_.find("ssa")->info;
  const bis_param_decl* eta = nullptr;
  for (uint32_t i = 0; i < ssa.param_count; ++i)
    if (std::string(ssa.params[i].name) == "eta") eta = &ssa.params[i];
  ASSERT_NE(eta, nullptr);
  const std::string too_big = format_number(eta->max_value * 2 + 1);
  EXPECT_EQ(error("ssa", "eta", too_big),
            "exp.txtpb: parameter 'eta' of controller 'ssa': expected a value "
            "in [" +
                format_number(eta->min_value) + ", " +
                format_number(eta->max_value) + "], got " + too_big);
}

TEST_F(Params, UnknownNameSuggestsNearest) {
  EXPECT_EQ(error("ssa", "dmin", "2"),
            "exp.txtpb: controller 'ssa' has no parameter 'dmin'; did you "
            "mean 'd_min'?");
}

TEST_F(Params, NotANumber) {
  EXPECT_EQ(error("ssa", "eta", "fast"),
            "exp.txtpb: parameter 'eta' of controller 'ssa': expected a finite "
            "number, got 'fast'");
  EXPECT_NE(error("ssa", "eta", "nan").find("expected a finite number"),
            std::string::npos);
}

TEST_F(Params, ChoicesByNameWithSuggestion) {
  const auto set =
      resolve_params(*registry_.find("bfm"), {{"energy", "safety_index"}}, "x");
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(set.entries()[0].choice, "safety_index");
  EXPECT_EQ(set.entries()[0].value, 1.0);
  EXPECT_NE(error("bfm", "energy", "safety_indx")
                .find("did you mean "
                      "'safety_index'?"),
            std::string::npos);
}

TEST_F(Params, DeclarationOrderWhateverTheInputOrder) {
  const auto a =
      resolve_params(*registry_.find("ssa"), {{"k", "1"}, {"d_min", "2"}}, "x");
  const auto b =
      resolve_params(*registry_.find("ssa"), {{"d_min", "2"}, {"k", "1"}}, "x");
  EXPECT_EQ(a.to_string(), b.to_string());
}

TEST(SplitAssignment, NeedsAnEqualsSign) {
  EXPECT_EQ(split_assignment("k=1.5", "--param").second, "1.5");
  EXPECT_THROW(split_assignment("k", "--param"), ParamError);
}

}  // namespace
}  // namespace bis::host
