#pragma once
/// A command or parameter change on its way from the non-real-time side (the session facade) to
/// the cycle handler, through the loop's lock-free command queue. The loop does not interpret it:
/// the handler defines the codes (the controller of issue 4 names them in its own enum).
/// Units: those of the parameter the code addresses, SI. Trivially copyable, fixed size; no throw.

#include <array>
#include <cstdint>

namespace hybridarm::core {

struct LoopCommand {
  std::uint32_t code = 0;          ///< handler-defined; 0 is reserved as "no command"
  std::uint32_t joint = 0;         ///< joint index the command addresses, when it addresses one
  std::array<double, 6> values{};  ///< handler-defined arguments
};

}  // namespace hybridarm::core
