// Speed of the OpenCL primitives (mtOpenCLPrimitives.h), device kernels beside the host backend
// in the same run, at 1M, 4M and 16M elements: exclusive scan, compaction, sort of 32-bit keys by
// 24 and 32 bits, sort of 64-bit keys by 40 bits; std::stable_sort of the same pairs as the
// reference a plain host path would cost. Before the table: the programs' compile time cold
// (fresh PoCL cache), warm (PoCL's disk cache, a new context) and cached (in process).
//
//   BenchPrimitives [--tune] [Google Benchmark options]
//
// --tune adds a sweep of work-group size x items per work-item for the device scan and sort at
// 4M (how the defaults were chosen).
#include "mtOpenCL.h"
#include "mtOpenCLPrimitives.h"

#include "vtkMatrixTreeOpenCLContext.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace
{
using Backend = mtOpenCLPrimitives::Backend;
using Clock = std::chrono::steady_clock;

mtOpenCLDevice* TheDevice = nullptr;

// One primitives object per (backend, tunables), kept so scratch and programs are warm.
mtOpenCLPrimitives& Primitives(Backend backend, std::size_t workGroupSize = 0, int items = 0)
{
  static std::map<std::tuple<int, std::size_t, int>, std::unique_ptr<mtOpenCLPrimitives>> all;
  auto& p = all[std::make_tuple(static_cast<int>(backend), workGroupSize, items)];
  if (!p)
  {
    p.reset(new mtOpenCLPrimitives(*TheDevice));
    p->SetBackend(backend);
    p->SetWorkGroupSize(workGroupSize);
    p->SetItemsPerWorkItem(items);
    p->Prepare(); // compilation is measured apart, in main()
  }
  return *p;
}

template <typename T>
cl::Buffer Upload(const std::vector<T>& data)
{
  return cl::Buffer(TheDevice->Context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
    sizeof(T) * data.size(), const_cast<T*>(data.data()));
}

template <typename T>
std::vector<T> Random(std::size_t n, int bits, unsigned seed)
{
  std::mt19937_64 rng(seed);
  const unsigned long long mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
  std::vector<T> v(n);
  for (T& x : v)
  {
    x = static_cast<T>(rng() & mask);
  }
  return v;
}

std::string SizeName(std::size_t n)
{
  return std::to_string(n >> 20) + "M";
}

void Finish(benchmark::State& state, std::size_t n)
{
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}

void BenchScan(benchmark::State& state, std::size_t n, mtOpenCLPrimitives* p)
{
  // Values in [0, 256): the total stays below 2^32 at 16M.
  cl::Buffer in = Upload(Random<cl_uint>(n, 8, 1));
  cl::Buffer out(TheDevice->Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * n);
  for (auto _ : state)
  {
    const auto start = Clock::now();
    benchmark::DoNotOptimize(p->ExclusiveScan(in, out, n));
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  Finish(state, n);
}

void BenchCompact(benchmark::State& state, std::size_t n, mtOpenCLPrimitives* p)
{
  // Half the flags set, at random.
  cl::Buffer flags = Upload(Random<cl_uint>(n, 1, 2));
  cl::Buffer out(TheDevice->Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * n);
  for (auto _ : state)
  {
    const auto start = Clock::now();
    benchmark::DoNotOptimize(p->Compact(flags, out, n));
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  Finish(state, n);
}

template <typename Key>
void BenchSort(benchmark::State& state, std::size_t n, int keyBits, mtOpenCLPrimitives* p)
{
  std::vector<cl_uint> values(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    values[i] = static_cast<cl_uint>(i);
  }
  const cl::Buffer keys0 = Upload(Random<Key>(n, keyBits, 3));
  const cl::Buffer values0 = Upload(values);
  cl::Buffer keys(TheDevice->Context(), CL_MEM_READ_WRITE, sizeof(Key) * n);
  cl::Buffer vals(TheDevice->Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * n);
  const cl::CommandQueue& queue = TheDevice->Queue();
  for (auto _ : state)
  {
    // The sort is in place: start every iteration from the same unsorted pairs (not timed).
    queue.enqueueCopyBuffer(keys0, keys, 0, 0, sizeof(Key) * n);
    queue.enqueueCopyBuffer(values0, vals, 0, 0, sizeof(cl_uint) * n);
    queue.finish();
    const auto start = Clock::now();
    if (sizeof(Key) == 4)
    {
      p->SortPairs(keys, vals, n, keyBits);
    }
    else
    {
      p->SortPairs64(keys, vals, n, keyBits);
    }
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  Finish(state, n);
}

// The reference a plain host path would cost: std::stable_sort of (key, index) pairs by key.
template <typename Key>
void BenchStdStableSort(benchmark::State& state, std::size_t n, int keyBits)
{
  const std::vector<Key> keys = Random<Key>(n, keyBits, 3);
  std::vector<std::pair<Key, cl_uint>> pairs(n);
  for (auto _ : state)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      pairs[i] = { keys[i], static_cast<cl_uint>(i) };
    }
    const auto start = Clock::now();
    std::stable_sort(pairs.begin(), pairs.end(),
      [](const std::pair<Key, cl_uint>& a, const std::pair<Key, cl_uint>& b)
      { return a.first < b.first; });
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  Finish(state, n);
}

template <typename F>
void Register(const std::string& name, F&& f)
{
  // With --benchmark_repetitions, "min" is the time least disturbed by other load (its
  // items_per_second is the lowest rate of the repetitions, not the rate of the fastest one).
  benchmark::RegisterBenchmark(name.c_str(), std::forward<F>(f))
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics(
      "min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
}

void RegisterTable()
{
  const std::size_t sizes[] = { std::size_t(1) << 20, std::size_t(4) << 20, std::size_t(16) << 20 };
  for (std::size_t n : sizes)
  {
    for (Backend b : { Backend::Device, Backend::Host })
    {
      const std::string suffix =
        std::string("/") + mtOpenCLPrimitives::GetBackendName(b) + "/" + SizeName(n);
      Register("Scan" + suffix, [n, b](benchmark::State& s) { BenchScan(s, n, &Primitives(b)); });
      Register(
        "Compact" + suffix, [n, b](benchmark::State& s) { BenchCompact(s, n, &Primitives(b)); });
      Register("Sort32/24bit" + suffix,
        [n, b](benchmark::State& s) { BenchSort<cl_uint>(s, n, 24, &Primitives(b)); });
      Register("Sort32/32bit" + suffix,
        [n, b](benchmark::State& s) { BenchSort<cl_uint>(s, n, 32, &Primitives(b)); });
      Register("Sort64/40bit" + suffix,
        [n, b](benchmark::State& s) { BenchSort<cl_ulong>(s, n, 40, &Primitives(b)); });
    }
    const std::string suffix = "/StdStableSort/" + SizeName(n);
    Register(
      "Sort32/24bit" + suffix, [n](benchmark::State& s) { BenchStdStableSort<cl_uint>(s, n, 24); });
    Register("Sort64/40bit" + suffix,
      [n](benchmark::State& s) { BenchStdStableSort<cl_ulong>(s, n, 40); });
  }
}

void RegisterTuning()
{
  const std::size_t n = std::size_t(4) << 20;
  for (std::size_t wg : { 1, 4, 8, 16, 64, 256 })
  {
    for (int items : { 16, 32, 64, 128, 256 })
    {
      const std::string suffix =
        "/Device/wg" + std::to_string(wg) + "/items" + std::to_string(items) + "/" + SizeName(n);
      Register("Tune/Scan" + suffix,
        [=](benchmark::State& s) { BenchScan(s, n, &Primitives(Backend::Device, wg, items)); });
      Register("Tune/Compact" + suffix,
        [=](benchmark::State& s) { BenchCompact(s, n, &Primitives(Backend::Device, wg, items)); });
      Register("Tune/Sort32/32bit" + suffix,
        [=](benchmark::State& s)
        { BenchSort<cl_uint>(s, n, 32, &Primitives(Backend::Device, wg, items)); });
    }
  }
}

// Seconds of Prepare() (build, and first launch of every kernel: PoCL finishes compiling a
// kernel for its work-group size when it is first enqueued) through a new primitives object on
// `device`, and seconds of the first calls after that (no compilation left: about 0).
std::pair<double, double> CompileSeconds(mtOpenCLDevice& device)
{
  mtOpenCLPrimitives p(device);
  p.SetBackend(Backend::Device);
  p.Prepare();
  const double build = p.GetLastSeconds();
  const std::size_t n = 4096;
  const auto start = Clock::now();
  cl::Buffer a(device.Context(), CL_MEM_READ_WRITE, sizeof(cl_ulong) * n);
  cl::Buffer b(device.Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * n);
  device.Queue().enqueueFillBuffer(a, cl_uint(1), 0, sizeof(cl_ulong) * n);
  device.Queue().enqueueFillBuffer(b, cl_uint(0), 0, sizeof(cl_uint) * n);
  p.ExclusiveScan(b, b, n);
  p.Compact(a, b, n);
  p.SortPairs(a, b, n, 32);
  p.SortPairs64(a, b, n, 64);
  return { build, std::chrono::duration<double>(Clock::now() - start).count() };
}
} // namespace

int main(int argc, char** argv)
{
  // A fresh PoCL kernel cache, so that the first compile is cold (unless one is set).
  std::string ownCache;
  if (!std::getenv("POCL_CACHE_DIR"))
  {
    char pattern[] = "/tmp/mtBenchPrimitivesPoclXXXXXX";
    if (const char* dir = mkdtemp(pattern))
    {
      ownCache = dir;
      setenv("POCL_CACHE_DIR", dir, 1);
    }
  }
  bool tune = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--tune") == 0)
    {
      tune = true;
    }
    else
    {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;

  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    std::fprintf(stderr, "OpenCL is not usable: %s\n", context->GetErrorMessage().c_str());
    return 1;
  }
  TheDevice = context->GetDevice();
  int status = 0;
  try
  {
    const auto cold = CompileSeconds(*TheDevice);
    std::pair<double, double> warm(-1.0, -1.0);
    const auto devices = mtOpenCLDevice::Enumerate();
    const int index = TheDevice->Info().Index;
    if (index >= 0 && index < static_cast<int>(devices.size()))
    {
      // A second context has an empty program cache; PoCL serves it from its disk cache.
      mtOpenCLDevice fresh(devices[index].first, devices[index].second, index);
      warm = CompileSeconds(fresh);
    }
    const auto cached = CompileSeconds(*TheDevice);
    mtOpenCLPrimitives probe(*TheDevice);
    std::printf("device: %s\n", TheDevice->Info().Describe().c_str());
    std::printf("tunables: work-group size %zu, items per work-item %d; Auto = %s\n",
      probe.GetWorkGroupSize(), probe.GetItemsPerWorkItem(),
      mtOpenCLPrimitives::GetBackendName(probe.Resolve()));
    std::printf("programs for 32- and 64-bit keys, Prepare() + first calls after it:\n"
                "  cold   %.3f s + %.3f s (POCL_CACHE_DIR %s)\n"
                "  warm   %.3f s + %.3f s (PoCL disk cache, new context)\n"
                "  cached %.6f s + %.3f s (in process)\n",
      cold.first, cold.second, ownCache.empty() ? "set by the caller" : "fresh", warm.first,
      warm.second, cached.first, cached.second);
    std::fflush(stdout);
    benchmark::AddCustomContext("compile_cold_s", std::to_string(cold.first + cold.second));
    benchmark::AddCustomContext("compile_warm_s", std::to_string(warm.first + warm.second));
    benchmark::AddCustomContext("compile_cached_s", std::to_string(cached.first + cached.second));

    RegisterTable();
    if (tune)
    {
      RegisterTuning();
    }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "BenchPrimitives: %s\n", e.what());
    status = 1;
  }
  if (!ownCache.empty())
  {
    std::error_code ignored;
    std::filesystem::remove_all(ownCache, ignored);
  }
  return status;
}
