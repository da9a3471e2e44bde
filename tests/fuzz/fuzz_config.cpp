// libFuzzer target: arbitrary bytes as a DEM scenario file. Every input must either be
// accepted or refused with one of our exceptions; nothing may crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "pipelines/common/config.hpp"
#include "pipelines/common/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const pipelines::Config cfg = pipelines::Config::parse(text, "fuzz.toml");
    (void)pipelines::read_dem_scenario(cfg, 1);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
