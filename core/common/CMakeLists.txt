# graspga_common: what every part of the method uses: the seeded RNG, enum names, threads,
# numbers as text.
add_library(graspga_common number_text.cc threads.cc)
target_include_directories(graspga_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga_common PUBLIC Threads::Threads)
set_target_properties(graspga_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_common common)
