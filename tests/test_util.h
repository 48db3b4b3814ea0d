// Helpers shared by the tests: temporary folders, writing small files and
// running the `nullspace` app as a user would.
#ifndef NULLSPACE_TESTS_TEST_UTIL_H_
#define NULLSPACE_TESTS_TEST_UTIL_H_

#include <string>

namespace nullspace::test {

// A fresh empty folder under the system temp dir, removed at exit.
std::string TempDir();
// TempDir()/name, made if it is not there yet (with its parents).
std::string TempSubdir(const std::string& name);
// Writes `contents` to TempDir()/name and returns the path.
std::string WriteTempFile(const std::string& name, const std::string& contents);
bool FileExists(const std::string& path);
std::string ReadFile(const std::string& path);

struct AppResult {
  int status = -1;  // exit status; -1 when killed by a signal
  int signal = 0;   // the signal, when killed
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs `nullspace <arguments>` (a shell-quoted argument string).
AppResult RunApp(const std::string& arguments);
// As RunApp, with standard output and error on one pseudo-terminal (as in an
// interactive shell): `out` holds both, `err` is empty.
AppResult RunAppOnTerminal(const std::string& arguments);

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_TEST_UTIL_H_
