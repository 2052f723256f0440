add_library(dqlcs_dsl
  src/scenario.cpp
  src/scenario_devices.cpp
  src/scenario_learners.cpp
  src/scenario_sessions.cpp
  src/scenario_document.cpp
  src/scenario_model.cpp
  src/schema.cpp
  src/experiment_file.cpp
  src/compile.cpp
  src/compile_robots.cpp
  src/compile_arena.cpp
  src/compile_modules.cpp
  src/compile_costs.cpp
  src/compile_sessions.cpp
  src/suggest.cpp
  src/names.cpp
  src/text_file.cpp
  src/shipped.cpp
)
add_library(dqlcs::dsl ALIAS dqlcs_dsl)
set_target_properties(dqlcs_dsl PROPERTIES EXPORT_NAME dsl)
target_include_directories(dqlcs_dsl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dqlcs_dsl PUBLIC dqlcs::devices PRIVATE tomlplusplus::tomlplusplus fmt::fmt $<BUILD_INTERFACE:dqlcs_warnings> $<BUILD_INTERFACE:dqlcs_determinism> $<BUILD_INTERFACE:dqlcs_codegen>)
