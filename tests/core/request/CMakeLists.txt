graspga_test_binary(core_request_tests LABEL unit
  SOURCES
    request_table_test.cc
    run_record_test.cc
  LIBS graspga_request)
