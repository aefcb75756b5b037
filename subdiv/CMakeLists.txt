# subdiv: Catmull-Clark refinement, limit masks, exact (Stam) limit evaluation, differential geometry.
file(GLOB SUBDIV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(subdiv STATIC ${SUBDIV_SOURCES})
target_include_directories(subdiv PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(subdiv PUBLIC mesh Eigen3::Eigen TBB::tbb Threads::Threads)
