// libFuzzer harness: the DEM readers (io/dem.cpp: ESRI ASCII grids; io/dem_gdal.cpp: 16-bit PNGs
// through GDAL's PNG driver). The
// first byte picks the reader; the rest is the file. A refused input must be an
// scm::InputError. Seeds: tests/fuzz/seeds/dem.
#include <cstdint>

#include "engine/errors.hpp"
#include "io/dem.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool png = data[0] & 1;
  const std::string path = scm::fuzz::writeInput(data + 1, size - 1, png ? ".png" : ".asc");
  try {
    if (png) {
      scm::io::PngDemOptions o;
      o.cell = 0.1;
      o.zmin = 0.0;
      o.zmax = 1.0;
      (void)scm::io::readPng16(path, o);
    } else {
      (void)scm::io::readEsriAscii(path);
    }
  } catch (const scm::InputError&) {
  }
  return 0;
}
