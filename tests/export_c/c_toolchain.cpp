// SPDX-License-Identifier: GPL-3.0-or-later
#include "c_toolchain.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace fuzzynav::test {

ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& cwd) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) throw std::runtime_error("pipe failed");
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw std::runtime_error("pipe failed");
  }
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (std::string& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  ProcessResult result;
  bool out_open = true, err_open = true;
  char buffer[65536];
  while (out_open || err_open) {
    pollfd fds[2];
    int n = 0;
    if (out_open) fds[n++] = {out_pipe[0], POLLIN, 0};
    if (err_open) fds[n++] = {err_pipe[0], POLLIN, 0};
    if (poll(fds, static_cast<nfds_t>(n), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < n; ++i) {
      if (!fds[i].revents) continue;
      const ssize_t k = read(fds[i].fd, buffer, sizeof buffer);
      const bool is_out = fds[i].fd == out_pipe[0];
      if (k <= 0) {
        close(fds[i].fd);
        (is_out ? out_open : err_open) = false;
      } else {
        (is_out ? result.out : result.err).append(buffer, static_cast<std::size_t>(k));
      }
    }
  }
  if (out_open) close(out_pipe[0]);
  if (err_open) close(err_pipe[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

namespace {

bool runs(const std::string& path) {
  try {
    return run_process({path, "--version"}).exit_code == 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::optional<CCompiler> find_c_compiler(const std::string& family) {
  std::vector<std::string> candidates;
  const char* env = std::getenv(family == "gcc" ? "FUZZYNAV_TEST_GCC" : "FUZZYNAV_TEST_CLANG");
  if (env != nullptr && *env != '\0') candidates.push_back(env);
#ifdef FUZZYNAV_GCC
  if (family == "gcc" && std::string(FUZZYNAV_GCC).find("NOTFOUND") == std::string::npos)
    candidates.push_back(FUZZYNAV_GCC);
#endif
#ifdef FUZZYNAV_CLANG
  if (family == "clang" && std::string(FUZZYNAV_CLANG).find("NOTFOUND") == std::string::npos)
    candidates.push_back(FUZZYNAV_CLANG);
#endif
  candidates.push_back(family);
  for (int version = 20; version >= 10; --version)
    candidates.push_back(family + "-" + std::to_string(version));
  for (const std::string& candidate : candidates)
    if (runs(candidate)) return CCompiler{family, candidate};
  return std::nullopt;
}

std::vector<std::string> strict_c99_flags() {
  return {"-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"};
}

ProcessResult compile_c(const CCompiler& compiler, const std::vector<std::filesystem::path>& sources,
                        const std::filesystem::path& executable, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{compiler.path};
  for (const std::string& flag : strict_c99_flags()) argv.push_back(flag);
  argv.insert(argv.end(), extra.begin(), extra.end());
  for (const auto& source : sources) argv.push_back(source.string());
  argv.push_back("-o");
  argv.push_back(executable.string());
  argv.push_back("-lm");
  return run_process(argv);
}

}  // namespace fuzzynav::test
