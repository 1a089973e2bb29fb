// libFuzzer target: the URDF loader on arbitrary text. Every input must load or throw
// std::runtime_error; a crash, hang, leak or sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apfc/urdf/urdf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)apfc::urdf::loadChainFromUrdfText(text, "fuzz.urdf");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
