// SPDX-License-Identifier: GPL-3.0-or-later
#include "run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

namespace fuzzynav::test {

std::string fuzzynav_path() { return FUZZYNAV_PROGRAM; }
std::string source_dir() { return FUZZYNAV_SOURCE_DIR; }

namespace {
// A folder of temporary files, removed when the process ends (static storage).
struct ProcessFolder {
  std::filesystem::path path;
  ~ProcessFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
}  // namespace

std::filesystem::path fresh_directory(const std::string& prefix, const std::string& name) {
  static std::map<std::string, std::unique_ptr<ProcessFolder>> folders;
  auto& folder = folders[prefix];
  if (!folder) {
    folder = std::make_unique<ProcessFolder>();
    folder->path =
        std::filesystem::temp_directory_path() / ("fuzzynav_" + prefix + "_" + std::to_string(::getpid()));
  }
  const std::filesystem::path dir = folder->path / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

namespace {

RunResult run_program(const std::vector<std::string>& args, const std::string& input, const std::string& cwd,
                      const std::string& stdout_file, long long file_size_limit = -1) {
  int in_pipe[2], out_pipe[2], err_pipe[2];
  if (pipe(in_pipe) || pipe(out_pipe) || pipe(err_pipe)) throw std::runtime_error("pipe failed");
  const std::string program = fuzzynav_path();
  const std::string directory = cwd.empty() ? source_dir() : cwd;
  std::vector<std::string> argv_storage{program};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(in_pipe[0], 0);
    if (stdout_file.empty()) {
      dup2(out_pipe[1], 1);
    } else {
      const int fd = open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) _exit(126);
      dup2(fd, 1);
      close(fd);
    }
    dup2(err_pipe[1], 2);
    for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    if (file_size_limit >= 0) {
      // A disk that fills up: writes past the limit fail with EFBIG (SIGXFSZ ignored, as exec
      // keeps it) instead of killing the process.
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{static_cast<rlim_t>(file_size_limit), static_cast<rlim_t>(file_size_limit)};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    if (chdir(directory.c_str()) != 0) _exit(127);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(in_pipe[0]);
  close(out_pipe[1]);
  close(err_pipe[1]);

  RunResult result;
  std::size_t written = 0;
  int in_fd = in_pipe[1];
  if (input.empty()) {
    close(in_fd);
    in_fd = -1;
  } else {
    fcntl(in_fd, F_SETFL, O_NONBLOCK);
  }
  bool out_open = true, err_open = true;
  char buffer[65536];
  while (out_open || err_open) {
    pollfd fds[3];
    int n = 0;
    if (out_open) fds[n++] = {out_pipe[0], POLLIN, 0};
    if (err_open) fds[n++] = {err_pipe[0], POLLIN, 0};
    if (in_fd >= 0) fds[n++] = {in_fd, POLLOUT, 0};
    if (poll(fds, static_cast<nfds_t>(n), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < n; ++i) {
      if (!fds[i].revents) continue;
      if (fds[i].fd == in_fd) {
        const ssize_t k = write(in_fd, input.data() + written, input.size() - written);
        if (k > 0) written += static_cast<std::size_t>(k);
        if (k < 0 || written == input.size()) {
          close(in_fd);
          in_fd = -1;
        }
        continue;
      }
      const ssize_t k = read(fds[i].fd, buffer, sizeof buffer);
      if (k <= 0) {
        close(fds[i].fd);
        (fds[i].fd == out_pipe[0] ? out_open : err_open) = false;
      } else {
        (fds[i].fd == out_pipe[0] ? result.out : result.err).append(buffer, static_cast<std::size_t>(k));
      }
    }
  }
  if (in_fd >= 0) close(in_fd);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace

RunResult run_fuzzynav(const std::vector<std::string>& args, const std::string& input,
                       const std::string& cwd) {
  return run_program(args, input, cwd, {});
}

RunResult run_fuzzynav_stdout_to(const std::vector<std::string>& args, const std::string& stdout_file) {
  return run_program(args, {}, {}, stdout_file);
}

RunResult run_fuzzynav_file_size_limit(const std::vector<std::string>& args, long long bytes) {
  return run_program(args, {}, {}, {}, bytes);
}

}  // namespace fuzzynav::test
