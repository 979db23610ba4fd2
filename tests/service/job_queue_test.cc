#include "service/job_queue.h"

#include <gtest/gtest.h>

#include <thread>

#include "service/job_store.h"

namespace vertiplan::service {
namespace {

std::shared_ptr<Job> MakeJob(const std::string& id, int priority,
                             std::optional<int> deadline_ms,
                             std::uint64_t seq) {
  auto j = std::make_shared<Job>();
  j->id = id;
  j->priority = priority;
  j->seq = seq;
  j->created = std::chrono::steady_clock::now();
  if (deadline_ms) {
    j->deadline = j->created + std::chrono::milliseconds(*deadline_ms);
  }
  return j;
}

TEST(ServiceJobQueue, PriorityThenEarliestDeadlineThenArrival) {
  JobQueue q(10);
  ASSERT_TRUE(q.TryPush(MakeJob("low", 0, std::nullopt, 1)));
  ASSERT_TRUE(q.TryPush(MakeJob("high-late", 5, 9000, 2)));
  ASSERT_TRUE(q.TryPush(MakeJob("high-none", 5, std::nullopt, 3)));
  ASSERT_TRUE(q.TryPush(MakeJob("high-early", 5, 1000, 4)));
  ASSERT_TRUE(q.TryPush(MakeJob("low-2", 0, std::nullopt, 5)));
  std::vector<std::string> order;
  for (int i = 0; i < 5; ++i) order.push_back(q.Pop()->id);
  EXPECT_EQ(order, (std::vector<std::string>{"high-early", "high-late",
                                             "high-none", "low", "low-2"}));
}

TEST(ServiceJobQueue, BoundedAndRemovable) {
  JobQueue q(2);
  auto a = MakeJob("a", 0, std::nullopt, 1);
  auto b = MakeJob("b", 0, std::nullopt, 2);
  EXPECT_TRUE(q.TryPush(a));
  EXPECT_TRUE(q.TryPush(b));
  EXPECT_FALSE(q.TryPush(MakeJob("c", 9, std::nullopt, 3)));
  EXPECT_EQ(q.size(), 2u);
  EXPECT_TRUE(q.Remove(a.get()));
  EXPECT_FALSE(q.Remove(a.get()));
  EXPECT_TRUE(q.TryPush(MakeJob("c", 9, std::nullopt, 3)));
  EXPECT_EQ(q.Pop()->id, "c");
  EXPECT_FALSE(q.Idle());  // c is in hand until Done()
  q.Done();
  EXPECT_EQ(q.Pop()->id, "b");
  q.Done();
  EXPECT_TRUE(q.Idle());
}

TEST(ServiceJobQueue, TakeExpiredOnlyPastDeadline) {
  JobQueue q(5);
  q.TryPush(MakeJob("past", 0, -5, 1));
  q.TryPush(MakeJob("future", 0, 60000, 2));
  q.TryPush(MakeJob("none", 0, std::nullopt, 3));
  auto expired = q.TakeExpired(std::chrono::steady_clock::now());
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0]->id, "past");
  EXPECT_EQ(q.size(), 2u);
}

TEST(ServiceJobQueue, CloseWakesBlockedPop) {
  JobQueue q(1);
  std::shared_ptr<Job> got = MakeJob("sentinel", 0, std::nullopt, 0);
  std::thread t([&] { got = q.Pop(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.Close();
  t.join();
  EXPECT_EQ(got, nullptr);
  EXPECT_FALSE(q.TryPush(MakeJob("late", 0, std::nullopt, 1)));
}

TEST(ServiceJobStore, InsertIsFindOrInsert) {
  JobStore s(60, 100);
  auto a = MakeJob("same", 0, std::nullopt, 1);
  auto b = MakeJob("same", 0, std::nullopt, 2);
  EXPECT_EQ(s.Insert(a), a);
  EXPECT_EQ(s.Insert(b), a);
  EXPECT_EQ(s.size(), 1u);
  EXPECT_EQ(s.Find("same"), a);
  EXPECT_EQ(s.Find("other"), nullptr);
}

TEST(ServiceJobStore, PurgesFinishedAfterTtlOnly) {
  JobStore s(1.0, 100);
  auto done = MakeJob("done", 0, std::nullopt, 1);
  auto live = MakeJob("live", 0, std::nullopt, 2);
  auto now = std::chrono::steady_clock::now();
  done->state = JobState::kSucceeded;
  done->finished = now;
  s.Insert(done);
  s.Insert(live);
  EXPECT_EQ(s.Purge(now + std::chrono::milliseconds(500)), 0u);
  EXPECT_EQ(s.Purge(now + std::chrono::seconds(2)), 1u);
  EXPECT_EQ(s.Find("done"), nullptr);
  EXPECT_NE(s.Find("live"), nullptr);  // never purged while not finished
}

TEST(ServiceJobStore, OverflowEvictsOldestFinished) {
  JobStore s(600, 2);
  auto now = std::chrono::steady_clock::now();
  auto old_done = MakeJob("old", 0, std::nullopt, 1);
  old_done->finished = now - std::chrono::seconds(10);
  auto new_done = MakeJob("new", 0, std::nullopt, 2);
  new_done->finished = now;
  s.Insert(old_done);
  s.Insert(new_done);
  s.Insert(MakeJob("third", 0, std::nullopt, 3));
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.Find("old"), nullptr);
  EXPECT_NE(s.Find("new"), nullptr);
}

TEST(ServiceJobStore, ListFiltersAndOrdersNewestFirst) {
  JobStore s(600, 100);
  auto a = MakeJob("a", 0, std::nullopt, 1);
  a->site = "X";
  auto b = MakeJob("b", 0, std::nullopt, 2);
  b->site = "Y";
  auto c = MakeJob("c", 0, std::nullopt, 3);
  c->site = "X";
  c->state = JobState::kFailed;
  s.Insert(a);
  s.Insert(b);
  s.Insert(c);
  auto xs = s.List(std::string("X"), std::nullopt, 10);
  ASSERT_EQ(xs.size(), 2u);
  EXPECT_EQ(xs[0]->id, "c");
  EXPECT_EQ(xs[1]->id, "a");
  auto failed = s.List(std::nullopt, JobState::kFailed, 10);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0]->id, "c");
  EXPECT_EQ(s.List(std::nullopt, std::nullopt, 1).size(), 1u);
}

TEST(ServiceJob, StateNamesRoundTrip) {
  for (const char* n :
       {"queued", "running", "succeeded", "failed", "cancelled", "expired"}) {
    JobState s;
    ASSERT_TRUE(ParseJobState(n, &s)) << n;
    EXPECT_EQ(JobStateName(s), n);
  }
  JobState s;
  EXPECT_FALSE(ParseJobState("done", &s));
}

}  // namespace
}  // namespace vertiplan::service
