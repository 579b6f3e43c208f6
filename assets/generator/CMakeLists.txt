# tangible_generate: the demo-creature builder (designs, implicit-surface meshing, skinning, clips).
file(GLOB TANGIBLE_GENERATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tangible_generate ${TANGIBLE_GENERATOR_SOURCES})
target_include_directories(tangible_generate PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tangible_generate PRIVATE tangible_core tangible_io)
