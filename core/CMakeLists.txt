# The method itself, one library per concern, each depending only on those below it:
#   common <- geometry <- quality <- search <- request
# Pure C++ over Eigen (and reentrant Qhull inside quality); no transport, no file formats, no
# global state. scripts/check-architecture.py fails the build's tests on an upward include.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(quality)
add_subdirectory(search)
add_subdirectory(request)
