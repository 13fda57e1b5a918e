// Fuzzes the sample column decoder with arbitrary blobs, as a damaged database would hand them.
// Invariant: a blob decodes or is refused with StoreError kCorrupt; nothing else (no crash, no
// other exception, no read outside the blob). Input: bytes 0-1 give the column's length.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/store/sample_codec.h"
#include "core/store/store_error.h"

using namespace hybridarm::core;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t count = static_cast<std::size_t>(data[0] | data[1] << 8U);
  const std::span<const std::uint8_t> blob(data + 2, size - 2);
  ColumnDecoder decoder;
  std::vector<std::uint64_t> out;
  try {
    decoder.decode(blob, count, out);
    if (out.size() != count) __builtin_trap();
  } catch (const StoreError& e) {
    if (e.kind() != StoreErrorKind::kCorrupt) __builtin_trap();
  }
  return 0;
}
