#include "nbv/hw/dc1394_info.h"

#include <dc1394/dc1394.h>

namespace nbv::hw {

Dc1394Info QueryDc1394() {
  Dc1394Info info;
  dc1394_t* bus = dc1394_new();
  if (bus == nullptr) {
    info.detail = "libdc1394 is linked but dc1394_new() failed (no IEEE-1394 stack)";
    return info;
  }
  info.library_ok = true;
  dc1394camera_list_t* list = nullptr;
  if (dc1394_camera_enumerate(bus, &list) == DC1394_SUCCESS && list != nullptr) {
    info.cameras = static_cast<int>(list->num);
    dc1394_camera_free_list(list);
    info.detail = "libdc1394 available, " + std::to_string(info.cameras) + " camera(s) found";
  } else {
    info.detail = "libdc1394 available, camera enumeration failed (no 1394 bus?)";
  }
  dc1394_free(bus);
  return info;
}

}  // namespace nbv::hw
