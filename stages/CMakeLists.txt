# One library per stage. Each links only the stages and third-party libraries it uses.
set(PIPEGRASP_STAGES core frame parse kinematics collision fea evaluate optimise export)
foreach(stage ${PIPEGRASP_STAGES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
