# hybridarm_can_transport: the CAN link below CANopen — the SocketCAN channel (kernel CAN_RAW socket
# or a socketpair carrying the same struct can_frame bytes), error-frame decoding, candump logs,
# DBC decoding and bus load. C++20, the STL and the Linux API only: no Qt, no Eigen.
find_package(Threads REQUIRED)

add_library(hybridarm_can_transport STATIC
  socketcan_channel.cpp
  can_error.cpp
  candump_log.cpp
  candump_recorder.cpp
  dbc.cpp
  dbc_decode.cpp
  bus_load.cpp
)
add_library(hybridarm::can_transport ALIAS hybridarm_can_transport)
target_include_directories(hybridarm_can_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(hybridarm_can_transport PUBLIC cxx_std_20)
# Threads for the candump recorder's writer thread.
target_link_libraries(hybridarm_can_transport
  PUBLIC Threads::Threads
  PRIVATE hybridarm_warnings)
