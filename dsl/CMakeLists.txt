add_library(dqlcs_dsl
  src/scenario.cpp
  src/compile.cpp
  src/suggest.cpp
  src/text_file.cpp
)
add_library(dqlcs::dsl ALIAS dqlcs_dsl)
target_include_directories(dqlcs_dsl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dqlcs_dsl PUBLIC dqlcs::devices PRIVATE tomlplusplus::tomlplusplus fmt::fmt dqlcs_warnings dqlcs_determinism)
