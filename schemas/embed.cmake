# Writes embedded_schemas.{hpp,cpp}: each schema file's text keyed by its file name.
file(GLOB SCHEMAS ${SCHEMA_DIR}/*.schema.yaml)
list(SORT SCHEMAS)
file(MAKE_DIRECTORY ${OUT_DIR})
file(WRITE ${OUT_DIR}/embedded_schemas.hpp
"#pragma once\n#include <string_view>\nnamespace pipegrasp::schemas {\n"
"/// Text of the schema file `name` (e.g. \"order.schema.yaml\"), or empty if there is none.\n"
"std::string_view embedded_schema(std::string_view name);\n}\n")
set(body "#include \"schemas/embedded_schemas.hpp\"\n#include <array>\n#include <utility>\n")
string(APPEND body "namespace pipegrasp::schemas {\nnamespace {\n")
string(APPEND body "constexpr std::pair<std::string_view, std::string_view> kSchemas[] = {\n")
foreach(schema ${SCHEMAS})
  get_filename_component(name ${schema} NAME)
  file(READ ${schema} text)
  string(APPEND body "  {\"${name}\", R\"PGSCHEMA(${text})PGSCHEMA\"},\n")
endforeach()
string(APPEND body "};\n}  // namespace\n")
string(APPEND body "std::string_view embedded_schema(std::string_view name) {\n")
string(APPEND body "  for (const auto& [file, text] : kSchemas) if (file == name) return text;\n")
string(APPEND body "  return {};\n}\n}  // namespace pipegrasp::schemas\n")
file(WRITE ${OUT_DIR}/embedded_schemas.cpp "${body}")
