#pragma once
/// The project's DBC (resources/can/hybridarm.dbc), compiled in so that captures can be decoded
/// wherever the program runs (`hybridarm-cli can decode`), and the file's path in the source tree.
/// Thread: any; no throw.

#include <string_view>

namespace hybridarm::device::can {

[[nodiscard]] std::string_view projectDbcText() noexcept;

}  // namespace hybridarm::device::can
