// Child processes for the tests that drive a binary (isoring itself, headless Chromium).
#pragma once

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace isoring::testing {

// Starts args[0] (a path) with args; `output` (optional) receives the child's stdout and stderr.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& output = {}) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!output.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

// The exit code, or 128 + the signal that ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first executable called `name` on PATH, or empty.
// A finished command: its exit code, what it said (stdout and stderr together) and its wall time.
struct Ran {
  int code;
  std::string said;
  double seconds;
};

// Runs `args` (the program first) with its output in a numbered file under `dir`, and waits.
inline Ran run_command(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  static int count = 0;
  const std::filesystem::path out = dir / ("said-" + std::to_string(count++) + ".txt");
  const auto start = std::chrono::steady_clock::now();
  const int code = wait_exit(spawn(args, out));
  return {code, read_text(out), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

// The isoring binary with `args`.
inline Ran isoring_run(std::vector<std::string> args, const std::filesystem::path& dir) {
  args.insert(args.begin(), ISORING_BINARY);
  return run_command(args, dir);
}

// A sweep folder's rows as results.jsonl holds them.
// The whole rows of a sweep's results.jsonl. A sweep that is still running may be mid-append, so a last
// line without its newline is not a row yet; any other line that does not parse fails the test.
inline std::vector<nlohmann::json> sweep_rows(const std::filesystem::path& sweep) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(sweep / "results.jsonl");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t at = 0, end; (end = text.find('\n', at)) != std::string::npos; at = end + 1)
    if (end > at) rows.push_back(nlohmann::json::parse(text.substr(at, end - at)));
  return rows;
}

inline std::filesystem::path find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(p)) return p;
  }
  return {};
}

}  // namespace isoring::testing
