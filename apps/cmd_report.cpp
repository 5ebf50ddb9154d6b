// `jaia-aie report OUT_DIR... [--fleet PATH] [-q]` and `replay --report`: the HTML report
// (docs/report.md). The page is made by the Python package jaia_aie_report (Bokeh), run as a
// child process: plotting stays in the language of its library, and the command only finds an
// interpreter and the package's directory.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/errors.hpp"

extern char** environ;

namespace jaia_aie::cli {
namespace {

bool is_executable(const std::string& path) { return ::access(path.c_str(), X_OK) == 0; }

/// $JAIA_AIE_PYTHON, else the environment scripts/demo.sh makes (build/report-venv), else the
/// first python3 on PATH.
std::string report_interpreter() {
  const char* named = std::getenv("JAIA_AIE_PYTHON");
  if (named != nullptr && *named != '\0') return named;
  const std::string venv = JAIA_AIE_REPORT_VENV "/bin/python";
  return is_executable(venv) ? venv : "python3";
}

/// The installed copy, beside the program whatever the prefix (a package's /usr, a
/// `cmake --install --prefix`): <bin>/../share/jaia-aie/python.
std::string installed_report_dir() {
  std::string exe(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", exe.data(), exe.size() - 1);
  if (n <= 0) return "";
  exe.resize(static_cast<std::size_t>(n));
  const std::size_t slash = exe.find_last_of('/');
  return slash == std::string::npos ? ""
                                    : exe.substr(0, slash) + "/../" JAIA_AIE_REPORT_INSTALL_DIR;
}

/// The directories that may hold jaia_aie_report (the source tree's, then the installed copy),
/// prepended to PYTHONPATH; a package installed in the interpreter (pip) is found either way.
std::vector<std::string> report_environment() {
  std::string path;
  for (const std::string& directory :
       {std::string(JAIA_AIE_REPORT_SOURCE_DIR), installed_report_dir()})
    if (!directory.empty() &&
        ::access((directory + "/jaia_aie_report/__init__.py").c_str(), R_OK) == 0)
      path += (path.empty() ? "" : ":") + directory;
  std::vector<std::string> out;
  const char* previous = std::getenv("PYTHONPATH");
  if (!path.empty())
    out.push_back("PYTHONPATH=" + path +
                  (previous != nullptr && *previous != '\0' ? ":" + std::string(previous) : ""));
  for (char** entry = environ; *entry != nullptr; ++entry)
    if (path.empty() || std::strncmp(*entry, "PYTHONPATH=", 11) != 0) out.emplace_back(*entry);
  return out;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

int run_report(const std::vector<std::string>& directories, const std::string& fleet, bool quiet) {
  const std::string python = report_interpreter();
  std::vector<std::string> arguments = {python, "-m", "jaia_aie_report"};
  arguments.insert(arguments.end(), directories.begin(), directories.end());
  if (!fleet.empty()) arguments.insert(arguments.end(), {"--fleet", fleet});
  if (quiet) arguments.emplace_back("--quiet");
  std::vector<std::string> environment = report_environment();
  std::vector<char*> argv = c_strings(arguments), envp = c_strings(environment);

  std::cout.flush();  // the child writes to the same standard output: keep the order
  pid_t child = 0;
  const int failed =
      ::posix_spawnp(&child, python.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (failed != 0)
    throw InputError("report: cannot run the Python interpreter '" + python +
                     "': " + std::strerror(failed) +
                     " (the report needs Python 3 with bokeh and pandas: set JAIA_AIE_PYTHON, "
                     "or run scripts/demo.sh, which makes build/report-venv; docs/report.md)");
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR)
      throw InputError("report: waiting for Python: " + std::string(std::strerror(errno)));
  // The module exits as the command does (0, 1 bad input, 2 usage, 3 a bug).
  if (WIFEXITED(status)) return WEXITSTATUS(status) <= 3 ? WEXITSTATUS(status) : 1;
  throw InputError("report: Python (" + python + ") was killed by signal " +
                   std::to_string(WTERMSIG(status)));
}

Command add_report_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "report",
      "Write report.html (interactive Bokeh page, works offline) into each replay output\n"
      "directory; with several directories, also a sortable fleet page linking them");
  struct Flags {
    std::vector<std::string> directories;
    std::string fleet;
    bool quiet = false;
  };
  auto flags = std::make_shared<Flags>();
  app->add_option("OUT_DIR", flags->directories, "Output directories of `jaia-aie replay`")
      ->required();
  app->add_option("--fleet", flags->fleet,
                  "The fleet page (default: fleet.html in the directories' common parent; "
                  "written when several directories are given, or with this option)");
  app->add_flag("-q,--quiet", flags->quiet, "No closing line");
  return {app, [flags]() { return run_report(flags->directories, flags->fleet, flags->quiet); }};
}

}  // namespace jaia_aie::cli
