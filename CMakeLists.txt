cmake_minimum_required(VERSION 3.18)
project(flexode VERSION 0.1.0 LANGUAGES C)

# One project; every module is a subdirectory with its own CMakeLists.txt.
# Executables land in build/bin/ (the command-line contract of README.md).
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(FX_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FX_WERROR "Treat warnings as errors" OFF)
option(FX_FUZZ "Build the libFuzzer harnesses (clang; ASan + UBSan everywhere)" OFF)
option(FX_TSAN "Build with ThreadSanitizer (the frame writer thread)" OFF)

add_compile_options(-Wall -Wextra)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(FX_WERROR)
  add_compile_options(-Werror)
endif()
if(FX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FX_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FX_FUZZ needs clang: CC=clang cmake -DFX_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FX_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The one version number: project(VERSION) above -> flexode/version.h (the
# header, every --version, summary.json), flexode.pc and flexodeConfigVersion.cmake.
set(FX_GEN_INCLUDE ${CMAKE_BINARY_DIR}/include)
configure_file(cmake/version.h.in ${FX_GEN_INCLUDE}/flexode/version.h @ONLY)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(LIBCONFIG REQUIRED IMPORTED_TARGET libconfig)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

enable_testing()

# flex/ builds the core library, libflexode (world, bodies, thrusters,
# elements: ODE and GSL only); engine/ the application layer on top of it.
add_subdirectory(flex)
add_subdirectory(engine)
foreach(dir render scenarios tools bench tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# cmake --install build --prefix P: the library, headers, package files,
# executables, data, man pages, bash completion (cmake/install.cmake)
include(cmake/install.cmake)
