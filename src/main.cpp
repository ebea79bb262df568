// gearopt: the command-line front end (src/cli).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <streambuf>
#include <string>

#include "src/cli/app.hpp"
#include "src/io/signals.hpp"

namespace {

// A standard stream the caller closed (`>&-`): /dev/null takes its descriptor, so that no output
// file the run opens becomes descriptor 1 or 2 and receives the summary by accident.
bool reopenIfClosed(int fd, int flags) {
  if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) return false;
  const int null = ::open("/dev/null", flags);
  if (null >= 0 && null != fd) {
    ::dup2(null, fd);
    ::close(null);
  }
  return true;
}

// Standard output when it was closed: counts what the run meant to print there.
class LostOutput : public std::streambuf {
 public:
  std::size_t bytes = 0;

 protected:
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) ++bytes;
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char*, std::streamsize n) override {
    bytes += static_cast<std::size_t>(n);
    return n;
  }
};

// Whether everything printed on standard output arrived: the stream's state, the flush, and the
// close a network filesystem reports a late error at (closing a duplicate keeps descriptor 1).
std::string standardOutputProblem(bool closed, const LostOutput& lost) {
  if (closed) {
    return lost.bytes == 0 ? std::string()
                           : "standard output: closed; " + std::to_string(lost.bytes) + " bytes of output lost";
  }
  errno = 0;
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0) {
    return std::string("standard output: cannot write: ") + (errno ? std::strerror(errno) : "write error");
  }
  const int copy = ::dup(STDOUT_FILENO);
  if (copy >= 0 && ::close(copy) != 0 && errno != EINTR) {
    return std::string("standard output: cannot write (close): ") + std::strerror(errno);
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything else: a signal in any phase stops the run cleanly (docs/contract.md).
  gearopt::signals::install();
  reopenIfClosed(STDIN_FILENO, O_RDONLY);
  const bool stdoutClosed = reopenIfClosed(STDOUT_FILENO, O_WRONLY);
  reopenIfClosed(STDERR_FILENO, O_WRONLY);
  LostOutput lost;
  if (stdoutClosed) std::cout.rdbuf(&lost);
  int code = 0;
  // GEAROPT_THREADS=N: the threads of speed surveys and batch objectives (default all cores).
  unsigned threads = 0;
  if (const char* value = std::getenv("GEAROPT_THREADS"); value && *value) {
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end != '\0' || n < 1 || n > 1024) {
      std::cerr << "GEAROPT_THREADS=" << value << ": not a thread count (expected an integer 1 to 1024)\n";
      code = 2;
    } else {
      threads = static_cast<unsigned>(n);
    }
  }
  if (code == 0) code = gearopt::cli::run(argc, argv, std::cout, std::cerr, threads);
  // A signal while the files were published (the run finished them) or the summary printed: the
  // run's files are complete, the exit code says a signal came.
  if (code == 0 && gearopt::signals::received()) {
    std::cerr << "gearopt: " << gearopt::signals::what() << " while the run's files were published; they are complete\n";
    code = gearopt::signals::exitCode();
  }
  // A result that did not reach standard output (a full disk, /dev/full) is a failure: never 0. (A
  // run that failed already said why, a failed write to standard output among the reasons.)
  if (const std::string problem = standardOutputProblem(stdoutClosed, lost); !problem.empty() &&
      (code == 0 || code == gearopt::signals::kInterruptedCode || code == gearopt::signals::kTerminatedCode)) {
    std::cerr << "gearopt: " << problem << "\n";
    code = 1;
  }
  if (stdoutClosed) std::cout.rdbuf(nullptr);
  return code;
}
