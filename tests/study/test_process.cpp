// The process runner on real commands run by /bin/sh: exit codes, output
// capture, stdin, environment, working directory, signals and every limit.
// Timings are only hang guards (a few seconds where the command would take 30).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "coba/study/process.hpp"

namespace {

namespace fs = std::filesystem;
using coba::study::last_line;
using coba::study::ProcessEnd;
using coba::study::ProcessRequest;
using coba::study::ProcessResult;
using coba::study::run_process;
using coba::study::signal_name;

constexpr double kHangGuardSeconds = 10.0;

ProcessRequest request_for(const std::string& command) {
  ProcessRequest request;
  request.shell_command = command;
  return request;
}

ProcessResult run(const std::string& command) { return run_process(request_for(command)); }

ProcessResult run_for(const std::string& command, double wall_seconds) {
  ProcessRequest request = request_for(command);
  request.limits.wall_seconds = wall_seconds;
  return run_process(request);
}

ProcessResult run_capped(const std::string& command, std::size_t max_stdout_bytes) {
  ProcessRequest request = request_for(command);
  request.limits.max_stdout_bytes = max_stdout_bytes;
  return run_process(request);
}

// A fresh folder per test, removed afterwards.
class ProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("coba-test-process-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_file(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path dir_;
};

// The process is dead: gone, or a zombie nobody has reaped yet (an orphan is
// reaped by pid 1, which in a container may never do it).
bool dead(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const std::size_t name_end = line.rfind(')');
  return name_end != std::string::npos && name_end + 2 < line.size() && line[name_end + 2] == 'Z';
}

// SIGKILL takes effect asynchronously: allow it a few seconds.
bool dies_soon(pid_t pid) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!dead(pid)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

pid_t first_pid(const std::string& text) { return static_cast<pid_t>(std::stol(text)); }

TEST_F(ProcessTest, ExitCodes) {
  const ProcessResult ok = run("exit 0");
  EXPECT_EQ(ok.end, ProcessEnd::Exited) << ok.spawn_error;
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_TRUE(ok.spawn_error.empty());
  EXPECT_GT(ok.seconds, 0.0);
  EXPECT_GT(ok.peak_rss_bytes, 0u);
  const ProcessResult three = run("exit 3");
  EXPECT_EQ(three.end, ProcessEnd::Exited);
  EXPECT_EQ(three.exit_code, 3);
}

TEST_F(ProcessTest, CommandTheShellCannotFindExits127) {
  const ProcessResult r = run("coba-no-such-command-xyz");
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.exit_code, 127);
  EXPECT_NE(r.stderr_tail.find("not found"), std::string::npos) << r.stderr_tail;
}

TEST_F(ProcessTest, StdoutAndStderrCapturedExactly) {
  const ProcessResult r = run(R"(printf 'a b\n\tc'; printf 'oops\n' >&2)");
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stdout_text, "a b\n\tc");
  EXPECT_EQ(r.stderr_tail, "oops\n");
}

TEST_F(ProcessTest, MultiMegabyteStdoutKeptWhole) {
  const ProcessResult r = run(R"(head -c 3000000 /dev/zero | tr '\0' a; echo end >&2)");
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.stderr_tail;
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.stdout_text.size(), 3000000u);
  EXPECT_EQ(r.stdout_text.find_first_not_of('a'), std::string::npos);
  EXPECT_EQ(r.stderr_tail, "end\n");
}

TEST_F(ProcessTest, StdoutExactlyAtTheCapIsNotTooLarge) {
  const ProcessResult r = run_capped("printf abcd", 4);
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stdout_text, "abcd");
}

TEST_F(ProcessTest, StderrTailKeepsTheEnd) {
  ProcessRequest request;
  request.shell_command = R"(printf START >&2; head -c 200000 /dev/zero | tr '\0' x >&2; printf END >&2; echo out)";
  request.limits.stderr_tail_bytes = 10;
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stderr_tail, "xxxxxxxEND");
  EXPECT_EQ(r.stdout_text, "out\n");
}

TEST_F(ProcessTest, StdinFromAFile) {
  using namespace std::string_literals;
  const std::string text = "line 1\nline 2\n\0binary\n"s;
  ProcessRequest request;
  request.shell_command = "cat";
  request.stdin_path = write_file("in.txt", text).string();
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.stdout_text, text);
}

TEST_F(ProcessTest, StdinIsEmptyByDefault) {
  const ProcessResult r = run("cat; echo done");  // would wait for the terminal if stdin were inherited
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stdout_text, "done\n");
}

TEST_F(ProcessTest, EnvironmentAddsAndOverrides) {
  ASSERT_EQ(::setenv("COBA_STUDY_KEPT", "kept", 1), 0);
  ASSERT_EQ(::setenv("COBA_STUDY_REPLACED", "old", 1), 0);
  ProcessRequest request;
  request.shell_command = R"(printf '%s|%s|%s' "$COBA_STUDY_KEPT" "$COBA_STUDY_REPLACED" "$COBA_STUDY_NEW")";
  request.environment = {{"COBA_STUDY_REPLACED", "new"}, {"COBA_STUDY_NEW", "first"}, {"COBA_STUDY_NEW", "a b=c"}};
  const ProcessResult r = run_process(request);
  ::unsetenv("COBA_STUDY_KEPT");
  ::unsetenv("COBA_STUDY_REPLACED");
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.stdout_text, "kept|new|a b=c");
  // The variable is overridden, not given twice.
  request.shell_command = "env | grep -c '^COBA_STUDY_NEW='";
  EXPECT_EQ(run_process(request).stdout_text, "1\n");
}

TEST_F(ProcessTest, WorkingDirectoryHonoured) {
  ProcessRequest request;
  request.shell_command = "pwd -P";
  request.working_directory = dir_.string();
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.stdout_text, fs::canonical(dir_).string() + "\n");
}

TEST_F(ProcessTest, RelativeStdinPathIsCobasNotTheWorkingDirectorys) {
  write_file("in.txt", "inside\n");
  const fs::path here = fs::current_path();
  fs::current_path(dir_);
  ProcessRequest request;
  request.shell_command = "cat";
  request.stdin_path = "in.txt";
  request.working_directory = "/";
  const ProcessResult r = run_process(request);
  fs::current_path(here);
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.stdout_text, "inside\n");
}

TEST_F(ProcessTest, SignalReported) {
  const ProcessResult r = run("kill -SEGV $$");
  EXPECT_EQ(r.end, ProcessEnd::Signalled);
  EXPECT_EQ(r.signal, SIGSEGV);
  EXPECT_EQ(r.signal, 11);
  EXPECT_EQ(signal_name(r.signal), "SIGSEGV");
  EXPECT_FALSE(r.memory_exhausted);
}

TEST_F(ProcessTest, ChildGetsTheDefaultSigpipe) {
  const ProcessResult r = run("yes | head -c 6");
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.stdout_text, "y\ny\ny\n");
}

TEST_F(ProcessTest, TimeoutKillsTheCommand) {
  const ProcessResult r = run_for("sleep 30", 0.3);
  EXPECT_EQ(r.end, ProcessEnd::TimedOut);
  EXPECT_LT(r.seconds, kHangGuardSeconds);
  EXPECT_GE(r.seconds, 0.3);
}

TEST_F(ProcessTest, AStopFlagKillsTheCommandAndItsChildren) {
  std::atomic<bool> stop{false};
  ProcessRequest request = request_for("(sleep 30; echo x) & echo $!; sleep 30");
  request.stop = &stop;
  std::thread stopper([&stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  const ProcessResult r = run_process(request);
  stopper.join();
  EXPECT_EQ(r.end, ProcessEnd::Stopped);
  EXPECT_GE(r.seconds, 0.3);
  EXPECT_LT(r.seconds, kHangGuardSeconds);
  ASSERT_FALSE(r.stdout_text.empty());
  EXPECT_TRUE(dies_soon(first_pid(r.stdout_text)));
}

TEST_F(ProcessTest, AStopFlagNeverSetChangesNothing) {
  std::atomic<bool> stop{false};
  ProcessRequest request = request_for("echo hi");
  request.stop = &stop;
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stdout_text, "hi\n");
}

TEST_F(ProcessTest, BackgroundGrandchildHoldingStdoutIsKilled) {
  const auto start = std::chrono::steady_clock::now();
  const ProcessResult r = run("sleep 30 & echo $!");
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  EXPECT_LT(took.count(), kHangGuardSeconds);
  ASSERT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_FALSE(r.stdout_text.empty());
  EXPECT_TRUE(dies_soon(first_pid(r.stdout_text)));
}

TEST_F(ProcessTest, BackgroundGrandchildPrintsItsLine) {
  const ProcessResult r = run("sleep 30 & echo hi");
  EXPECT_EQ(r.end, ProcessEnd::Exited);
  EXPECT_EQ(r.stdout_text, "hi\n");
  EXPECT_LT(r.seconds, kHangGuardSeconds);
}

TEST_F(ProcessTest, TimeoutKillsGrandchildrenToo) {
  const ProcessResult r = run_for("(sleep 30; echo x) & echo $!; sleep 30", 0.3);
  EXPECT_EQ(r.end, ProcessEnd::TimedOut);
  EXPECT_LT(r.seconds, kHangGuardSeconds);
  ASSERT_FALSE(r.stdout_text.empty());
  EXPECT_EQ(r.stdout_text.find('x'), std::string::npos);
  EXPECT_TRUE(dies_soon(first_pid(r.stdout_text)));
}

TEST_F(ProcessTest, OutputTooLargeKillsTheCommand) {
  const ProcessResult r = run_capped("yes", 1000);
  EXPECT_EQ(r.end, ProcessEnd::OutputTooLarge);
  EXPECT_EQ(r.stdout_text.size(), 1000u);
  EXPECT_EQ(r.stdout_text.substr(0, 4), "y\ny\n");
  EXPECT_LT(r.seconds, kHangGuardSeconds);
}

// The limit is the child's alone (set after fork), so a sanitized coba, which
// reserves terabytes of address space, still runs its commands.
TEST_F(ProcessTest, MemoryLimitAppliesToTheChildOnly) {
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &before), 0);
  ProcessRequest request;
  request.shell_command = "ulimit -v";
  request.limits.memory_bytes = std::uint64_t{300} << 20;
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.stdout_text, "307200\n");  // kilobytes
  rlimit after{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &after), 0);
  EXPECT_EQ(after.rlim_cur, before.rlim_cur);
}

TEST_F(ProcessTest, MemoryLimitExhausted) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  ProcessRequest request;
  request.shell_command = "/usr/bin/python3 -c 'x = bytearray(2_000_000_000)'";
  request.limits.memory_bytes = std::uint64_t{300} << 20;
  const ProcessResult r = run_process(request);
  EXPECT_FALSE(r.end == ProcessEnd::Exited && r.exit_code == 0);
  EXPECT_NE(r.end, ProcessEnd::SpawnFailed) << r.spawn_error;
  EXPECT_TRUE(r.memory_exhausted) << r.stderr_tail;
  EXPECT_NE(r.stderr_tail.find("MemoryError"), std::string::npos) << r.stderr_tail;
  EXPECT_EQ(last_line(r.stderr_tail), "MemoryError");
}

TEST_F(ProcessTest, OrdinaryFailureIsNotMemoryExhaustion) {
  ProcessRequest request;
  request.shell_command = "exit 1";
  request.limits.memory_bytes = std::uint64_t{300} << 20;
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::Exited) << r.spawn_error;
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(r.memory_exhausted);
  // Without a limit, even a message naming memory is not exhaustion.
  const ProcessResult unlimited = run("echo 'out of memory' >&2; exit 1");
  EXPECT_EQ(unlimited.exit_code, 1);
  EXPECT_FALSE(unlimited.memory_exhausted);
}

TEST_F(ProcessTest, MissingWorkingDirectoryIsSpawnFailed) {
  ProcessRequest request;
  request.shell_command = "echo never";
  request.working_directory = (dir_ / "no-such-folder").string();
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::SpawnFailed);
  EXPECT_NE(r.spawn_error.find(request.working_directory), std::string::npos) << r.spawn_error;
  EXPECT_NE(r.spawn_error.find("No such file or directory"), std::string::npos) << r.spawn_error;
  EXPECT_TRUE(r.stdout_text.empty());
  EXPECT_EQ(r.exit_code, 0);
}

TEST_F(ProcessTest, MissingStdinFileIsSpawnFailed) {
  ProcessRequest request;
  request.shell_command = "cat";
  request.stdin_path = (dir_ / "absent.txt").string();
  const ProcessResult r = run_process(request);
  EXPECT_EQ(r.end, ProcessEnd::SpawnFailed);
  EXPECT_EQ(r.spawn_error, "cannot open stdin file " + request.stdin_path + ": No such file or directory");
}

TEST_F(ProcessTest, InvalidRequestsAreSpawnFailed) {
  EXPECT_EQ(run("").end, ProcessEnd::SpawnFailed);
  ProcessRequest request;
  request.shell_command = "true";
  request.environment = {{"A=B", "c"}};
  EXPECT_EQ(run_process(request).end, ProcessEnd::SpawnFailed);
  request.environment.clear();
  request.limits.wall_seconds = -1.0;
  EXPECT_EQ(run_process(request).end, ProcessEnd::SpawnFailed);
}

// The descriptors a child legitimately inherits: 0-2 and whatever coba itself
// inherited without close-on-exec (a test harness may pass some).
std::set<std::string> inheritable_fds() {
  std::set<std::string> fds{"0", "1", "2"};
  for (const auto& entry : fs::directory_iterator("/proc/self/fd")) {
    const std::string name = entry.path().filename().string();
    const int fd = std::stoi(name);
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0 && (flags & FD_CLOEXEC) == 0) fds.insert(name);
  }
  return fds;
}

// Each child lists its shell's descriptors while the others are being started:
// a pipe of another run (created without close-on-exec) would show up there.
TEST_F(ProcessTest, ConcurrentRunsGetTheirOwnOutputAndNoOtherPipes) {
  constexpr int kThreads = 8;
  const std::set<std::string> expected = inheritable_fds();
  std::vector<ProcessResult> results(kThreads);
  std::vector<std::thread> threads;
  for (int n = 0; n < kThreads; ++n)
    threads.emplace_back([n, &results] { results[n] = run("echo " + std::to_string(n) + "; sleep 0.2; ls /proc/$$/fd"); });
  for (auto& t : threads) t.join();
  for (int n = 0; n < kThreads; ++n) {
    const ProcessResult& r = results[n];
    EXPECT_EQ(r.end, ProcessEnd::Exited) << n << ": " << r.spawn_error;
    EXPECT_LT(r.seconds, kHangGuardSeconds);
    std::istringstream lines(r.stdout_text);
    std::string first;
    std::getline(lines, first);
    EXPECT_EQ(first, std::to_string(n));
    std::set<std::string> seen;
    for (std::string fd; std::getline(lines, fd);) seen.insert(fd);
    EXPECT_EQ(seen, expected) << "child " << n << " holds other descriptors:\n" << r.stdout_text;
  }
}

TEST(LastLine, Cases) {
  EXPECT_EQ(last_line("a\nb\n\n  "), "b");
  EXPECT_EQ(last_line(""), "");
  EXPECT_EQ(last_line("\n \n\t\n"), "");
  EXPECT_EQ(last_line("only"), "only");
  EXPECT_EQ(last_line("first\n  indented reason \r\n"), "  indented reason");
}

TEST(SignalName, Cases) {
  EXPECT_EQ(signal_name(SIGSEGV), "SIGSEGV");
  EXPECT_EQ(signal_name(SIGKILL), "SIGKILL");
  EXPECT_EQ(signal_name(SIGXFSZ), "SIGXFSZ");
  EXPECT_EQ(signal_name(64), "signal 64");
  EXPECT_EQ(signal_name(0), "signal 0");
}

}  // namespace
