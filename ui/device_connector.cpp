#include "ui/device_connector.h"

namespace hybridarm::ui {

const char* deviceKindName(DeviceKind kind) noexcept {
  switch (kind) {
    case DeviceKind::kSimulated:
      return "sim";
    case DeviceKind::kEmulatedCan:
      return "can-emulated";
    case DeviceKind::kCan:
      return "can";
  }
  return "?";
}

bool parseDeviceKind(std::string_view text, DeviceKind& out) noexcept {
  for (const DeviceKind k : {DeviceKind::kSimulated, DeviceKind::kEmulatedCan, DeviceKind::kCan}) {
    if (text == deviceKindName(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

}  // namespace hybridarm::ui
