#include "coba/study/external.hpp"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <system_error>

#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/model/json_io.hpp"
#include "coba/study/process.hpp"

namespace coba::study {
namespace {

constexpr std::string_view kInstanceMark = "{instance}";
constexpr std::string_view kOutputMark = "{output}";

/// A private folder for one run, removed with everything in it when the run
/// is over (the command's scratch files included).
class RunFolder {
 public:
  RunFolder() {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::temp_directory_path(ec);
    if (ec) base = "/tmp";
    std::string pattern = (base / "coba-run-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  ~RunFolder() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] bool ok() const { return !path_.empty(); }
  [[nodiscard]] std::string file(const char* name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

MethodRun ended(RunEnd end, std::string explanation) {
  MethodRun run;
  run.end = end;
  run.cost = model::kInfinity;
  run.reason = to_string(end);
  run.explanation = std::move(explanation);
  return run;
}

/// The allocation the command gave, or why it gave none that can be read.
MethodRun read_answer(const ProcessResult& p, const MethodSpec& spec, const std::string& output_path) {
  model::AllocationRead read;
  if (names_output(spec.command)) {
    std::error_code ec;
    if (!std::filesystem::exists(output_path, ec)) return ended(RunEnd::Malformed, "exited 0 but wrote no {output} file");
    const io::InputText text = io::read_input(output_path, io::Expect::Json);
    if (!text.error.empty()) {
      io::InputError e = text.error;
      e.source = "{output}";
      return ended(RunEnd::Malformed, e.describe());
    }
    read = model::parse_allocation(text.text, "{output}");
  } else {
    if (p.stdout_text.find_first_not_of(" \t\r\n") == std::string::npos) {
      return ended(RunEnd::Malformed, "exited 0 but printed no allocation on standard output");
    }
    read = model::parse_allocation(p.stdout_text, "<stdout>");
  }
  if (!read.ok()) return ended(RunEnd::Malformed, read.error.describe());
  MethodRun run;
  run.end = RunEnd::Allocated;
  run.cost = model::kInfinity;  // the study's to compute from the instance
  run.reason = "none";
  run.allocation = std::move(read.allocation);
  for (const model::Award& a : run.allocation.awards) run.uses_indirect |= a.winner == model::WinnerKind::Indirect;
  return run;
}

/// A shell that does not exec its last command (dash) reports a command
/// killed by signal n as exit status 128 + n. For the signals a crash sends,
/// that is a crash, not "no allocation". 0 when the status is no such report.
int shell_reported_signal(int exit_code) {
  const int signal = exit_code - 128;
  for (const int crash : {SIGILL, SIGTRAP, SIGABRT, SIGBUS, SIGFPE, SIGKILL, SIGSEGV, SIGSYS}) {
    if (signal == crash) return signal;
  }
  return 0;
}

}  // namespace

std::string shell_quote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

bool names_instance(std::string_view command) { return command.find(kInstanceMark) != std::string_view::npos; }
bool names_output(std::string_view command) { return command.find(kOutputMark) != std::string_view::npos; }

std::string expand_command(std::string_view command, const std::string& instance_path, const std::string& output_path) {
  std::string out;
  for (std::size_t k = 0; k < command.size();) {
    if (command.substr(k).starts_with(kInstanceMark)) {
      out += shell_quote(instance_path);
      k += kInstanceMark.size();
    } else if (command.substr(k).starts_with(kOutputMark)) {
      out += shell_quote(output_path);
      k += kOutputMark.size();
    } else {
      out += command[k++];
    }
  }
  return out;
}

MethodRun run_external(const model::Instance& instance, const MethodSpec& spec, const RunOptions& options) {
  const RunFolder folder;
  if (!folder.ok()) return ended(RunEnd::Crashed, "cannot create a temporary folder for the run");
  const std::string instance_path = folder.file("instance.json");
  const std::string output_path = folder.file("allocation.json");
  const std::string scratch = folder.file("scratch");
  {
    std::ofstream out(instance_path);
    model::write_instance(out, instance);
    if (!out.flush()) return ended(RunEnd::Crashed, "cannot write the instance for the run (disk full?)");
  }
  std::error_code ec;
  std::filesystem::create_directory(scratch, ec);

  ProcessRequest request;
  request.shell_command = expand_command(spec.command, instance_path, output_path);
  request.stdin_path = names_instance(spec.command) ? std::string() : instance_path;
  request.environment = {{"COBA_SEED", std::to_string(options.seed)},
                         {"COBA_INSTANCE", options.instance_key},
                         {"COBA_TIME_LIMIT", io::human_number(options.external.wall_seconds)},
                         {"COBA_SCRATCH", scratch}};
  request.limits.wall_seconds = options.external.wall_seconds;
  request.limits.memory_bytes = options.external.memory_bytes;
  request.stop = options.stop;
  const ProcessResult p = run_process(request);

  MethodRun run;
  switch (p.end) {
    case ProcessEnd::SpawnFailed: run = ended(RunEnd::Crashed, "could not be started: " + p.spawn_error); break;
    case ProcessEnd::TimedOut:
      run = ended(RunEnd::TimedOut, fmt::format("killed after {} s", io::human_number(options.external.wall_seconds)));
      break;
    case ProcessEnd::OutputTooLarge: run = ended(RunEnd::Malformed, "printed more than the output limit"); break;
    // The study is being stopped and drops its rows: the nearest end.
    case ProcessEnd::Stopped: run = ended(RunEnd::TimedOut, "killed: the study was stopped"); break;
    case ProcessEnd::Signalled:
      run = p.memory_exhausted ? ended(RunEnd::OutOfMemory, "killed by " + signal_name(p.signal) + " out of memory")
                               : ended(RunEnd::Crashed, "killed by " + signal_name(p.signal));
      break;
    case ProcessEnd::Exited:
      if (const int signal = shell_reported_signal(p.exit_code); signal != 0 && !p.memory_exhausted) {
        run = ended(RunEnd::Crashed, fmt::format("killed by {} (exit status {} from the shell)", signal_name(signal), p.exit_code));
      } else if (p.exit_code == 0) {
        run = read_answer(p, spec, output_path);
      } else if (p.memory_exhausted) {
        run = ended(RunEnd::OutOfMemory, last_line(p.stderr_tail));
      } else {
        run = ended(RunEnd::NoAllocation, fmt::format("exit {}", p.exit_code));
        const std::string said = last_line(p.stderr_tail);
        run.reason = said.empty() ? fmt::format("exit {}", p.exit_code) : said;
      }
      break;
  }
  run.seconds = p.seconds;
  return run;
}

}  // namespace coba::study
