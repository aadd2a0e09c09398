# flex/: flexible elements (modal appendage, tethers, membrane, compliant
# contact) and, with engine/fx.c, world.c and shaper.c, the core library
# libflexode: what an ODE program links to add our elements to its own
# bodies and loop. It depends on ODE, GSL and libm only (no libconfig, cairo,
# cJSON: those are the application layer's, engine/CMakeLists.txt).
#
# One set of objects, position-independent, goes into both libflexode.so
# (SONAME libflexode.so.<major>) and libflexode.a. -fno-semantic-interposition
# lets GCC inline and call directly within the library despite -fPIC (the
# executables link the static library, so the run loop costs what it did).
file(GLOB FX_FLEX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
set(FX_CORE_SOURCES ${FX_FLEX_SOURCES}
    ${PROJECT_SOURCE_DIR}/engine/fx.c ${PROJECT_SOURCE_DIR}/engine/world.c)
if(EXISTS ${PROJECT_SOURCE_DIR}/engine/shaper.c)
  list(APPEND FX_CORE_SOURCES ${PROJECT_SOURCE_DIR}/engine/shaper.c)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/engine/plugin.c)
  list(APPEND FX_CORE_SOURCES ${PROJECT_SOURCE_DIR}/engine/plugin.c)
endif()
add_library(flexode_obj OBJECT ${FX_CORE_SOURCES})
set_target_properties(flexode_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(flexode_obj PRIVATE -fno-semantic-interposition)
# public headers in include/flexode/ (installed there; #include "world.h" keeps
# working in the tree through include/flexode on the path), the generated
# flexode/version.h in the build tree
set(FX_CORE_INCLUDES ${PROJECT_SOURCE_DIR}/include/flexode ${PROJECT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine ${FX_GEN_INCLUDE})
target_include_directories(flexode_obj PUBLIC ${FX_CORE_INCLUDES})
target_link_libraries(flexode_obj PUBLIC PkgConfig::ODE PkgConfig::GSL m)

add_library(flexode SHARED $<TARGET_OBJECTS:flexode_obj>)
add_library(flexode_static STATIC $<TARGET_OBJECTS:flexode_obj>)
set_target_properties(flexode PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(flexode_static PROPERTIES OUTPUT_NAME flexode)
foreach(t flexode flexode_static)
  foreach(d ${FX_CORE_INCLUDES})
    target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${d}>)
  endforeach()
  target_link_libraries(${t} PUBLIC PkgConfig::ODE PkgConfig::GSL m)
endforeach()

# The membrane's edge and node loops vectorize only at -O3, its sqrt only
# without errno (never read; results unchanged to the bit): docs/sweeper.md, benchmark.
set_source_files_properties(membrane.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
# The lumped tether's chain (flex/tether_lumped.c): the same, for its node
# loops and the block-tridiagonal solve (same bits: docs/performance.md).
set_source_files_properties(tether_lumped.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
# The step's own code in every tow (the coupled modal solve, the spring
# tether, the world's force and state passes): -O3 unrolls the short fixed
# loops, -fno-math-errno makes sqrt one instruction. Neither changes a result
# (no FMA contraction on the x86-64 baseline, no reassociation): the tow's
# outputs stay byte-identical (bench/tow, README "Benchmarks").
set_source_files_properties(modal.c tether.c ${PROJECT_SOURCE_DIR}/engine/world.c
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")

# The name the other folders link: the core plus the application layer, as before.
add_library(fx_flex INTERFACE)
target_link_libraries(fx_flex INTERFACE fx_engine)
