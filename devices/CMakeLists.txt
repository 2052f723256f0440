add_library(dqlcs_devices
  src/geometry.cpp
  src/sensors.cpp
  src/motion.cpp
  src/b12_base.cpp
  src/protocol.cpp
  src/trace.cpp
  src/radio_modem.cpp
  src/serial_switch.cpp
  src/base_link.cpp
  src/command_computer.cpp
  src/host_computer.cpp
  src/estop_monitor.cpp
  src/arena.cpp
  src/robot_world.cpp
  src/bus.cpp
  src/group_world.cpp
)
add_library(dqlcs::devices ALIAS dqlcs_devices)
set_target_properties(dqlcs_devices PROPERTIES EXPORT_NAME devices)
target_include_directories(dqlcs_devices PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqlcs_devices PUBLIC dqlcs::core Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:dqlcs_warnings> $<BUILD_INTERFACE:dqlcs_determinism> $<BUILD_INTERFACE:dqlcs_codegen>)
