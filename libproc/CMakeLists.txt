file(GLOB_RECURSE PROC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE PROC_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/proc/*.hpp)

add_library(proc ${PROC_SOURCES} ${PROC_HEADERS})
add_library(proc::proc ALIAS proc)
target_include_directories(proc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(proc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(proc PUBLIC cxx_std_20)
target_link_libraries(proc
  PUBLIC glm::glm TBB::tbb
  PRIVATE $<BUILD_INTERFACE:proc_warnings> $<BUILD_INTERFACE:proc_fp>
          nlohmann_json::nlohmann_json OpenMeshCore OpenMeshTools TinyGLTF::TinyGLTF
          PkgConfig::OPENEXR PNG::PNG ${CMAKE_DL_LIBS} kissfft::kissfft-float hwy::hwy embree)
target_link_libraries(proc PUBLIC $<BUILD_INTERFACE:proc_sanitize>)

# OpenImageIO as a plugin loaded on first use (see src/io/oiio_plugin_api.hpp):
# linking it costs every process ~0.4 s of relocations. The sanitizer presets
# link it instead: LeakSanitizer's exit-time scan crashes on OpenImageIO's
# threads when the library came in through dlopen.
option(PROC_OIIO_PLUGIN "Load OpenImageIO as a plugin (libproc_oiio.so) instead of linking it" ON)
include(GNUInstallDirs)
if(PROC_OIIO_PLUGIN)
  add_library(proc_oiio MODULE plugin/oiio_plugin.cpp)
  target_link_libraries(proc_oiio PRIVATE PkgConfig::OIIO $<BUILD_INTERFACE:proc_warnings> $<BUILD_INTERFACE:proc_sanitize>)
  set_target_properties(proc_oiio PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
  add_dependencies(proc proc_oiio)
  set_source_files_properties(src/io/image.cpp PROPERTIES COMPILE_DEFINITIONS
    "PROC_OIIO_PLUGIN_BUILD=\"$<TARGET_FILE:proc_oiio>\";PROC_OIIO_PLUGIN_INSTALL=\"${CMAKE_INSTALL_FULL_LIBDIR}/libproc_oiio.so\"")
  install(TARGETS proc_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
else()
  target_sources(proc PRIVATE plugin/oiio_plugin.cpp)
  target_link_libraries(proc PRIVATE PkgConfig::OIIO)
  set_source_files_properties(src/io/image.cpp PROPERTIES COMPILE_DEFINITIONS PROC_OIIO_LINKED=1)
endif()
set_target_properties(proc PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
install(TARGETS proc EXPORT procTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/proc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT procTargets NAMESPACE proc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proc)
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/procConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(glm)\nfind_dependency(TBB)\n"
  "include(\${CMAKE_CURRENT_LIST_DIR}/procTargets.cmake)\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/procConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/procConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/procConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proc)
