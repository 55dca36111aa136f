#include "tests/cli_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace posebench::testing_support {
namespace {

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

CliResult RunPosebench(const std::vector<std::string>& args) {
  const char* bin = std::getenv("POSEBENCH_BIN");
  CliResult result;
  if (bin == nullptr) {
    result.err = "POSEBENCH_BIN is not set (run the test through ctest)";
    return result;
  }
  static int counter = 0;
  const std::string base = std::filesystem::path(::testing::TempDir()) /
                           ("cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::string command = Quote(bin);
  for (const std::string& a : args) command += " " + Quote(a);
  command += " >" + Quote(base + ".out") + " 2>" + Quote(base + ".err");
  const int status = std::system(command.c_str());
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = Slurp(base + ".out");
  result.err = Slurp(base + ".err");
  return result;
}

}  // namespace posebench::testing_support
