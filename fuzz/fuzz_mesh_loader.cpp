// libFuzzer: LoadMesh on arbitrary file contents. LoadMesh takes a path and
// picks the reader by extension, so the first byte picks the extension and
// the rest is written to a temporary file of that name.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "workloads/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".ply", ".obj", ".off", ".stl",
                                            ".ply.xz"};
  const std::string path = "/tmp/vpsim_fuzz_mesh_" + std::to_string(getpid()) +
                           kExtensions[data[0] % 5];
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return 0;
  std::fwrite(data + 1, 1, size - 1, file);
  std::fclose(file);
  vpsim::Mesh mesh;
  (void)vpsim::LoadMesh(path, &mesh);
  std::remove(path.c_str());
  return 0;
}
