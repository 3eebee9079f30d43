/**
 * @file mtBenchFormat.h
 * @brief Small helpers every part of the benchmark report shares: wall-clock seconds, heap in
 * use (VTK's bytes are the heap growth of their build), and how figures are printed.
 */
#ifndef mtBenchFormat_h
#define mtBenchFormat_h

#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace mt
{
namespace bench
{
using Clock = std::chrono::steady_clock;

inline double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** The Python of a peer that runs in its own process (a PyPI wheel in a venv): the environment
 * variable `variable` when set, else ~/.cache/`venv`/bin/python when it exists (the venv
 * Testing/Benchmarks/`venv`.sh-style scripts make), else empty (the peer is not run). */
inline std::string PeerPython(const char* variable, const char* venv)
{
  if (const char* chosen = std::getenv(variable))
  {
    return chosen;
  }
  const char* home = std::getenv("HOME");
  const std::string python = std::string(home ? home : "/root") + "/.cache/" + venv + "/bin/python";
  return access(python.c_str(), X_OK) == 0 ? python : std::string();
}

inline std::size_t HeapInUse()
{
  return mallinfo2().uordblks;
}

inline std::string Fixed(double value, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

/** Millions per second: three decimals, or three significant digits for slow peers. */
inline std::string MRate(double perSecond)
{
  const double m = perSecond / 1e6;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), m >= 0.1 || m == 0.0 ? "%.3f" : "%.3g", m);
  return buffer;
}

inline std::string Bytes(double b)
{
  return b >= 1 << 20 ? Fixed(b / (1 << 20), 1) + " MiB" : Fixed(b / 1024.0, 1) + " KiB";
}
} // namespace bench
} // namespace mt

#endif
