cmake_minimum_required(VERSION 3.25)
project(mortonplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORTONPLAN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MORTONPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(MORTONPLAN_MORTON_IMPL "auto" CACHE STRING "Default Morton encoder of rrt-morton: auto (CPU detection), bmi2 or portable")
set_property(CACHE MORTONPLAN_MORTON_IMPL PROPERTY STRINGS auto bmi2 portable)
option(MORTONPLAN_FUZZ "Build the libFuzzer targets of fuzz/ and their CTest runs (label fuzz); clang only, the asan and fuzz presets turn it on" OFF)
option(MORTONPLAN_PCH "Precompile the heavy third-party headers (CLI11, nlohmann-json, GoogleTest) in the targets that use them in most of their files" ON)
option(MORTONPLAN_PYTHON "Build the Python module `mortonplan` (pybind11, docs/python.md) when pybind11 and the Python headers are found" ON)
option(MORTONPLAN_HW "Build the RTL testbenches of hw/ (Verilator >= 5) and their tests when Verilator is found" ON)
option(MORTONPLAN_WITH_OMPL "Build the OMPL peer planners (ompl-rrt; ompl-strrt with OMPL >= 1.6) when OMPL is found" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
# libkdtree++ (Debian libkdtree++-dev), header-only: the classic kd-tree (nn=classic). Only
# src/nn/detail/classic_kd_tree.cpp includes it (compiled as C++17, see mortonplan_area's CXX17).
find_path(MORTONPLAN_KDTREEPP_INCLUDE_DIR kdtree++/kdtree.hpp REQUIRED)
# FCL (Debian libfcl-dev) backs the `fcl` collision backend; linked privately to the collision area.
find_package(fcl REQUIRED)

set(MORTONPLAN_WARNINGS -Wall -Wextra -Wpedantic)

# One static library per area; `mortonplan` links them all. Dependencies (each arrow a PUBLIC link):
#   apps (the CLI), python -> eval -> service -> {planner, io}
#   planner -> {memo, nn, collision, morton};  memo -> {core, morton};  nn, collision, io -> core
#   peers (mortonplan_ompl, not installed) -> planner
#   morton -> nothing (standard library only);  core -> nothing
# The layering is enforced: in the build tree each area gets its own include root
# <build dir>/include/<area>/ holding only mortonplan/<area> (a symlink to
# include/mortonplan/<area>; core's root also holds the generated mortonplan/version.hpp), so a
# target sees the headers of its own area and of the areas it links, and an include that goes
# against the arrows fails to compile (tests/layering checks this). Installed, the headers are in
# one include/ as before (without the peer's).
set(MORTONPLAN_INCLUDE_ROOTS ${PROJECT_BINARY_DIR}/include)
function(mortonplan_include_root area out)
  set(root ${MORTONPLAN_INCLUDE_ROOTS}/${area})
  file(MAKE_DIRECTORY ${root}/mortonplan)
  if(NOT IS_SYMLINK ${root}/mortonplan/${area})
    file(REMOVE_RECURSE ${root}/mortonplan/${area})
  endif()
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/mortonplan/${area} ${root}/mortonplan/${area} SYMBOLIC)
  set(${out} ${root} PARENT_SCOPE)
endfunction()

# mortonplan_area(name DEPS ... [CXX17 files... [CXX17_INCLUDES dirs...]]): the static library of
# src/<name>/. CXX17 names sources (relative to src/<name>/) that must be compiled as C++17 (a
# dependency that is not valid C++20); they form an object library of their own, which sees only
# the area's include root and CXX17_INCLUDES (so they include std-only headers of the area), and
# whose objects go into the area's library.
function(mortonplan_area name)
  cmake_parse_arguments(A "" "" "DEPS;CXX17;CXX17_INCLUDES" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(cxx17_srcs)
  foreach(f ${A_CXX17})
    list(REMOVE_ITEM srcs ${PROJECT_SOURCE_DIR}/src/${name}/${f})
    list(APPEND cxx17_srcs ${PROJECT_SOURCE_DIR}/src/${name}/${f})
  endforeach()
  if(NOT srcs)  # header-only area (or not written yet)
    add_library(mortonplan_${name} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(mortonplan_${name} STATIC ${srcs})
    target_compile_options(mortonplan_${name} PRIVATE ${MORTONPLAN_WARNINGS})
    set(scope PUBLIC)
  endif()
  add_library(mortonplan::${name} ALIAS mortonplan_${name})
  mortonplan_include_root(${name} root)
  target_include_directories(mortonplan_${name} ${scope}
    $<BUILD_INTERFACE:${root}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(mortonplan_${name} ${scope} ${A_DEPS})
  if(cxx17_srcs)
    add_library(mortonplan_${name}_cxx17 OBJECT ${cxx17_srcs})
    target_include_directories(mortonplan_${name}_cxx17 PRIVATE ${root} ${A_CXX17_INCLUDES})
    target_compile_options(mortonplan_${name}_cxx17 PRIVATE ${MORTONPLAN_WARNINGS})
    set_target_properties(mortonplan_${name}_cxx17 PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
    target_sources(mortonplan_${name} PRIVATE $<TARGET_OBJECTS:mortonplan_${name}_cxx17>)
  endif()
  set_target_properties(mortonplan_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  list(APPEND MORTONPLAN_AREA_TARGETS mortonplan_${name})
  set(MORTONPLAN_AREA_TARGETS ${MORTONPLAN_AREA_TARGETS} PARENT_SCOPE)
endfunction()

mortonplan_area(core)
mortonplan_area(morton)
mortonplan_area(io DEPS mortonplan_core pugixml::pugixml)
mortonplan_area(collision DEPS mortonplan_core)
# Private: no FCL type in a public header (collision/detail/fcl_broad_phase.hpp is a pimpl). The
# static library still needs libfcl at link time, so the package config finds fcl too.
target_link_libraries(mortonplan_collision PRIVATE fcl)
mortonplan_area(nn DEPS mortonplan_core nanoflann::nanoflann
  CXX17 detail/classic_kd_tree.cpp CXX17_INCLUDES ${MORTONPLAN_KDTREEPP_INCLUDE_DIR})
mortonplan_area(memo DEPS mortonplan_core mortonplan_morton)
mortonplan_area(planner DEPS mortonplan_memo mortonplan_nn mortonplan_collision mortonplan_morton
  nlohmann_json::nlohmann_json)
mortonplan_area(service DEPS mortonplan_planner mortonplan_io nlohmann_json::nlohmann_json)
mortonplan_area(eval DEPS mortonplan_service Threads::Threads)
# Build time only: most of eval's and the CLI's files include nlohmann-json (and the CLI's CLI11);
# parsing them once per target instead of once per file saves about a fifth of a build.
if(MORTONPLAN_PCH)
  target_precompile_headers(mortonplan_eval PRIVATE <nlohmann/json.hpp>)
endif()

# mortonplan/version.hpp (the project version) is generated into core's include root.
configure_file(cmake/version.hpp.in ${MORTONPLAN_INCLUDE_ROOTS}/core/mortonplan/version.hpp @ONLY)

target_compile_definitions(mortonplan_planner PRIVATE MORTONPLAN_MORTON_DEFAULT="${MORTONPLAN_MORTON_IMPL}")

# The OMPL peer planners live in their own library so the core never depends on OMPL. OMPL is
# Debian's (1.5.2) unless another install is named: -DMORTONPLAN_OMPL_PREFIX=DIR (searched alone) or
# -DCMAKE_PREFIX_PATH=DIR (searched first), e.g. OMPL 2.0.2 from scripts/build-ompl2.sh. ompl-rrt
# builds with either; ompl-strrt (ST-RRT*) only with OMPL >= 1.6 (docs/ompl-peer.md).
set(MORTONPLAN_OMPL_PREFIX "" CACHE PATH "install prefix of the OMPL to build the peer planners against (empty: search the usual places)")
set(MORTONPLAN_HAVE_OMPL OFF)
set(MORTONPLAN_HAVE_OMPL_STRRT OFF)
if(MORTONPLAN_WITH_OMPL)
  if(MORTONPLAN_OMPL_PREFIX)
    find_package(ompl CONFIG QUIET PATHS ${MORTONPLAN_OMPL_PREFIX} NO_DEFAULT_PATH)
    if(NOT (ompl_FOUND OR OMPL_FOUND))
      message(FATAL_ERROR "MORTONPLAN_OMPL_PREFIX=${MORTONPLAN_OMPL_PREFIX}: no OMPL CMake package there (expected share/ompl/cmake/omplConfig.cmake)")
    endif()
  else()
    find_package(ompl QUIET)
  endif()
  if(ompl_FOUND OR OMPL_FOUND)
    set(MORTONPLAN_HAVE_OMPL ON)
    if(OMPL_VERSION VERSION_GREATER_EQUAL 1.6)
      set(MORTONPLAN_HAVE_OMPL_STRRT ON)
    endif()
  endif()
endif()
if(MORTONPLAN_HAVE_OMPL)
  # ompl-sst (ompl::control's SST with the point-mass model) builds with every OMPL found.
  set(ompl_srcs ${PROJECT_SOURCE_DIR}/src/peers/ompl_rrt.cpp ${PROJECT_SOURCE_DIR}/src/peers/ompl_sst.cpp
                ${PROJECT_SOURCE_DIR}/src/peers/detail/ompl_common.cpp
                ${PROJECT_SOURCE_DIR}/src/peers/detail/ompl_sst_spaces.cpp)
  if(MORTONPLAN_HAVE_OMPL_STRRT)
    list(APPEND ompl_srcs ${PROJECT_SOURCE_DIR}/src/peers/ompl_strrt.cpp)
  endif()
  add_library(mortonplan_ompl STATIC ${ompl_srcs})
  mortonplan_include_root(peers peers_root)
  target_include_directories(mortonplan_ompl PUBLIC ${peers_root} PRIVATE ${OMPL_INCLUDE_DIRS})
  # Debian's omplConfig lists boost/ode dev links that are not installed; libompl itself pulls
  # in its runtime dependencies, so link only it (the first entry: the library's path for 1.5,
  # the imported target ompl::ompl for 2.x).
  list(GET OMPL_LIBRARIES 0 MORTONPLAN_OMPL_LIBRARY)
  target_link_libraries(mortonplan_ompl PUBLIC mortonplan_planner PRIVATE ${MORTONPLAN_OMPL_LIBRARY})
  set_target_properties(mortonplan_ompl PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the Python module
  # Only what links the peer (the CLI, test_peers) sees the macros; the installed libraries and
  # headers do not depend on them.
  target_compile_definitions(mortonplan_ompl INTERFACE MORTONPLAN_HAVE_OMPL=1)
  target_compile_definitions(mortonplan_ompl PUBLIC MORTONPLAN_HAVE_OMPL_SST=1)
  if(MORTONPLAN_HAVE_OMPL_STRRT)
    target_compile_definitions(mortonplan_ompl PUBLIC MORTONPLAN_HAVE_OMPL_STRRT=1)
    message(STATUS "mortonplan: OMPL ${OMPL_VERSION} found (${ompl_DIR}), building ompl-rrt and ompl-strrt")
  else()
    message(STATUS "mortonplan: OMPL ${OMPL_VERSION} found (${ompl_DIR}), building ompl-rrt; ompl-strrt needs "
      "OMPL >= 1.6 (scripts/build-ompl2.sh, then -DMORTONPLAN_OMPL_PREFIX=...)")
  endif()
endif()

add_library(mortonplan INTERFACE)
add_library(mortonplan::mortonplan ALIAS mortonplan)
target_link_libraries(mortonplan INTERFACE ${MORTONPLAN_AREA_TARGETS})

file(GLOB app_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/apps/*.cpp)
if(NOT app_srcs)
  set(app_srcs ${PROJECT_SOURCE_DIR}/src/apps/main.cpp)
endif()
add_executable(mortonplan_cli ${app_srcs})
target_link_libraries(mortonplan_cli PRIVATE mortonplan_eval CLI11::CLI11)
if(MORTONPLAN_HAVE_OMPL)
  target_link_libraries(mortonplan_cli PRIVATE mortonplan_ompl)
  # An OMPL outside the system library directories (MORTONPLAN_OMPL_PREFIX) is found at run time
  # through the RPATH: the build tree's by default, the installed binary's through this (no
  # LD_LIBRARY_PATH needed; nothing is added for Debian's OMPL in /usr/lib).
  set_target_properties(mortonplan_cli PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
endif()
target_compile_definitions(mortonplan_cli PRIVATE MORTONPLAN_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  MORTONPLAN_INSTALLED_TOOLS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mortonplan/tools")
target_compile_options(mortonplan_cli PRIVATE ${MORTONPLAN_WARNINGS})
if(MORTONPLAN_PCH)
  target_precompile_headers(mortonplan_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
endif()
set_target_properties(mortonplan_cli PROPERTIES OUTPUT_NAME mortonplan)

# ---- Python module (docs/python.md) ---------------------------------------------------------
# `import mortonplan`: one extension module linking the static areas (and the OMPL peer), built
# into <build dir>/python. The Python is the system's (/usr/bin/python3: Debian's, whose numpy and
# pytest scripts/setup.sh installs) unless -DPython_EXECUTABLE=... names another; the module is
# installed into its dist-packages (MORTONPLAN_PYTHON_INSTALL_DIR, under the install prefix: with
# /usr/local, the prefix setup.sh installs to, and with /usr, the Debian package's, both are on
# Debian's sys.path).
set(MORTONPLAN_HAVE_PYTHON OFF)
if(MORTONPLAN_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(MORTONPLAN_HAVE_PYTHON ON)
    # NO_EXTRAS: no LTO (the areas are static archives built without it) and no stripping.
    pybind11_add_module(mortonplan_python MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/src/python/module.cpp
      ${PROJECT_SOURCE_DIR}/src/python/arguments.cpp ${PROJECT_SOURCE_DIR}/src/python/bindings.cpp)
    set_target_properties(mortonplan_python PROPERTIES OUTPUT_NAME mortonplan CXX_VISIBILITY_PRESET hidden
      VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
    target_link_libraries(mortonplan_python PRIVATE mortonplan_eval)
    target_compile_options(mortonplan_python PRIVATE ${MORTONPLAN_WARNINGS})
    if(MORTONPLAN_HAVE_OMPL)
      target_link_libraries(mortonplan_python PRIVATE mortonplan_ompl)
      set_target_properties(mortonplan_python PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
    endif()
    set(MORTONPLAN_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
      CACHE STRING "where the Python module is installed, relative to the install prefix")
    install(TARGETS mortonplan_python LIBRARY DESTINATION ${MORTONPLAN_PYTHON_INSTALL_DIR} COMPONENT python)
    message(STATUS "mortonplan: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "mortonplan: no Python module (needs pybind11-dev and python3-dev: scripts/setup.sh installs them)")
  endif()
endif()

# ---- install + exported package -------------------------------------------------------------
# The peer's header stays out: mortonplan_ompl is not installed.
install(DIRECTORY include/mortonplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN peers EXCLUDE)
install(FILES ${MORTONPLAN_INCLUDE_ROOTS}/core/mortonplan/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mortonplan)
install(TARGETS ${MORTONPLAN_AREA_TARGETS} mortonplan EXPORT mortonplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mortonplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mortonplan/tools)
install(EXPORT mortonplanTargets NAMESPACE mortonplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)
configure_package_config_file(cmake/mortonplanConfig.cmake.in ${PROJECT_BINARY_DIR}/mortonplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mortonplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mortonplanConfig.cmake ${PROJECT_BINARY_DIR}/mortonplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)

# ---- Debian package (docs/packaging.md) ------------------------------------------------------
# `cpack -G DEB` in the build directory: one package with the CLI, the static libraries, the
# headers, the CMake package, the plotting tools and the Python module, installed under /usr.
# Run-time libraries are found by dpkg-shlibdeps; the headers' and CMake package's dependencies
# (what mortonplanConfig.cmake finds) and the Python module's are named here.
set(CPACK_PACKAGE_NAME mortonplan)
set(CPACK_PACKAGE_VENDOR "mortonplan developers")
set(CPACK_PACKAGE_CONTACT "mortonplan developers <mortonplan@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "space-time path planning among moving obstacles on CommonRoad scenarios")
set(CPACK_PACKAGE_DESCRIPTION "RRT-family planners in (x, y, t) with exact continuous-time collision checking and the Morton-code memoization of Luo and Suh, with its hardware model; reads CommonRoad scenarios. Command-line tool, C++ library and CMake package, Python module.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(MORTONPLAN_DEB_DEPENDS "libpugixml-dev, nlohmann-json3-dev, libnanoflann-dev, libfcl-dev")
if(MORTONPLAN_HAVE_PYTHON)
  math(EXPR MORTONPLAN_PY_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
  string(APPEND MORTONPLAN_DEB_DEPENDS ", python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), "
    "python3 (<< ${Python_VERSION_MAJOR}.${MORTONPLAN_PY_NEXT_MINOR}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS ${MORTONPLAN_DEB_DEPENDS})
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, valgrind")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/mortonplan")
include(CPack)

# ---- tests ------------------------------------------------------------------------------------
if(MORTONPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MORTONPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- the Morton store as RTL (hw/, docs/hardware.md "RTL") -----------------------------------
set(MORTONPLAN_HAVE_HW OFF)
if(MORTONPLAN_HW)
  find_package(verilator 5 QUIET HINTS $ENV{VERILATOR_ROOT})
  find_program(MORTONPLAN_VERILATOR verilator)
  if(verilator_FOUND AND MORTONPLAN_VERILATOR)
    set(MORTONPLAN_HAVE_HW ON)
    add_subdirectory(hw)
    message(STATUS "mortonplan: RTL testbenches with Verilator ${verilator_VERSION}")
  else()
    message(STATUS "mortonplan: no RTL testbenches (needs verilator >= 5: scripts/setup.sh installs it)")
  endif()
endif()

# ---- fuzzing (docs/reliability.md) ------------------------------------------------------------
# libFuzzer comes with clang only. Its coverage instrumentation goes into mortonplan's own
# libraries, not the tests or the CLI; the fuzz targets link libFuzzer. The parsing areas (core,
# io, eval) get all of it (-fsanitize=fuzzer-no-link: edge counters and comparison tracing, which
# guides the mutations through number and name checks); the compute areas get the edge counters
# only: tracing every comparison of the collision, kd-tree and planner loops would slow the
# sanitizer tests, which run the same libraries, for little gain.
if(MORTONPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MORTONPLAN_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
      "-DCMAKE_CXX_COMPILER=clang++-15, or the asan preset")
  endif()
  foreach(t ${MORTONPLAN_AREA_TARGETS} mortonplan_nn_cxx17 mortonplan_ompl)
    if(TARGET ${t})
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "INTERFACE_LIBRARY")
        continue()
      elseif(t MATCHES "^mortonplan_(core|io|eval)$")
        target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
      else()
        target_compile_options(${t} PRIVATE -fsanitize-coverage=inline-8bit-counters,pc-table)
      endif()
    endif()
  endforeach()
  add_subdirectory(fuzz)
endif()
