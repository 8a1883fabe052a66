# The schemas are compiled into the program so that the loader enforces exactly these files,
# wherever pipegrasp runs from.
file(GLOB PIPEGRASP_SCHEMA_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.schema.yaml)
set(generated_dir ${CMAKE_BINARY_DIR}/generated/schemas)
add_custom_command(
  OUTPUT ${generated_dir}/embedded_schemas.cpp ${generated_dir}/embedded_schemas.hpp
  COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${generated_dir} -DSCHEMA_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${PIPEGRASP_SCHEMA_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding schemas"
  VERBATIM)
add_library(pipegrasp_schemas STATIC ${generated_dir}/embedded_schemas.cpp)
target_include_directories(pipegrasp_schemas PUBLIC ${CMAKE_BINARY_DIR}/generated)
