# One gtest binary per core library; the folders mirror core/.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(quality)
add_subdirectory(search)
add_subdirectory(request)
