// run_dag and its critical-path priorities: each node once, after its producers; failures cancel the
// rest; the start of the longest chain to a sink is picked first when one thread has a choice.
#include "engine/dag_run.h"
#include "engine/topo_order.h"

#include <doctest/doctest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <vector>

using isoring::engine::chain_priorities;
using isoring::engine::run_dag;
using isoring::engine::topological_order;

TEST_CASE("topological_order: producers first, smallest ready index first, and one cycle named when there is one") {
  // 0 <- 2, 1 <- 0 and 2 (twice), 3 alone: 2, then 0, then 1; 3 is ready from the start.
  auto t = topological_order({{2}, {0, 2, 2}, {}, {}});
  CHECK(t.cycle.empty());
  CHECK(t.order == std::vector<int>{2, 0, 1, 3});
  // Already in order: kept.
  CHECK(topological_order({{}, {0}, {1}, {0, 2}}).order == std::vector<int>{0, 1, 2, 3});
  // 1 -> 2 -> 3 -> 1 (each a producer of the next), with 0 before it and 4 behind it.
  const std::vector<std::vector<int>> ring = {{}, {0, 3}, {1}, {2}, {3}};
  t = topological_order(ring);
  CHECK(t.order == std::vector<int>{0});
  REQUIRE(t.cycle.size() == 3);
  for (size_t k = 0; k < t.cycle.size(); ++k) {
    const auto& consumer_producers = ring[t.cycle[(k + 1) % 3]];
    CHECK(std::count(consumer_producers.begin(), consumer_producers.end(), t.cycle[k]) == 1);
  }
  // A node its own producer.
  CHECK(topological_order({{0}}).cycle == std::vector<int>{0});
}

TEST_CASE("chain_priorities: the nodes on the longest chain down to a sink, 1 for a sink") {
  // 0 -> 1 -> 2 -> 3, 4 -> 3, 5 alone; 2 reads 1 twice (two ports of one producer).
  const std::vector<std::vector<int>> producers = {{}, {0}, {1, 1}, {2, 4}, {}, {}};
  CHECK(chain_priorities(producers) == std::vector<unsigned>{4, 3, 2, 1, 2, 1});
  // A diamond: the longer branch decides.
  CHECK(chain_priorities({{}, {0}, {1}, {0, 2}}) == std::vector<unsigned>{4, 3, 2, 1});
  CHECK(chain_priorities({}).empty());
  // A cycle (which the loader refuses) does not hang: its nodes get 1.
  CHECK(chain_priorities({{1}, {0}, {}}) == std::vector<unsigned>{1, 1, 1});
}

TEST_CASE("chain_priorities: a weighted node counts as that many steps of its chain") {
  // 0 -> 1 -> 2 -> 3 -> 4 and 5 -> 4: unweighted, 5 goes after 0, 1 and 2; weighing 4 it goes first.
  const std::vector<std::vector<int>> producers = {{}, {0}, {1}, {2}, {3, 5}, {}};
  CHECK(chain_priorities(producers) == std::vector<unsigned>{5, 4, 3, 2, 1, 2});
  CHECK(chain_priorities(producers, {1, 1, 1, 1, 1, 5}) == std::vector<unsigned>{5, 4, 3, 2, 1, 6});
  // The weights of a node's chain add up: 0 weighs 2 and its consumer 1 weighs 3.
  CHECK(chain_priorities({{}, {0}}, {2, 3}) == std::vector<unsigned>{5, 3});
  CHECK_THROWS_AS(chain_priorities(producers, {1, 2}), std::invalid_argument);
}

TEST_CASE("run_dag: every node once, each after all of its producers") {
  const std::vector<std::vector<int>> producers = {{}, {}, {0, 1}, {2}, {0}, {3, 4, 4}};
  std::vector<std::atomic<int>> runs(producers.size());
  std::vector<std::atomic<int>> finished(producers.size());
  std::atomic<int> violations{0};
  for (int repeat = 0; repeat < 20; ++repeat) {
    for (auto& f : finished) f = 0;
    run_dag(producers, [&](size_t i) {
      for (int p : producers[i])
        if (!finished[static_cast<size_t>(p)]) ++violations;
      ++runs[i];
      finished[i] = 1;
    });
  }
  CHECK(violations == 0);
  for (auto& r : runs) CHECK(r == 20);
}

TEST_CASE("run_dag: a throwing node stops its consumers and the error reaches the caller") {
  const std::vector<std::vector<int>> producers = {{}, {0}, {1}};
  std::vector<int> ran(3, 0);
  CHECK_THROWS_WITH_AS(run_dag(producers,
                               [&](size_t i) {
                                 ran[i] = 1;
                                 if (i == 1) throw std::runtime_error("node 1 failed");
                               }),
                       "node 1 failed", std::runtime_error);
  CHECK(ran == std::vector<int>{1, 1, 0});
}

TEST_CASE("run_dag: a throwing node also stops independent nodes that have not started") {
  // One thread: 0 (the head of the longest chain) runs first and throws; 3, a separate source that was
  // ready all along, must then never run.
  const std::vector<std::vector<int>> producers = {{}, {0}, {1}, {}};
  std::vector<int> ran(4, 0);
  tbb::task_arena one(1);
  one.execute([&] {
    CHECK_THROWS_AS(run_dag(
                        producers,
                        [&](size_t i) {
                          ran[i] = 1;
                          if (i == 0) throw std::runtime_error("node 0 failed");
                        },
                        chain_priorities(producers)),
                    std::runtime_error);
  });
  CHECK(ran == std::vector<int>{1, 0, 0, 0});
}

TEST_CASE("run_dag refuses producers outside the graph and cycles, before running anything") {
  int ran = 0;
  auto count = [&](size_t) { ++ran; };
  CHECK_THROWS_AS(run_dag({{}, {5}}, count), std::invalid_argument);
  CHECK_THROWS_AS(run_dag({{}, {-1}}, count), std::invalid_argument);
  CHECK_THROWS_AS(run_dag({{0}}, count), std::invalid_argument);
  CHECK_THROWS_AS(run_dag({{}, {2}, {1}}, count), std::invalid_argument);
  CHECK_THROWS_AS(run_dag({{}, {0}}, count, {1}), std::invalid_argument);
  CHECK(ran == 0);
  run_dag({}, count);
  CHECK(ran == 0);
}

TEST_CASE("run_dag: with one thread, the longer chain goes first") {
  // 0 -> 2 -> 3 is the long chain; 1 is a lone sink put in after 0. Spawned without priorities, the
  // last source put in would run first (oneTBB runs its own spawns last-in first-out). Nodes of equal
  // priority (1 and 3) may go in either order.
  const std::vector<std::vector<int>> producers = {{}, {}, {0}, {2}};
  std::vector<size_t> order;
  std::mutex mutex;
  tbb::task_arena one(1);
  one.execute([&] {
    run_dag(
        producers,
        [&](size_t i) {
          std::lock_guard lock(mutex);
          order.push_back(i);
        },
        chain_priorities(producers));
  });
  REQUIRE(order.size() == 4);
  CHECK(order[0] == 0);
  CHECK(order[1] == 2);
}
