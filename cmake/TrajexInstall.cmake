# Installing trajex as a package: programs, static libraries with their public headers, a CMake
# package (find_package(trajex) gives trajex::core, trajex::segmentation, ...) and trajex.pc.
#
#   trajex_install_library(<target>)
#
# is all a library's CMakeLists needs. It installs the static library, the headers under its
# include/ folder (and generated ones under the build folder's include/), points the include
# directories at the build or install tree, and names the imported target trajex::<name>
# (trajex_ops → trajex::ops). Each library is a component of the package with a targets file of
# its own, so a consumer loads only what it asks for (find_package(trajex COMPONENTS core)) and
# the dependencies those components need.
#
# What trajexConfig.cmake must find is read from the libraries' link interfaces at the end of
# the configure step, not listed by hand: a static library's private dependencies are part of
# its consumers' link line, and a list kept by hand would go stale as soon as a library links
# something new. A dependency without a row in _trajex_dependency_code stops the configure step.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TRAJEX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/trajex CACHE STRING
    "Where the trajex CMake package is installed, relative to the prefix")
set(TRAJEX_BASH_COMPLETION_DIR ${CMAKE_INSTALL_DATADIR}/bash-completion/completions CACHE STRING
    "Where the bash completion file is installed, relative to the prefix")

function(trajex_install_library target)
  string(REGEX REPLACE "^trajex_" "" name "${target}")
  set(source_include ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(generated_include ${CMAKE_CURRENT_BINARY_DIR}/include)

  # A plain source path in the interface cannot be exported; the same folder is put back below
  # for the build tree only. Keeping this here lets a library's CMakeLists name its include
  # folder the usual way.
  get_target_property(interface_includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(interface_includes)
    list(REMOVE_ITEM interface_includes ${source_include} ${generated_include})
    set_property(TARGET ${target} PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${interface_includes})
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${source_include}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(EXISTS ${generated_include})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${generated_include}>)
    install(DIRECTORY ${generated_include}/ TYPE INCLUDE FILES_MATCHING PATTERN "*.h")
  endif()
  install(DIRECTORY ${source_include}/ TYPE INCLUDE FILES_MATCHING PATTERN "*.h")

  if(TRAJEX_SANITIZE)
    # The objects call into the sanitizer runtimes, so whatever links them needs them too.
    target_link_options(${target} INTERFACE
      $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()

  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT trajex-${name})  # to CMAKE_INSTALL_LIBDIR
  install(EXPORT trajex-${name} NAMESPACE trajex:: FILE trajex-${name}-targets.cmake
          DESTINATION ${TRAJEX_INSTALL_CMAKEDIR})

  set_property(GLOBAL APPEND PROPERTY TRAJEX_INSTALLED_LIBRARIES ${target})
  get_property(deferred GLOBAL PROPERTY TRAJEX_PACKAGE_DEFERRED)
  if(NOT deferred)
    set_property(GLOBAL PROPERTY TRAJEX_PACKAGE_DEFERRED ON)
    # At the end of the top-level CMakeLists every target_link_libraries has been seen.
    cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _trajex_write_package)
  endif()
endfunction()

# pkg_check_modules(<prefix> REQUIRED IMPORTED_TARGET <modules>) for a library's dependency,
# remembering the modules so that trajexConfig.cmake can repeat the search in a consumer (the
# imported target PkgConfig::<prefix> exists only where pkg_check_modules made it). Use a prefix
# starting with TRAJEX_ so the consumer's own variables are left alone.
function(trajex_pkg_check_modules prefix)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${ARGN})
  set_property(GLOBAL PROPERTY TRAJEX_PKG_CONFIG_${prefix} ${ARGN})
endfunction()

# The CMake code that finds one dependency named in a link interface, or "" when there is no row
# for it. Each line is one dependency, so a component finds only what its own libraries need.
function(_trajex_dependency_code dependency out)
  set(code "")
  if(dependency MATCHES "^Eigen3::")
    set(code "find_dependency(Eigen3 3.4 NO_MODULE)")
  elseif(dependency MATCHES "^Threads::")
    set(code "find_dependency(Threads)")
  elseif(dependency MATCHES "^TBB::")
    set(code "find_dependency(TBB CONFIG)")
  elseif(dependency MATCHES "^TinyGLTF::")
    set(code "find_dependency(TinyGLTF CONFIG)")
  elseif(dependency MATCHES "^nlohmann_json::")
    set(code "find_dependency(nlohmann_json 3 CONFIG)")
  elseif(dependency MATCHES "^fmt::")
    set(code "find_dependency(fmt CONFIG)")
  elseif(dependency MATCHES "^CLI11::")
    set(code "find_dependency(CLI11 CONFIG)")
  elseif(dependency MATCHES "^OpenSSL::(.*)$")
    set(code "find_dependency(OpenSSL COMPONENTS ${CMAKE_MATCH_1})")
  elseif(dependency MATCHES "^X11::")
    set(code "find_dependency(X11)")
  elseif(dependency MATCHES "^MPI::MPI_(.*)$")
    # FindMPI's C component needs the C language; enable it rather than make every consumer
    # remember that trajex was built with MPI.
    set(code "_trajex_enable_c()\nfind_dependency(MPI COMPONENTS ${CMAKE_MATCH_1})")
  elseif(dependency MATCHES "^VTK::(.*)$")
    # Collected into one find_dependency(VTK COMPONENTS ...) by the caller.
    set(code "VTK ${CMAKE_MATCH_1}")
  elseif(dependency MATCHES "^PkgConfig::(.*)$")
    get_property(modules GLOBAL PROPERTY TRAJEX_PKG_CONFIG_${CMAKE_MATCH_1})
    if(modules)
      list(JOIN modules " " modules)
      set(code "_trajex_pkg_check(${CMAKE_MATCH_1} ${modules})")
    endif()
  endif()
  set(${out} "${code}" PARENT_SCOPE)
endfunction()

# trajex_<a> needs trajex_<b> directly (a link interface names trajex::<b> or trajex_<b>).
function(_trajex_direct_needs target out)
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT links)
    set(links "")
  endif()
  set(needs "")
  set(external "")
  foreach(item IN LISTS links)
    # A static library's private dependencies come as $<LINK_ONLY:...>; build-tree-only ones
    # are not exported.
    if(item MATCHES "^\\$<BUILD_INTERFACE:")
      continue()
    endif()
    string(REGEX REPLACE "^\\$<(LINK_ONLY|INSTALL_INTERFACE):(.*)>$" "\\2" item "${item}")
    if(item MATCHES "^trajex::(.*)$")
      list(APPEND needs trajex_${CMAKE_MATCH_1})
    elseif(item MATCHES "^trajex_[a-z0-9_]+$")
      list(APPEND needs ${item})
    elseif(item MATCHES "::")
      list(APPEND external ${item})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES needs)
  list(REMOVE_DUPLICATES external)
  set(${out}_needs "${needs}" PARENT_SCOPE)
  set(${out}_external "${external}" PARENT_SCOPE)
endfunction()

# Appends <target> after everything it needs to the global order.
function(_trajex_visit target)
  get_property(order GLOBAL PROPERTY _TRAJEX_ORDER)
  if(target IN_LIST order)
    return()
  endif()
  get_property(installed GLOBAL PROPERTY TRAJEX_INSTALLED_LIBRARIES)
  _trajex_direct_needs(${target} direct)
  foreach(need IN LISTS direct_needs)
    if(NOT need IN_LIST installed)
      message(FATAL_ERROR "trajex: ${target} links ${need}, which is not installed; call "
                          "trajex_install_library(${need}) in its CMakeLists.txt")
    endif()
    _trajex_visit(${need})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY _TRAJEX_ORDER ${target})
endfunction()

function(_trajex_write_package)
  get_property(installed GLOBAL PROPERTY TRAJEX_INSTALLED_LIBRARIES)
  set_property(GLOBAL PROPERTY _TRAJEX_ORDER "")
  foreach(target IN LISTS installed)
    _trajex_visit(${target})
  endforeach()
  get_property(order GLOBAL PROPERTY _TRAJEX_ORDER)

  set(components "")
  set(blocks "")
  foreach(target IN LISTS order)
    string(REGEX REPLACE "^trajex_" "" name "${target}")
    list(APPEND components ${name})
    # Everything below it, so the config needs one pass to know what to load.
    set(closure "")
    set(pending ${target})
    while(pending)
      list(POP_FRONT pending current)
      _trajex_direct_needs(${current} direct)
      foreach(need IN LISTS direct_needs)
        string(REGEX REPLACE "^trajex_" "" need_name "${need}")
        if(NOT need_name IN_LIST closure)
          list(APPEND closure ${need_name})
          list(APPEND pending ${need})
        endif()
      endforeach()
    endwhile()
    list(JOIN closure " " closure_text)
    string(APPEND blocks "set(_trajex_${name}_needs ${closure_text})\n")

    _trajex_direct_needs(${target} direct)
    set(lines "")
    set(vtk_components "")
    foreach(dependency IN LISTS direct_external)
      _trajex_dependency_code(${dependency} code)
      if(code STREQUAL "")
        message(FATAL_ERROR "trajex: ${target} links ${dependency}, and cmake/TrajexInstall.cmake "
                            "does not know how trajexConfig.cmake should find it: add a row to "
                            "_trajex_dependency_code")
      elseif(code MATCHES "^VTK (.*)$")
        list(APPEND vtk_components ${CMAKE_MATCH_1})
      else()
        list(APPEND lines "${code}")
      endif()
    endforeach()
    if(vtk_components)
      list(JOIN vtk_components " " vtk_text)
      list(APPEND lines "_trajex_enable_c()\nfind_dependency(VTK ${VTK_VERSION} COMPONENTS ${vtk_text})")
    endif()
    list(REMOVE_DUPLICATES lines)
    string(APPEND blocks "macro(_trajex_${name}_dependencies)\n")
    foreach(line IN LISTS lines)
      string(REPLACE "\n" "\n  " line "${line}")
      string(APPEND blocks "  ${line}\n")
    endforeach()
    string(APPEND blocks "endmacro()\n")
  endforeach()
  list(JOIN components " " components_text)
  set(TRAJEX_PACKAGE_COMPONENTS "set(_trajex_available ${components_text})\n${blocks}")

  set(config_dir ${PROJECT_BINARY_DIR}/package)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/trajexConfig.cmake.in
    ${config_dir}/trajexConfig.cmake INSTALL_DESTINATION ${TRAJEX_INSTALL_CMAKEDIR})
  # Before 1.0 a minor version may change the C++ API, so 0.1 only satisfies requests for 0.1.x;
  # from 1.0 on, versions with the same major number are compatible.
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(compatibility SameMinorVersion)
  else()
    set(compatibility SameMajorVersion)
  endif()
  write_basic_package_version_file(${config_dir}/trajexConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY ${compatibility})
  install(FILES ${config_dir}/trajexConfig.cmake ${config_dir}/trajexConfigVersion.cmake
          DESTINATION ${TRAJEX_INSTALL_CMAKEDIR})
endfunction()
