// The --quick overlay: its keys replace the base's, tables merge, and the merged text is a
// config whose every other key is the base's.
#include <gtest/gtest.h>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/config_overlay.hpp"

namespace granflow {
namespace {

constexpr const char* kBase = R"(
[contact]
kn = 5.6e6
mu_pw = 0.3

[chute]
n_grains = 15000
theta_deg = 40.0
)";

TEST(ConfigOverlay, OverlayKeysReplaceAndTheRestStays) {
  const std::string merged = overlay_toml(kBase, "base.toml", "[contact]\nkn = 2e4\n[chute]\nn_grains = 600\n", "q.toml");
  const SimulationSpec s = parse_config(merged, "merged");
  EXPECT_DOUBLE_EQ(s.contact.kn, 2e4);
  EXPECT_DOUBLE_EQ(s.contact.mu_pw, 0.3);
  EXPECT_EQ(s.chute.n_grains, 600u);
  EXPECT_DOUBLE_EQ(s.chute.theta_deg, 40.0);
}

TEST(ConfigOverlay, NewTablesAreAdded) {
  const std::string merged = overlay_toml(kBase, "base.toml", "[measure]\nenabled = true\nsfd_window = 7.5\n", "q.toml");
  const SimulationSpec s = parse_config(merged, "merged");
  EXPECT_TRUE(s.measure.enabled);
  EXPECT_DOUBLE_EQ(s.measure.sfd_window, 7.5);
  EXPECT_DOUBLE_EQ(s.contact.kn, 5.6e6);
}

TEST(ConfigOverlay, SyntaxErrorNamesTheFileAndLine) {
  try {
    overlay_toml(kBase, "base.toml", "[contact]\nkn = = 3\n", "quick.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().rfind("quick.toml:2:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace granflow
