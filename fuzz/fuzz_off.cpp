// libFuzzer harness for the OFF reader (parse_off + soup_to_mesh). Built and run by scripts/fuzz.sh.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mrfmesh::fuzz::run_one([](const std::string& p, const std::string& b) { return mrfmesh::io::parse_off(p, b); }, "fuzz.off", 0, data, size);
}
