// Helpers for the application tests: the case files, scratch folders, running the real binary.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace gearopt::testing {

inline std::filesystem::path casePath(const std::string& file) {
  return std::filesystem::path(GEAROPT_SOURCE_DIR) / "configs" / "gears" / file;
}

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh folder per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("gearopt-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Replaces the first line starting with `prefix` by `replacement` (a legacy file edit).
inline std::string replaceLine(const std::string& text, const std::string& prefix, const std::string& replacement) {
  std::istringstream in(text);
  std::string out;
  bool done = false;
  for (std::string line; std::getline(in, line);) {
    if (!done && line.rfind(prefix, 0) == 0) {
      line = replacement;
      done = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(done) << "no line starts with '" << prefix << "'";
  return out;
}

// Removes physical line `number` (1-based).
inline std::string removeLine(const std::string& text, int number) {
  std::istringstream in(text);
  std::string out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    if (++n != number) out += line + "\n";
  }
  return out;
}

struct RunResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

inline std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs the built gearopt with `args` in folder `cwd`, capturing both streams.
inline RunResult runGearopt(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  const auto outFile = cwd / ".stdout";
  const auto errFile = cwd / ".stderr";
  std::string command("cd ");
  command.append(shellQuote(cwd.string())).append(" && ").append(shellQuote(GEAROPT_BINARY));
  for (const auto& arg : args) command.append(" ").append(shellQuote(arg));
  command.append(" >").append(shellQuote(outFile.string())).append(" 2>").append(shellQuote(errFile.string()));
  const int status = std::system(command.c_str());
  RunResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readFile(outFile);
  result.err = readFile(errFile);
  std::filesystem::remove(outFile);
  std::filesystem::remove(errFile);
  return result;
}

}  // namespace gearopt::testing
