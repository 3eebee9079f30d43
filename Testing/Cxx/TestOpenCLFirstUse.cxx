// The first use of vtkMatrixTreeOpenCLContext::GetDefault() in a process, on eight threads at
// once (issue 11): every thread gets the same usable default context. Before, the registry's
// lock was released while devices were enumerated: PoCL crashed, or a second context was made
// and one thread kept an unusable one. ctest runs this process 100 times (a first use happens
// once per process).
#include "vtkMatrixTreeOpenCLContext.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

TEST(OpenCLFirstUse, EightThreadsGetTheSameUsableDefault)
{
  std::vector<vtkMatrixTreeOpenCLContext*> contexts(8, nullptr);
  std::atomic<int> waiting(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        --waiting;
        while (waiting.load() > 0)
        {
          std::this_thread::yield(); // start together
        }
        contexts[t] = vtkMatrixTreeOpenCLContext::GetDefault();
      });
  }
  for (auto& thread : threads)
  {
    thread.join();
  }
  ASSERT_NE(nullptr, contexts[0]);
  EXPECT_TRUE(contexts[0]->IsUsable()) << contexts[0]->GetErrorMessage();
  for (int t = 1; t < 8; ++t)
  {
    EXPECT_EQ(contexts[0], contexts[t]) << "thread " << t;
  }
}
