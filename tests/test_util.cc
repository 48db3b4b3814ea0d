#include "tests/test_util.h"

#include <pty.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace nullspace::test {

std::string TempDir() {
  static const std::string dir = [] {
    std::string pattern = "/tmp/nullspace_test.XXXXXX";
    char* made = mkdtemp(pattern.data());
    std::string path = made ? made : "/tmp";
    static std::string to_remove;
    to_remove = path;
    std::atexit([] {
      if (std::getenv("NULLSPACE_KEEP_TEST_FILES") == nullptr) {
        std::system(("rm -rf '" + to_remove + "'").c_str());
      }
    });
    return path;
  }();
  return dir;
}

std::string TempSubdir(const std::string& name) {
  const std::string dir = TempDir() + "/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteTempFile(const std::string& name,
                          const std::string& contents) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out << contents;
  return path;
}

bool FileExists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

AppResult RunApp(const std::string& arguments) {
  static int counter = 0;
  const std::string stem = TempDir() + "/app." + std::to_string(getpid()) +
                           "." + std::to_string(counter++);
  const std::string command = std::string(NULLSPACE_APP) + " " + arguments +
                              " > " + stem + ".out 2> " + stem + ".err";
  const int raw = std::system(command.c_str());
  AppResult result;
  if (raw != -1 && WIFEXITED(raw)) {
    result.status = WEXITSTATUS(raw);
    // The shell reports a child killed by a signal as 128 + signal.
    if (result.status > 128) {
      result.signal = result.status - 128;
      result.status = -1;
    }
  } else if (raw != -1 && WIFSIGNALED(raw)) {
    result.signal = WTERMSIG(raw);
  }
  result.out = ReadFile(stem + ".out");
  result.err = ReadFile(stem + ".err");
  return result;
}

AppResult RunAppOnTerminal(const std::string& arguments) {
  const std::string command = std::string(NULLSPACE_APP) + " " + arguments;
  int terminal = -1;
  const pid_t child = forkpty(&terminal, nullptr, nullptr, nullptr);
  AppResult result;
  if (child < 0) return result;
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Read until the child closes the terminal (EIO on Linux).
  char buffer[4096];
  for (;;) {
    const ssize_t got = read(terminal, buffer, sizeof(buffer));
    if (got > 0) {
      result.out.append(buffer, static_cast<size_t>(got));
    } else if (got < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(terminal);
  int raw = 0;
  pid_t waited;
  while ((waited = waitpid(child, &raw, 0)) < 0 && errno == EINTR) {
  }
  if (waited == child) {
    if (WIFEXITED(raw)) result.status = WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) result.signal = WTERMSIG(raw);
  }
  return result;
}

}  // namespace nullspace::test
