#include "core/safe_path.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace pipegrasp {
namespace {

namespace fs = std::filesystem;

class SafePath : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("pipegrasp-safe-path-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "jobs" / "robots");
    fs::create_directories(root_ / "outside");
    std::ofstream(root_ / "jobs" / "robots" / "r.yaml") << "x: 1\n";
    std::ofstream(root_ / "outside" / "secret.yaml") << "x: 1\n";
    fs::create_symlink(root_ / "outside" / "secret.yaml", root_ / "jobs" / "link.yaml");
    order_ = (root_ / "jobs" / "order.yaml").string();
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string resolve(const std::string& reference) {
    const Document doc = Document::parse_unchecked("robot: '" + reference + "'\n", order_);
    try {
      return resolve_reference(root_field(doc)["robot"], allowed_root_for(order_)).string();
    } catch (const InputError& e) {
      return std::string("error: ") + e.message();
    }
  }

  fs::path root_;
  std::string order_;
};

TEST_F(SafePath, ResolvesInsideTheJobsTree) {
  EXPECT_EQ(allowed_root_for(order_), fs::canonical(root_ / "jobs"));
  EXPECT_EQ(resolve("robots/r.yaml"), fs::canonical(root_ / "jobs/robots/r.yaml").string());
  EXPECT_EQ(resolve("robots/../robots/r.yaml"), fs::canonical(root_ / "jobs/robots/r.yaml").string());
}

TEST_F(SafePath, RefusesEverythingOutside) {
  EXPECT_EQ(resolve("../outside/secret.yaml").rfind("error: path '../outside/secret.yaml' leaves the allowed directory", 0), 0u);
  EXPECT_EQ(resolve("../../etc/passwd").rfind("error: path '../../etc/passwd' leaves", 0), 0u);
  EXPECT_EQ(resolve("/etc/passwd").rfind("error: path '/etc/passwd' leaves", 0), 0u);
  EXPECT_EQ(resolve("link.yaml").rfind("error: path 'link.yaml' leaves", 0), 0u);  // symlink out
  EXPECT_EQ(resolve("robots/none.yaml"), "error: file not found: 'robots/none.yaml'");
  EXPECT_EQ(resolve("robots"), "error: not a regular file: 'robots'");
}

}  // namespace
}  // namespace pipegrasp
