// Fuzz target: the colour and depth readers behind dof apply (OpenImageIO, then our checks).
// The first byte picks the file's extension, so each of OpenImageIO's readers is reached; the
// rest is the file. A RuntimeError is the expected answer to a bad file.
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <string>

#include "args.h"
#include "fuzz_util.h"
#include "image_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One thread: OpenImageIO and OpenEXR would start a pool per read, most of each run's time.
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".png", ".exr", ".jpg", ".tif", ".hdr", ".bmp"};
  const std::string name = std::string("in") + kExtensions[data[0] % 6];
  const std::string path = fuzz::write_input(name, data + 1, size - 1).string();
  try {
    dofcli::read_color(path, dofcli::Encoding::Auto);
  } catch (const dofcli::RuntimeError&) {
  }
  try {
    dofcli::read_depth({path, ""});
  } catch (const dofcli::RuntimeError&) {
  }
  return 0;
}
