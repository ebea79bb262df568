// libFuzzer target: the .MOD digitised-profile reader (src/io/digitised_profile.*) on arbitrary
// text, applied to both gears of Test Case III (configs/gears/TEST-3.IN, Imod = 4) and validated,
// as `gearopt static TEST-3.IN --mod FILE` reads it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string_view>

#include "src/io/digitised_profile.hpp"
#include "src/io/legacy_reader.hpp"
#include "src/io/model_loader.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

// Parsed once; every input gets its own deep copy.
std::optional<gearopt::io::ModelTree> base;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const auto path = std::string(GEAROPT_SOURCE_DIR) + "/configs/gears/TEST-3.IN";
  base = gearopt::io::parseLegacyModel(gearopt::io::readTextFile(path, gearopt::io::InputKind::Model), "TEST-3.IN");
  if (!base->problems.empty() || base->text("modification.pinion.type") != "digitised") {
    std::fprintf(stderr, "digitised_profile_fuzz: %s is not a clean Imod = 4 model\n", path.c_str());
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gearopt::io::ModelTree tree = base->clone();
  gearopt::io::readDigitisedProfile(text, "fuzz.MOD", {true, true}, tree);
  gearopt::fuzz::validate(tree, {"TEST-3.IN", "fuzz.MOD"});
  return 0;
}
