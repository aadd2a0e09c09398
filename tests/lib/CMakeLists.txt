# tests/lib/: the library and its outputs (label lib): the WebP movie of
# --video, the ParaView files of --vtk, the installed package (label install).
pkg_check_modules(WEBPDEMUX REQUIRED IMPORTED_TARGET libwebpdemux)
add_executable(test_webp test_webp.c)
target_link_libraries(test_webp PRIVATE fx_png PkgConfig::WEBPDEMUX)
target_include_directories(test_webp PRIVATE ${FX_TESTS_DIR})
# a 4 s tow at 10 fps: 41 frames, PNGs and the movie from one run
add_test(NAME lib_video_webp
         COMMAND bash -c "rm -rf out && FLEXODE_VIDEO=webp $<TARGET_FILE_DIR:flexode-tow>/flexode-tow --case 2 --duration 4 --fps 10 --frames --video --quiet --out out && $<TARGET_FILE:test_webp> out 41 10"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lib_video_webp PROPERTIES LABELS lib TIMEOUT 120)

# --vtk read back by VTK (Debian's python3-vtk9, for the system python):
# a 60 s case-2 tow (both panels break) sampled at 0.1 s, and 20 s of the
# sweeper's capture; tests/lib/vtk_check.py says what is compared with what
find_program(FX_SYS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(VTKCHK ${CMAKE_CURRENT_SOURCE_DIR}/vtk_check.py)
add_test(NAME lib_vtk_tow
         COMMAND bash -c "rm -rf vtk_tow && $<TARGET_FILE:flexode-tow> --case 2 --duration 60 --set run.sample_dt=0.1 --vtk --quiet --out vtk_tow && ${FX_SYS_PYTHON} ${VTKCHK} tow vtk_tow"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME lib_vtk_sweeper
         COMMAND bash -c "rm -rf vtk_sw && $<TARGET_FILE:flexode-sweeper> --duration 20 --set run.sample_dt=0.5 --vtk --quiet --out vtk_sw && ${FX_SYS_PYTHON} ${VTKCHK} sweeper vtk_sw"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lib_vtk_tow lib_vtk_sweeper PROPERTIES LABELS lib TIMEOUT 180)
# a frame body (no geoms) written as its bars: net_catch as it is, its frame
# moved, turned, CoM off the origin, 0.3 m bars, and the same as a string's
# two posts; 1.5 s (the can hits at 0.25 s: the frame moves and turns)
set(NC ${PROJECT_SOURCE_DIR}/scenarios/scenes/net_catch.cfg)
set(NCRUN "$<TARGET_FILE:flexode-run> ${NC} --duration 1.5 --set run.sample_dt=0.05 --vtk --quiet")
set(NCPOSE "--set bodies.net_frame.dims=4,0.3,0 --set bodies.net_frame.rot=0.1,0.2,-0.05")
add_test(NAME lib_vtk_frame
         COMMAND bash -c "rm -rf vtk_nc vtk_nc_pose vtk_nc_str && ${NCRUN} --out vtk_nc && ${FX_SYS_PYTHON} ${VTKCHK} frame vtk_nc && ${NCRUN} ${NCPOSE} --set bodies.net_frame.pos=0.5,0,0.3 --set bodies.net_frame.com=0.2,0.1,0.54 --out vtk_nc_pose && ${FX_SYS_PYTHON} ${VTKCHK} frame vtk_nc_pose && ${NCRUN} ${NCPOSE} --set bodies.net_frame.pos=0.3,0,0.1 --set membranes.net.shape=string --out vtk_nc_str && ${FX_SYS_PYTHON} ${VTKCHK} frame vtk_nc_str"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lib_vtk_frame PROPERTIES LABELS lib TIMEOUT 120)


# plugin mode in the tree: the example built against the build tree's
# library, against flexode-run on the same system as a scene
# (examples/ode_plugin/system.cfg) and tests/lib/plugin_ref.c (the same
# system built in C on fx_world_step); the negative control perturbs the thrust
add_executable(ode_plugin_example ${PROJECT_SOURCE_DIR}/examples/ode_plugin/main.c)
target_link_libraries(ode_plugin_example PRIVATE flexode)
target_include_directories(ode_plugin_example PRIVATE ${PROJECT_SOURCE_DIR}/include)
add_executable(plugin_ref plugin_ref.c)
target_link_libraries(plugin_ref PRIVATE flexode_static)
target_include_directories(plugin_ref PRIVATE ${PROJECT_SOURCE_DIR}/include)
add_test(NAME lib_plugin_tree
         COMMAND bash -c "$<TARGET_FILE:ode_plugin_example> 20 > ex.txt && $<TARGET_FILE:plugin_ref> 20 > ref.txt && $<TARGET_FILE:plugin_ref> 20 perturb > neg.txt && rm -rf run && $<TARGET_FILE:flexode-run> ${PROJECT_SOURCE_DIR}/examples/ode_plugin/system.cfg --quiet --out run && tail -n +2 run/timeseries.csv | tr , ' ' > run.txt && ${FX_SYS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_plugin.py ex.txt run.txt && ${FX_SYS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_plugin.py ex.txt ref.txt && ${FX_SYS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_plugin.py ex.txt neg.txt --expect-differ"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(lib_plugin_tree PROPERTIES LABELS lib TIMEOUT 120)

# the public headers alone, in C11 and C++11; a C++ program through them
# (not in the sanitizer build: the program links libflexode.so by hand)
if(NOT FX_SANITIZE)
  add_test(NAME lib_headers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/headers_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(lib_headers PROPERTIES LABELS lib TIMEOUT 120)
endif()

# the installed package, built outside the tree (label install). Not in the
# sanitizer build: its libflexode needs the sanitizer runtimes, which a user's
# plain `cc $(pkg-config ...)` does not link.
if(NOT FX_SANITIZE)
  add_test(NAME lib_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:plugin_ref> ${FX_SYS_PYTHON})
  set_tests_properties(lib_install PROPERTIES LABELS install TIMEOUT 300)
endif()

fx_scale_timeouts()
