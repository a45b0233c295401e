// libFuzzer harness: the scene reader (io/scene.cpp, with the soil reader and every mesh
// generator it calls). A refused input must be an scm::InputError; any other exception, a
// crash or a sanitizer report is a finding. Seeds: datasets/scenes/*.json.
#include <cstdint>

#include "engine/errors.hpp"
#include "io/scene.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scm::fuzz::writeInput(data, size, ".json");
  try {
    (void)scm::io::readScene(path);
  } catch (const scm::InputError&) {
  }
  return 0;
}
