// Wall and CPU time of a stage of work (the process's CPU time: a stage that runs its splits on
// several threads counts all of them, so cpu / wall is the parallelism it reached).
#ifndef IDCAL_CORE_STOPWATCH_H_
#define IDCAL_CORE_STOPWATCH_H_

#include <time.h>

#include <chrono>

namespace idcal {

// The process's CPU time so far [s] (every thread, user and system).
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct StageTime {
  double wall_seconds = 0, cpu_seconds = 0;
};

// Started on construction; Elapsed() is the wall and process CPU time since.
class Stopwatch {
 public:
  Stopwatch() : wall_(std::chrono::steady_clock::now()), cpu_(ProcessCpuSeconds()) {}
  StageTime Elapsed() const {
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count(),
            ProcessCpuSeconds() - cpu_};
  }

 private:
  std::chrono::steady_clock::time_point wall_;
  double cpu_;
};

}  // namespace idcal

#endif  // IDCAL_CORE_STOPWATCH_H_
