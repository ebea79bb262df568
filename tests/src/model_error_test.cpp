// ModelError (raised by the physics) → the input message form, pointing at the deciding input.
#include <gtest/gtest.h>

#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;

std::string messageFor(const std::string& file, const ModelError& error, std::vector<std::string> sets = {}) {
  io::LoadOptions options;
  options.overrides = std::move(sets);
  const io::LoadedModel model = io::loadModel(casePath(file), options);
  return io::modelErrorMessage(model.tree, error);
}

TEST(ModelErrorMessage, InputKeyOfALegacyFile) {
  const std::string message = messageFor("TEST-1.IN", ModelError("pinion.outside_diameter", "tip inside base circle"));
  EXPECT_EQ(message, casePath("TEST-1.IN").string() + ":10: pinion.outside_diameter (OD) = 3.738: tip inside base circle");
}

TEST(ModelErrorMessage, ContactRatioPointsAtBothOutsideDiameters) {
  const std::string message = messageFor("TEST-1.yaml", ModelError("mesh.contact_ratio", "below 1"));
  const std::string file = casePath("TEST-1.yaml").string();
  EXPECT_EQ(message.rfind(file + ":", 0), 0u);
  EXPECT_NE(message.find(": pinion.outside_diameter = 3.738, gear.outside_diameter = 3.738: mesh.contact_ratio: below 1"),
            std::string::npos)
      << message;
}

TEST(ModelErrorMessage, OptionOrigin) {
  const std::string message =
      messageFor("TEST-1.yaml", ModelError("gear.outside_diameter", "too small"), {"gear.outside_diameter=3.2"});
  EXPECT_EQ(message, "--set gear.outside_diameter=3.2: gear.outside_diameter = 3.2: too small");
}

// The physics may name the relief start by one key while the model gives the other.
TEST(ModelErrorMessage, AlternativeKeyThatIsPresent) {
  const std::string message = messageFor("TEST-2.IN", ModelError("modification.gear.start_roll_deg", "beyond the tip"));
  EXPECT_NE(message.find(":33: modification.gear.start_percent (Pmod) = 88.: beyond the tip"), std::string::npos)
      << message;
}

TEST(ModelErrorMessage, DerivedToothFieldGoesToTheOutsideDiameter) {
  const std::string message = messageFor("TEST-2.IN", ModelError("gear.tip_thickness", "pointed tooth"));
  EXPECT_NE(message.find(":10: gear.outside_diameter (OD) = 4.658: gear.tip_thickness: pointed tooth"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace gearopt
