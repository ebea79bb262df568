// The README documents every model key (the schema table is what users read).
#include <gtest/gtest.h>

#include "src/io/schema.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

// "pinion.teeth" may be documented once for both gears as "{pinion,gear}.teeth".
std::vector<std::string> spellings(const std::string& key) {
  std::vector<std::string> result{key};
  for (const std::string gear : {"pinion.", "gear."}) {
    if (const auto at = key.find(gear); at != std::string::npos && (at == 0 || key[at - 1] == '.')) {
      result.push_back(key.substr(0, at) + "{pinion,gear}." + key.substr(at + gear.size()));
    }
  }
  return result;
}

TEST(Readme, DocumentsEveryModelKey) {
  const std::string readme = testing::readFile(std::filesystem::path(GEAROPT_SOURCE_DIR) / "README.md");
  ASSERT_FALSE(readme.empty());
  for (const auto& spec : io::modelKeys()) {
    bool found = false;
    for (const auto& spelling : spellings(spec.key)) found = found || readme.find("`" + spelling + "`") != std::string::npos;
    EXPECT_TRUE(found) << spec.key << " is not in README.md";
  }
}

}  // namespace
}  // namespace gearopt
