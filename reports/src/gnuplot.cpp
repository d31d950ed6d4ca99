// Starting gnuplot: fork, chdir into the figures directory (the scripts use
// relative file names so that users can re-run them there), exec.
#include <noisebench/reports/figures.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace noisebench::reports {

int run_gnuplot(const std::string& gnuplot, const std::filesystem::path& dir, const std::vector<std::string>& scripts,
                std::string& error) {
  char err_template[] = "/tmp/noisebench-gnuplot-XXXXXX";
  const int err_fd = ::mkstemp(err_template);
  if (err_fd < 0) {
    error = "cannot create a temporary file for gnuplot's messages";
    return 127;
  }
  std::vector<std::string> args{gnuplot};
  args.insert(args.end(), scripts.begin(), scripts.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();

  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    const int null_fd = ::open("/dev/null", O_RDWR);
    if (null_fd >= 0) {
      ::dup2(null_fd, 0);
      ::dup2(null_fd, 1);
    }
    ::dup2(err_fd, 2);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  int rc = 127;
  if (pid > 0) {
    pid_t w;
    while ((w = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    if (w == pid) rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  }
  ::close(err_fd);
  std::ifstream in(err_template);
  std::ostringstream s;
  s << in.rdbuf();
  error = s.str();
  ::unlink(err_template);
  if (rc == 127 && error.empty()) error = "cannot run " + gnuplot;
  return rc;
}

bool gnuplot_has_pngcairo(const std::string& gnuplot) {
  static const std::string script = "set terminal pngcairo\n";
  const auto dir = std::filesystem::temp_directory_path();
  char name[] = "/tmp/noisebench-probe-XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) return false;
  if (::write(fd, script.data(), script.size()) != static_cast<ssize_t>(script.size())) {
    ::close(fd);
    ::unlink(name);
    return false;
  }
  ::close(fd);
  std::string error;
  const int rc = run_gnuplot(gnuplot, dir, {name}, error);
  ::unlink(name);
  return rc == 0 && error.find("unknown") == std::string::npos;
}

}  // namespace noisebench::reports
