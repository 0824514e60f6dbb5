# Install-tree layout and the helper that puts a library into the exported package
# (graspgaConfig.cmake, `find_package(graspga)`). Every public header goes under
# include/graspga with the layout the sources include it by ("graspga_client.h",
# "protocol/goal_conversion.h", "core/request/plan_parameters.h", the IDL's "graspga.h").
include(GNUInstallDirs)
set(GRASPGA_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/graspga)
set(GRASPGA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspga)
# Beside the interpreter's own dist-packages on Debian (/usr/lib/python3/dist-packages).
set(GRASPGA_INSTALL_PYTHONDIR lib/python3/dist-packages)

# graspga_export_library(TARGET NAME): installs the library as graspga::NAME in the export set
# graspgaTargets. Its include directories (build-tree paths, set where it is defined) are kept
# for the build tree only; installed, it uses include/graspga.
function(graspga_export_library target name)
  foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(dirs ${target} ${property})
    if(NOT dirs)
      continue()
    endif()
    set(wrapped)
    foreach(dir IN LISTS dirs)
      if(dir MATCHES "^\\$<")
        list(APPEND wrapped "${dir}")  # already says where it applies
      else()
        list(APPEND wrapped "$<BUILD_INTERFACE:${dir}>")
      endif()
    endforeach()
    if(property STREQUAL "INTERFACE_INCLUDE_DIRECTORIES")
      list(APPEND wrapped "$<INSTALL_INTERFACE:${GRASPGA_INSTALL_INCLUDEDIR}>")
    endif()
    set_property(TARGET ${target} PROPERTY ${property} "${wrapped}")
  endforeach()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT graspgaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
