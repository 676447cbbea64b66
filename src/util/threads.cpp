// Idle cores from the run queue (threads.h).
#include "util/threads.h"

#include <dirent.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <chrono>
#include <thread>

namespace mrfmesh::util {
namespace {

// This process's runnable threads (state R in /proc/self/task/*/stat): its own OpenMP workers
// may still be spinning from an earlier parallel region and must not count as other work.
int own_runnable_threads() {
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return 1;
  int running = 0;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] == '.') continue;
    const std::string path = std::string("/proc/self/task/") + entry->d_name + "/stat";
    if (FILE* f = std::fopen(path.c_str(), "r")) {
      char buffer[512] = {};
      const size_t n = std::fread(buffer, 1, sizeof buffer - 1, f);
      std::fclose(f);
      const std::string stat(buffer, n);
      const size_t close = stat.rfind(')');  // the state follows the command name in parentheses
      if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'R') ++running;
    }
  }
  closedir(dir);
  return std::max(running, 1);  // the caller is running
}

// Runnable tasks of other processes at this instant (-1 when /proc/loadavg cannot be read).
int others_running() {
  FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return -1;
  double a = 0, b = 0, c = 0;
  int running = 0, total = 0;
  const int read = std::fscanf(f, "%lf %lf %lf %d/%d", &a, &b, &c, &running, &total);
  std::fclose(f);
  if (read != 5 || running < 1) return -1;
  return std::max(0, running - own_runnable_threads());
}

}  // namespace

int idle_cores() {
#ifdef _OPENMP
  const int cores = omp_get_max_threads();
  // The fewest of a few looks 0.2 ms apart: kernel threads and exiting shell commands are
  // runnable for microseconds, a competing computation all the time (one look at the start
  // took one thread in 3 of 9 quiet runs of bunny00).
  int others = -1;
  for (int look = 0; look < 4 && others != 0; ++look) {
    if (look > 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    const int now = others_running();
    if (now < 0) return cores;
    others = others < 0 ? now : std::min(others, now);
  }
  return std::clamp(cores - others, 1, cores);
#else
  return 1;
#endif
}

}  // namespace mrfmesh::util
