# flex/: flexible elements (modal appendage, tethers, membrane, compliant contact).
file(GLOB FX_FLEX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(fx_flex STATIC ${FX_FLEX_SOURCES})
target_include_directories(fx_flex PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_flex PUBLIC fx_engine PkgConfig::GSL)
# The membrane's edge and node loops vectorize only at -O3, its sqrt only
# without errno (never read; results unchanged to the bit): docs/sweeper.md, benchmark.
set_source_files_properties(membrane.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
