# hybridarm_can: the CANopen master (CiA 301), the CiA 402 drive as the EPOS4 implements it, the
# pneumatic node's frames and CanPlant, a core::Plant over a CanChannel (docs/can-protocol.md).
# The DBC is compiled in (project_dbc.h): `hybridarm-cli can decode` needs no installed file.
set(HYBRIDARM_DBC_FILE ${PROJECT_SOURCE_DIR}/resources/can/hybridarm.dbc)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HYBRIDARM_DBC_FILE})
file(READ ${HYBRIDARM_DBC_FILE} HYBRIDARM_DBC_TEXT)
configure_file(project_dbc.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/project_dbc.cpp @ONLY)

add_library(hybridarm_can STATIC
  canopen_codec.cpp
  pdo_map.cpp
  cia402.cpp
  bus_link.cpp
  sdo_client.cpp
  can_bus_config.cpp
  can_plant.cpp
  can_plant_startup.cpp
  socketcan_plant.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/project_dbc.cpp
)
add_library(hybridarm::can ALIAS hybridarm_can)
target_include_directories(hybridarm_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_can
  PUBLIC hybridarm_core hybridarm_can_transport
  PRIVATE hybridarm_warnings)
