# The Debian package of the install tree: `cpack --config build/CPackConfig.cmake` makes
# graspga_<version>_amd64.deb, installing into /usr (programs, the graspga Python package and
# command, the client library with its headers and CMake package, the Fast DDS profiles).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME graspga)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "graspga maintainers <graspga@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "4-finger force-closure grasp planning (genetic algorithm) as a Fast DDS service")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "graspga-server plans frictional force-closure grasps on objects given as surface points, "
  "ranked by the Ferrari-Canny epsilon, as a ROS 2-style DDS action; graspga-offline plans "
  "without DDS; graspga-optimum evaluates every grasp of a few hundred points for the "
  "certified best; the graspga command (Python) plans with live progress, records runs and "
  "serves the viewer's API. Includes the C++ client library (find_package(graspga)).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # graspga_<version>_<arch>.deb (no release number set)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the programs and the Python extension link, versioned, from
# dpkg-shlibdeps (dpkg-dev); then what no ELF file says: the Python package's interpreter
# (the extension is built for this one, cpython-311) and modules, and the duck's mesh.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(python_version ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
math(EXPR python_next_minor "${Python3_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "python3 (>= ${python_version}~), python3 (<< ${Python3_VERSION_MAJOR}.${python_next_minor}~), python3-numpy, python3-tqdm, python3-yaml, assimp-testmodels")
# What find_package(graspga) needs besides this package (the headers include theirs).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libfastrtps-dev, libfastcdr-dev, libeigen3-dev, libqhull-dev, cmake, g++")
include(CPack)
