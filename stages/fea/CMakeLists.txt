# FEA of the gripped pipe (objective O2) on CHOLMOD from SuiteSparse (Debian libsuitesparse-dev).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(pipegrasp_fea STATIC beam_model.cpp deformation.cpp)
target_include_directories(pipegrasp_fea SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(pipegrasp_fea
  PUBLIC pipegrasp_frame
  PRIVATE ${CHOLMOD_LIBRARY} pipegrasp_warnings)
