cmake_minimum_required(VERSION 3.20)
project(isosweep VERSION 0.1.0 LANGUAGES C)

option(ISW_WITH_MPI "MPI master-worker scheduler" ON)
option(ISW_WERROR "Warnings are errors (CI)" OFF)
set(ISW_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
option(ISW_KPROF "Developer's profile of the kernel's SIMD step, printed at exit (kernel.c)" OFF)
set(ISW_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The team's shared/ folder (FEMA records for slow tests); absent is fine")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Flags travel with targets; CMAKE_C_FLAGS is never edited.
add_library(isw_flags INTERFACE)
target_compile_options(isw_flags INTERFACE -Wall -Wextra -Wshadow -Wconversion
  -Wstrict-prototypes -Wmissing-prototypes $<$<BOOL:${ISW_WERROR}>:-Werror>)
target_compile_definitions(isw_flags INTERFACE _POSIX_C_SOURCE=200809L)
# No FMA contraction anywhere (GCC's ISO mode already says so, Clang's default does not): the
# synthetic suite must be byte-identical on every machine, and the kernel's paths identical.
target_compile_options(isw_flags INTERFACE -ffp-contract=off)
if(ISW_SANITIZE)
  target_compile_options(isw_flags INTERFACE -fsanitize=${ISW_SANITIZE}
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(isw_flags INTERFACE -fsanitize=${ISW_SANITIZE})
endif()

find_package(OpenMP REQUIRED COMPONENTS C)
find_package(HDF5 REQUIRED COMPONENTS C HL)  # HL: dimension scales (H5DS) for the cube
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED) # the output lock's heartbeat (src/io/lock.c)
pkg_check_modules(HWLOC REQUIRED IMPORTED_TARGET hwloc)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
if(ISW_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()

# The git revision goes into every output file: taken at build time (not only at configure
# time), so a cube never names an older revision than the code that wrote it.
set(ISW_VERSION_ARGS -DSRC=${PROJECT_SOURCE_DIR} -DIN=${PROJECT_SOURCE_DIR}/src/version.h.in
  -DOUT=${PROJECT_BINARY_DIR}/generated/isosweep_version.h -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${ISW_VERSION_ARGS}
  -P ${PROJECT_SOURCE_DIR}/cmake/isw_version.cmake)
add_custom_target(isw_version
  COMMAND ${CMAKE_COMMAND} ${ISW_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/isw_version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/isosweep_version.h
  COMMENT "git revision" VERBATIM)

# Libraries, one per layer; dependencies point one way: cli -> par -> io -> core.
file(GLOB ISW_CORE_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.c)
file(GLOB ISW_IO_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.c)
file(GLOB ISW_PAR_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/par/*.c)
file(GLOB ISW_APP_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/*.c)
file(GLOB ISW_CLI_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)

add_library(isw_core STATIC ${ISW_CORE_SRC})
add_library(isw::core ALIAS isw_core)
target_include_directories(isw_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR}/src/core)
target_link_libraries(isw_core PUBLIC m PkgConfig::FFTW PkgConfig::GSL PkgConfig::XXHASH
  PRIVATE isw_flags)
# The kernel: SIMD pragmas without the OpenMP runtime, and no FMA contraction so that GCC,
# Clang and -march builds agree to the last bit; -O3 outside Debug builds (measured faster than -O2:
# docs/performance-history.md; it changes no result: no reassociation is allowed).
set(ISW_KERNEL_COPTS -fopenmp-simd -ffp-contract=off -fno-math-errno -fno-trapping-math
  $<$<NOT:$<CONFIG:Debug>>:-O3>)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/kernel.c PROPERTIES
  COMPILE_OPTIONS "${ISW_KERNEL_COPTS}")
# A target that compiles kernel.c into itself (its tests, bench/kstep.c) with the kernel's flags.
function(isw_kernel_inside target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
  target_compile_options(${target} PRIVATE ${ISW_KERNEL_COPTS})
endfunction()
if(ISW_KPROF)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/core/kernel.c APPEND PROPERTY COMPILE_DEFINITIONS ISW_KPROF)
endif()

# A layer may still be empty while the project grows: an empty layer is an interface library.
function(isw_layer name)
  if(ARGN)
    add_library(${name} STATIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
  endif()
endfunction()
macro(isw_link name)
  get_target_property(t ${name} TYPE)
  if(t STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${name} INTERFACE ${ARGN})
  else()
    target_link_libraries(${name} PUBLIC ${ARGN})
  endif()
endmacro()
macro(isw_private name)
  get_target_property(t ${name} TYPE)
  if(NOT t STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${name} PRIVATE isw_flags)
    target_include_directories(${name} PRIVATE ${PROJECT_BINARY_DIR}/generated
      ${PROJECT_SOURCE_DIR}/src/${ARGN})
  endif()
endmacro()

isw_layer(isw_io ${ISW_IO_SRC})
add_library(isw::io ALIAS isw_io)
isw_link(isw_io isw_core HDF5::HDF5 hdf5::hdf5_hl PkgConfig::INIH Threads::Threads)
isw_private(isw_io io)

isw_layer(isw_par ${ISW_PAR_SRC})
add_library(isw::par ALIAS isw_par)
isw_link(isw_par isw_io OpenMP::OpenMP_C PkgConfig::HWLOC)
isw_private(isw_par par)
if(ISW_WITH_MPI)
  isw_link(isw_par MPI::MPI_C)
endif()

# The application layer: the pipelines the commands call (job -> suite -> sweep -> cube, and
# the post-processing runs), so that a command only parses, calls and prints.
isw_layer(isw_app ${ISW_APP_SRC})
add_library(isw::app ALIAS isw_app)
isw_link(isw_app isw_par)
isw_private(isw_app app)

add_executable(isosweep ${ISW_CLI_SRC})
target_include_directories(isosweep PRIVATE ${PROJECT_BINARY_DIR}/generated
  ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(isosweep PRIVATE isw_app isw_flags)
target_compile_definitions(isosweep PRIVATE ISW_SHARED_DIR_DEFAULT="${ISW_SHARED_DIR}") # accuracy
# where report looks for tools/isw_plot.py (cmd_report.c)
target_compile_definitions(isosweep PRIVATE ISW_CONFIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISW_CONFIG_BINARY_DIR="${PROJECT_BINARY_DIR}" ISW_CONFIG_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")
# the users of generated/isosweep_version.h (cube attributes, --version, bench history)
add_dependencies(isw_io isw_version)
add_dependencies(isosweep isw_version)

# A developer's microbenchmark of the kernel's SIMD step (bench/kstep.c: kernel.c compiled in,
# with the kernel's flags; not installed).
add_executable(isw_bench_kstep ${PROJECT_SOURCE_DIR}/bench/kstep.c)
target_include_directories(isw_bench_kstep PRIVATE ${PROJECT_BINARY_DIR}/generated)
isw_kernel_inside(isw_bench_kstep)
target_link_libraries(isw_bench_kstep PRIVATE isw_core isw_flags)

# The man page, from the commands' own help texts (tools/mkman runs the binary just built).
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/man/isosweep.1
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
    sh ${PROJECT_SOURCE_DIR}/tools/mkman $<TARGET_FILE:isosweep>
    ${PROJECT_BINARY_DIR}/man/isosweep.1
  DEPENDS isosweep ${PROJECT_SOURCE_DIR}/tools/mkman COMMENT "man page isosweep.1" VERBATIM)
add_custom_target(isw_man ALL DEPENDS ${PROJECT_BINARY_DIR}/man/isosweep.1)

# The install: the program, its man page, the user docs, the example jobs and the plotting
# tools. No headers and no library: the layers' static libraries are the program's insides,
# not an API anyone is promised (the program and the HDF5 cube are the interface).
include(GNUInstallDirs)
install(TARGETS isosweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_BINARY_DIR}/man/isosweep.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
install(DIRECTORY jobs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isosweep/jobs
  FILES_MATCHING PATTERN "*.job")
# report finds isw_plot.py at BINDIR/../share/isosweep (cmd_report.c)
install(PROGRAMS tools/isw_plot.py tools/plot_spectra.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/isosweep)

# Tests: every tests/test_<name>.c is a unit test executable (label unit); tests/*.cmake
# register anything else (script tests, MPI tests, slow tests) with the helpers below.
include(CTest)
if(BUILD_TESTING)
  include(${PROJECT_SOURCE_DIR}/tests/isw_testing.cmake)
endif()
