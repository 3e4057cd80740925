# trajex — the command line over the libraries.
add_executable(trajex
  src/main.cpp
  src/common.cpp
  src/info_command.cpp
  src/positions_command.cpp
  src/convert_command.cpp
  src/fit_options.cpp
  src/filter_command.cpp
  src/stretch_command.cpp
  src/exaggerate_command.cpp
  src/retarget_command.cpp
  src/compose_command.cpp
  src/segment_command.cpp
  src/batch_command.cpp
)
if(TRAJEX_BUILD_VIS)
  target_sources(trajex PRIVATE src/image_output.cpp src/render_input.cpp src/render_command.cpp src/plot_command.cpp)
  target_link_libraries(trajex PRIVATE trajex::vis)
  target_compile_definitions(trajex PRIVATE TRAJEX_HAS_VIS=1)
endif()
target_link_libraries(trajex PRIVATE trajex::ops trajex::batch CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
trajex_set_warnings(trajex)
install(TARGETS trajex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The man page is made from the built program's --help (help2man), so it lists the options the
# program has.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/trajex.1
  COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${HELP2MAN_EXECUTABLE} -DTRAJEX=$<TARGET_FILE:trajex>
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/trajex.1 -P ${CMAKE_CURRENT_SOURCE_DIR}/man/make_man_page.cmake
  DEPENDS trajex ${CMAKE_CURRENT_SOURCE_DIR}/man/make_man_page.cmake
  COMMENT "Making the trajex man page with help2man"
  VERBATIM)
add_custom_target(trajex_man_page ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/trajex.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trajex.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Reads the subcommands and options from trajex --help when completing, so it needs no
# generating.
install(FILES completion/trajex.bash DESTINATION ${TRAJEX_BASH_COMPLETION_DIR} RENAME trajex)
