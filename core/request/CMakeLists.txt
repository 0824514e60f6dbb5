# graspga_request: the request-field table (every front's fields, defaults and ranges), the
# plan parameters they set, and the run record a plan produces.
add_library(graspga_request
  request_table.cc
  plan_parameters.cc
  run_record.cc
)
target_link_libraries(graspga_request PUBLIC graspga_search)
set_target_properties(graspga_request PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_request request)

# Installation: the headers of every core library (the client's header includes the request's),
# under include/graspga/core/<library>/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${GRASPGA_INSTALL_INCLUDEDIR}/core
        FILES_MATCHING PATTERN "*.h")
