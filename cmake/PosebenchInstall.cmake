# The installable C++ package (docs/install.md): libraries, headers under include/posebench
# (same paths as in the source tree), the posebench binary, a CMake package config
# (find_package(posebench CONFIG), targets posebench::core, posebench::metrics, ...) and a
# pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(POSEBENCH_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/posebench)
# Library names in link order (dependants first), for the pkg-config file.
set_property(GLOBAL PROPERTY POSEBENCH_INSTALLED_LIBRARIES "")

# posebench_install_library(TARGET EXPORT_NAME): installs the static library as
# posebench::EXPORT_NAME and the headers of the calling folder (not *_test.h, not *testing*.h)
# under include/posebench/<folder>/, <folder> relative to the source tree (loaders/mat).
function(posebench_install_library target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT posebenchTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  list(FILTER headers EXCLUDE REGEX "(_test|testing)[^/]*\\.h$")
  list(TRANSFORM headers PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/posebench/${folder})
  set_property(GLOBAL APPEND PROPERTY POSEBENCH_INSTALLED_LIBRARIES ${target})
endfunction()

# The interface targets of PosebenchDependencies.cmake that installed libraries link.
function(posebench_install_interface target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT posebenchTargets)
endfunction()

# Called once, after every module: the export set, the package config and the pkg-config file.
function(posebench_install_package)
  install(EXPORT posebenchTargets NAMESPACE posebench:: DESTINATION ${POSEBENCH_CMAKE_INSTALL_DIR}
    FILE posebenchTargets.cmake)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/posebenchConfig.cmake.in
    ${PROJECT_BINARY_DIR}/posebenchConfig.cmake INSTALL_DESTINATION ${POSEBENCH_CMAKE_INSTALL_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/posebenchConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/posebenchConfig.cmake
    ${PROJECT_BINARY_DIR}/posebenchConfigVersion.cmake DESTINATION ${POSEBENCH_CMAKE_INSTALL_DIR})

  # pkg-config: static libraries, so every dependency is in Libs (not Libs.private). Libraries
  # are listed dependants first (the order of the add_subdirectory calls, reversed).
  get_property(libraries GLOBAL PROPERTY POSEBENCH_INSTALLED_LIBRARIES)
  list(REVERSE libraries)
  set(POSEBENCH_PC_LIBS "")
  foreach(lib ${libraries})
    string(APPEND POSEBENCH_PC_LIBS " -l${lib}")
  endforeach()
  set(opencv_libs "")
  foreach(module core imgproc imgcodecs dnn)
    string(APPEND opencv_libs " ${OPENCV_${module}_LIBRARY}")
  endforeach()
  set(POSEBENCH_PC_EXTRA "${opencv_libs} ${OpenMP_CXX_FLAGS}")
  set(POSEBENCH_PC_CFLAGS "-I${OPENCV_INCLUDE_DIR} ${OpenMP_CXX_FLAGS}")
  # Relocatable: the prefix is found from the .pc file's own folder (cmake --install --prefix).
  file(RELATIVE_PATH POSEBENCH_PC_PREFIX_FROM_PCFILEDIR
    /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/posebench.pc.in ${PROJECT_BINARY_DIR}/posebench.pc
    @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/posebench.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
