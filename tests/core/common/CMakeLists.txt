graspga_test_binary(core_common_tests LABEL unit
  SOURCES
    number_text_test.cc
    threads_test.cc
  LIBS graspga_common)
