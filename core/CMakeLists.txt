# core: pure animation and optimisation code. Eigen only; CGAL and CBC each live in one
# translation unit behind our own header (delaunay_2d.cpp, ilp_solver.cpp). No GL, window,
# file format or serial port: nothing else of ours and none of those libraries is linked here.
file(GLOB_RECURSE TANGIBLE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_core STATIC ${TANGIBLE_CORE_SOURCES})
target_include_directories(tangible_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible_core PUBLIC Eigen3::Eigen Threads::Threads
                                    PRIVATE CGAL::CGAL PkgConfig::CBC)
