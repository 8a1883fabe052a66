# The memo store: content hashes for cache keys and the SQLite store of evaluations.
# It knows nothing of stages or the CLI, so tools and tests can use it on its own.
find_package(SQLite3 3.24 REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash>=0.8)

add_library(pipegrasp_cache STATIC content_hash.cpp memo_store.cpp)
# The repository root is the include root: #include "cache/memo_store.hpp".
target_include_directories(pipegrasp_cache PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pipegrasp_cache
  PRIVATE SQLite::SQLite3 PkgConfig::XXHASH Threads::Threads pipegrasp_warnings)
