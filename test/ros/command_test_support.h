// The CLI tests' fixture: a scratch folder of the test's own and the built `tsa` run in it.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace tsa_test {

class CommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("tsa_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// A file in the scratch folder.
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  /// Runs `tsa <arguments>`, returns its exit code; stdout and stderr land in out.txt and err.txt.
  int Run(const std::string& arguments) const {
    const std::string command = std::string(TSA_TOOL) + " " + arguments + " >" + Path("out.txt") + " 2>" + Path("err.txt");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// A file of the scratch folder, whole.
  std::string Read(const std::string& name) const { return ReadFile(Path(name)); }

  static std::string ReadFile(const std::string& path) {
    std::ifstream file(path);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
  }

  std::filesystem::path dir_;
};

}  // namespace tsa_test
