pipegrasp_add_test(fea_test
  SOURCES fea_element_test.cpp fea_closed_form_test.cpp fea_solver_test.cpp
  LIBS pipegrasp_fea Threads::Threads)
# Its own executable: it replaces malloc to count allocations, which a sanitizer's allocator
# forbids, so sanitizer builds leave it out.
if(NOT PIPEGRASP_SANITIZE)
  pipegrasp_add_test(fea_alloc_test SOURCES fea_alloc_test.cpp LIBS pipegrasp_fea)
endif()
