#pragma once
// Helpers for the tests that run the `basin` binary as a separate process (and kill it): spawning, waiting,
// file contents and folder listings.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace basin::test {

/// Exit code of `BASIN_CLI args` run through the shell (output discarded), -1 when it did not exit normally.
inline int run_cli(const std::string& args) {
  const int status = std::system((std::string(BASIN_CLI) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Exit code of `BASIN_CLI args` run through the shell, with its stderr in `*err` (stdout discarded); -1 when
/// it did not exit normally.
inline int run_cli(const std::string& args, std::string* err) {
  FILE* p = popen((std::string(BASIN_CLI) + " " + args + " 2>&1 >/dev/null").c_str(), "r");
  if (!p) return -1;
  err->clear();
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) err->append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts `BASIN_CLI args...` with stdout and stderr to /dev/null; returns its pid.
inline pid_t spawn_cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv_s{BASIN_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Waits for `pid`; returns its wait status.
inline int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

/// True when `pid` (a child) has exited; reaps it and stores its wait status.
inline bool exited(pid_t pid, int* status) {
  return waitpid(pid, status, WNOHANG) == pid;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Names of the entries of `dir`, sorted.
inline std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Threads of process `pid` now (the Threads line of /proc/PID/status); 0 where that cannot be read.
inline int thread_count(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, 8, "Threads:") == 0) return std::atoi(line.c_str() + 8);
  }
  return 0;
}

inline void sleep_ms(double ms) {
  std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms));
}

/// Seconds on a steady clock.
inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Ids of the processes whose parent is `pid` (from /proc/PID/stat); empty where /proc is absent.
inline std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> children;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    // pid (comm) state ppid ...: comm may hold spaces and parentheses, so read on from the last ')'.
    const size_t comm_end = stat.rfind(')');
    if (comm_end == std::string::npos) continue;
    std::istringstream rest(stat.substr(comm_end + 1));
    char state = 0;
    pid_t parent = 0;
    if (rest >> state >> parent && parent == pid) children.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return children;
}

/// Waits for the child `pid` while sampling its thread count every 0.2 ms; returns the largest count seen and
/// stores its wait status. OpenMP keeps its threads from the first parallel region until exit, so a run
/// of a few tenths of a second shows every thread it started.
inline int peak_threads(pid_t pid, int* status) {
  int peak = 0;
  while (!exited(pid, status)) {
    peak = std::max(peak, thread_count(pid));
    sleep_ms(0.2);
  }
  return peak;
}

}  // namespace basin::test
