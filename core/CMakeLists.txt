add_library(dqlcs_core
  src/scheduler.cpp
  src/rng.cpp
  src/sensor_packet.cpp
  src/bba.cpp
  src/classifier.cpp
  src/qlcs.cpp
  src/learner.cpp
  src/task.cpp
  src/dqlcs.cpp
  src/external.cpp
  src/xcs.cpp
  src/xcs_benchmarks.cpp
  src/experiment.cpp
  src/stats.cpp
  src/sharing.cpp
)
add_library(dqlcs::core ALIAS dqlcs_core)
set_target_properties(dqlcs_core PROPERTIES EXPORT_NAME core)
target_include_directories(dqlcs_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqlcs_core PRIVATE $<BUILD_INTERFACE:dqlcs_warnings> $<BUILD_INTERFACE:dqlcs_determinism> $<BUILD_INTERFACE:dqlcs_codegen>) # the standard library only
