// Child processes for integration tests: the real sortie-server started on a free port
// with its own database in a test directory (ServerProcess), and any program run to
// completion with its output captured (RunProcess) or in the background (ChildProcess). Every wait
// is bounded; a child that outlives its bound is killed. Output goes to files, not pipes, so a
// chatty child can never block on a full pipe nobody reads.
//
// Threads: one test thread uses an object at a time. Ownership: a ServerProcess owns
// its child; destroying it kills a child that is still running (SIGKILL) and reaps it.
// Header-only so that any test executable can use it by including it.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <expected>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "shared/common/instructor_token.h"

extern char** environ;

namespace sortie::testing {

namespace detail {

inline std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Starts `argv` with stdout and stderr appended to the given files. The child's pid, or
// an error naming the program.
inline std::expected<pid_t, std::string> Spawn(const std::vector<std::string>& argv,
                                               const std::filesystem::path& out,
                                               const std::filesystem::path& err) {
  if (argv.empty()) return std::unexpected(std::string("no program to start"));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (err == out)
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  else
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return std::unexpected(argv[0] + ": cannot start: " + std::strerror(rc));
  return pid;
}

// Waits up to `timeout` for `pid` to end. Its exit code (or -signal), nothing on timeout.
inline std::optional<int> WaitFor(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    if (done < 0) return -1000;  // not our child any more (already reaped)
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

inline void KillAndReap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace detail

// A fresh, empty directory under `base` (created if missing) named `stem-XXXXXX`
// (mkdtemp), so parallel test processes never share one. Empty path if it cannot be made.
inline std::filesystem::path UniqueTestDirectory(const std::filesystem::path& base,
                                                 const std::string& stem) {
  std::error_code ignored;
  std::filesystem::create_directories(base, ignored);
  std::string pattern = (base / (stem + "-XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) return {};
  return pattern;
}

struct ProcessResult {
  int exit_code = -1;  // -signal if killed by one
  bool timed_out = false;
  std::string out;
  std::string err;
};

// A program running in the background (a bot flying while the test does something
// else), its output collected through files in a scratch directory.
class ChildProcess {
 public:
  // Starts `argv` (argv[0] is the program's path).
  static std::expected<ChildProcess, std::string> Start(const std::vector<std::string>& argv,
                                                        const std::filesystem::path& scratch_dir) {
    // Each run gets its own subdirectory for its output.
    const std::filesystem::path dir = UniqueTestDirectory(scratch_dir, "run");
    if (dir.empty()) return std::unexpected("cannot make a directory in " + scratch_dir.string());
    ChildProcess c;
    c.out_file_ = dir / "stdout";
    c.err_file_ = dir / "stderr";
    auto pid = detail::Spawn(argv, c.out_file_, c.err_file_);
    if (!pid) return std::unexpected(pid.error());
    c.pid_ = *pid;
    return c;
  }

  // Waits up to `timeout` for the exit, killing the child past it (timed_out), and
  // returns its exit code and output. Once only.
  ProcessResult Wait(std::chrono::milliseconds timeout) {
    ProcessResult result;
    if (pid_ <= 0) {
      result.err = "the process is not running";
      return result;
    }
    if (auto code = detail::WaitFor(pid_, timeout)) {
      result.exit_code = *code;
    } else {
      result.timed_out = true;
      detail::KillAndReap(pid_);
    }
    pid_ = -1;
    result.out = detail::ReadWholeFile(out_file_);
    result.err = detail::ReadWholeFile(err_file_);
    return result;
  }

  pid_t Pid() const { return pid_; }  // -1 once waited for

  ChildProcess(ChildProcess&& other) noexcept
      : pid_(std::exchange(other.pid_, -1)),
        out_file_(std::move(other.out_file_)),
        err_file_(std::move(other.err_file_)) {}
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) detail::KillAndReap(pid_);
  }

 private:
  ChildProcess() = default;
  pid_t pid_ = -1;
  std::filesystem::path out_file_;
  std::filesystem::path err_file_;
};

// Runs `argv` (argv[0] is the program's path) to completion within `timeout`, killing it
// past that. Output is collected through files in `scratch_dir`.
inline ProcessResult RunProcess(const std::vector<std::string>& argv,
                                const std::filesystem::path& scratch_dir,
                                std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  auto child = ChildProcess::Start(argv, scratch_dir);
  if (!child) {
    ProcessResult failed;
    failed.err = child.error();
    return failed;
  }
  return child->Wait(timeout);
}

struct ServerOptions {
  std::string binary;                   // path of sortie-server
  std::filesystem::path directory;      // database, token and log go here
  std::string token;                    // empty: the server generates one into <db>.token
  std::vector<std::string> extra_args;  // e.g. {"--heartbeat-timeout-ms", "60000"}
  std::chrono::milliseconds start_timeout{60'000};  // sanitizer builds load slowly
};

class ServerProcess {
 public:
  // Starts the server with --port 0 and --port-file, and waits for the port file it
  // writes (atomically) once every listener is open. Reading the address from a file the
  // server renames into place, rather than from its log, means a log line written at
  // the same moment (stderr and stdout share the log) can never be mistaken for it.
  // Fails with the reason and the server's output if it exits or does not listen within
  // the timeout.
  static std::expected<ServerProcess, std::string> Start(const ServerOptions& options) {
    ServerProcess s;
    s.database_ = options.directory / "sortie.db";
    s.log_ = options.directory / "server.log";
    s.port_file_ = options.directory / "server.port";
    s.given_token_ = options.token;
    std::vector<std::string> argv = {options.binary, "--port", "0", "--db", s.database_.string(),
                                     "--port-file", s.port_file_.string()};
    if (!options.token.empty()) {
      argv.push_back("--token");
      argv.push_back(options.token);
    }
    argv.insert(argv.end(), options.extra_args.begin(), options.extra_args.end());
    // A server restarted in the same directory must not be mistaken for the last one:
    // its log and port file start absent.
    std::error_code ignored;
    std::filesystem::remove(s.log_, ignored);
    std::filesystem::remove(s.port_file_, ignored);
    auto pid = detail::Spawn(argv, s.log_, s.log_);
    if (!pid) return std::unexpected(pid.error());
    s.pid_ = *pid;
    const auto deadline = std::chrono::steady_clock::now() + options.start_timeout;
    for (;;) {
      if (std::filesystem::exists(s.port_file_)) {
        auto address = ParseAddress(s.Listener("address"));
        if (!address) return std::unexpected(address.error() + "\n" + s.Log());
        s.host_ = address->first;
        s.port_ = address->second;
        return s;
      }
      if (auto code = detail::WaitFor(s.pid_, std::chrono::milliseconds(0))) {
        s.pid_ = -1;
        return std::unexpected("sortie-server exited with " + std::to_string(*code) +
                               " before listening:\n" + s.Log());
      }
      if (std::chrono::steady_clock::now() >= deadline)
        return std::unexpected("sortie-server did not listen within " +
                               std::to_string(options.start_timeout.count()) + " ms:\n" + s.Log());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // A "HOST:PORT" from the port file as host and port, or why not.
  static std::expected<std::pair<std::string, std::uint16_t>, std::string> ParseAddress(
      const std::string& address) {
    const std::size_t colon = address.rfind(':');
    unsigned port = 0;
    const char* end = address.data() + address.size();
    if (colon == std::string::npos) return std::unexpected("no port in the server's address '" + address + "'");
    const auto parsed = std::from_chars(address.data() + colon + 1, end, port);
    if (parsed.ec != std::errc() || parsed.ptr != end || port == 0 || port > 65535)
      return std::unexpected("cannot read the port from the server's address '" + address + "'");
    return std::make_pair(address.substr(0, colon), static_cast<std::uint16_t>(port));
  }

  // The "HOST:PORT" the port file gives for `key` ("address", "tacview"), or empty.
  std::string Listener(const std::string& key) const {
    std::istringstream lines(detail::ReadWholeFile(port_file_));
    for (std::string line; std::getline(lines, line);)
      if (line.rfind(key + "=", 0) == 0) return line.substr(key.size() + 1);
    return {};
  }

  ServerProcess(ServerProcess&& other) noexcept { *this = std::move(other); }
  ServerProcess& operator=(ServerProcess&& other) noexcept {
    if (this != &other) {
      Kill();
      pid_ = std::exchange(other.pid_, -1);
      host_ = std::move(other.host_);
      port_ = other.port_;
      database_ = std::move(other.database_);
      log_ = std::move(other.log_);
      port_file_ = std::move(other.port_file_);
      given_token_ = std::move(other.given_token_);
    }
    return *this;
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() { Kill(); }

  const std::string& Host() const { return host_; }
  std::uint16_t Port() const { return port_; }
  std::string Address() const { return host_ + ":" + std::to_string(port_); }  // for --server
  const std::filesystem::path& Database() const { return database_; }          // for --db
  bool Running() const { return pid_ > 0; }
  pid_t Pid() const { return pid_; }
  // The instructor token: the one given, or the one the server stored in <db>.token.
  std::string Token() const {
    if (!given_token_.empty()) return given_token_;
    auto token = ReadToken(TokenPathFor(database_));
    return token ? *token : std::string();
  }
  // Everything the server printed so far (stdout and stderr).
  std::string Log() const { return detail::ReadWholeFile(log_); }

  // SIGTERM, then waits up to `timeout` for the exit. The exit code (-signal if killed
  // by one), or an error if it had to be killed after the timeout.
  std::expected<int, std::string> Stop(
      std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    if (pid_ <= 0) return std::unexpected(std::string("the server is not running"));
    ::kill(pid_, SIGTERM);
    auto code = detail::WaitFor(pid_, timeout);
    if (!code) {
      detail::KillAndReap(pid_);
      pid_ = -1;
      return std::unexpected("sortie-server did not stop within " +
                             std::to_string(timeout.count()) + " ms of SIGTERM (killed)");
    }
    pid_ = -1;
    return *code;
  }

 private:
  ServerProcess() = default;
  void Kill() {
    if (pid_ > 0) detail::KillAndReap(pid_);
    pid_ = -1;
  }

  pid_t pid_ = -1;
  std::string host_;
  std::uint16_t port_ = 0;
  std::filesystem::path database_;
  std::filesystem::path log_;
  std::filesystem::path port_file_;
  std::string given_token_;
};

}  // namespace sortie::testing
