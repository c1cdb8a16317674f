#include "engine/cli/mpi_sweep.h"

#include <cstdlib>
#include <string>

namespace isoring::cli {

int mpi_launch_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return std::getenv("PMIX_RANK") ? -1 : 0;
}

int mpi_launch_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

}  // namespace isoring::cli

#if ISORING_HAVE_MPI

#include "engine/json_dump.h"
#include "engine/sha256.h"
#include "engine/sweep_batches.h"
#include "engine/sweep_folder.h"

#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace isoring::cli {

namespace {

using namespace isoring::engine;
using Clock = std::chrono::steady_clock;

// Message tags. Every message is a JSON text (possibly empty).
enum Tag : int {
  kSetup = 1,  // 0 -> w: {"ok", "error", "arguments", "out_dir", "fingerprint"}
  kReady,      // w -> 0: {"host", "error"}
  kAsk,        // w -> 0: the rank wants a batch
  kBatch,      // 0 -> w: {"group", "points"}; no points: nothing left, leave
  kRow,        // w -> 0: a finished point's row
  kBatchDone,  // w -> 0: {"computed", "reused", "seconds"}
  kStop,       // 0 -> w: stop now (a signal, --fail-fast)
  kBye,        // w -> 0: leaving
  kHeartbeat,  // both ways, once a second
};

constexpr auto kHeartbeatEvery = std::chrono::seconds(1);

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

// What every rank must agree on: the points, by id, in order.
std::string plan_fingerprint(const SweepPlan& plan) {
  std::string ids;
  for (const auto& p : plan.points) ids += p.id + "\n";
  return sha256_hex(ids);
}

// Non-blocking sends, kept until they complete, so two ranks sending to each other never wait on each
// other; a send to a rank that is gone fails without stopping this one (MPI_ERRORS_RETURN).
class Outbox {
 public:
  void send(int to, Tag tag, std::string text) {
    auto& m = pending_.emplace_back();
    m.text = std::move(text);
    if (MPI_Isend(m.text.data(), static_cast<int>(m.text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD, &m.request) !=
        MPI_SUCCESS)
      pending_.pop_back();
  }
  void send(int to, Tag tag, const nlohmann::json& j) { send(to, tag, dump_json(j)); }
  // Forgets the sends that completed (or failed).
  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      if (MPI_Test(&it->request, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS || done)
        it = pending_.erase(it);
      else
        ++it;
    }
  }
  // Waits up to `limit` for what is pending; what a dead rank never took is cancelled.
  void drain(std::chrono::seconds limit) {
    const auto until = Clock::now() + limit;
    while (!pending_.empty() && Clock::now() < until) {
      progress();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (auto& m : pending_) {
      MPI_Cancel(&m.request);
      MPI_Request_free(&m.request);
    }
    pending_.clear();
  }

 private:
  struct Message {
    std::string text;
    MPI_Request request;
  };
  std::list<Message> pending_;  // a list: the buffers must not move while MPI holds them
};

struct Message {
  int from = 0;
  int tag = 0;
  std::string text;
};

// The next message from anyone, if one has arrived.
std::optional<Message> poll() {
  int flag = 0;
  MPI_Status status;
  if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status) != MPI_SUCCESS || !flag)
    return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<size_t>(count), '\0')};
  if (MPI_Recv(m.text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
      MPI_SUCCESS)
    return std::nullopt;
  return m;
}

nlohmann::json parse(const Message& m) {
  return m.text.empty() ? nlohmann::json::object() : nlohmann::json::parse(m.text);
}

// Runs batches on a thread of its own while the caller's thread does the messaging.
class BatchThread {
 public:
  // `run` runs one batch and returns its stats.
  void start(std::function<BatchStats()> run) {
    done_ = false;
    started_ = Clock::now();
    thread_ = std::thread([this, run = std::move(run)] {
      try {
        stats_ = run();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
      done_ = true;
    });
  }
  bool running() const { return thread_.joinable(); }
  bool finished() const { return thread_.joinable() && done_.load(); }
  // Joins the finished thread: its stats and wall time; throws what the batch threw.
  std::pair<BatchStats, double> join() {
    thread_.join();
    if (!error_.empty()) throw std::runtime_error(std::exchange(error_, ""));
    return {stats_, std::chrono::duration<double>(Clock::now() - started_).count()};
  }

 private:
  std::thread thread_;
  std::atomic<bool> done_{false};
  BatchStats stats_;
  std::string error_;
  Clock::time_point started_;
};

// Rank 0's view of one other rank.
struct Peer {
  enum class State { starting, ready, leaving, gone, dead } state = State::starting;
  Clock::time_point last_heard = Clock::now();
  std::optional<SweepBatch> batch;  // the batch it runs
  std::set<int> rows_of_batch;      // its points that have a row
  bool asking = false;              // waits for a batch while others may still give one back
};

}  // namespace

MpiWorld::MpiWorld() {
  int provided = 0;
  // Only the thread that calls MPI_Init calls MPI; the batches run on others.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  if (finalize_) MPI_Finalize();
}

void MpiWorld::release(int exit_code) {
  if (rank_ != 0 || size_ == 1 || released_) return;
  Outbox out;
  for (int r = 1; r < size_; ++r) out.send(r, kSetup, nlohmann::json{{"ok", false}, {"exit_code", exit_code}});
  out.drain(std::chrono::seconds(10));
  released_ = true;
}

SweepSummary run_sweep_on_ranks(MpiWorld& world, const SweepPlan& plan, const SweepOptions& options,
                                double rank_timeout) {
  Log quiet(false);
  Log& log = options.log ? *options.log : quiet;
  const auto t0 = Clock::now();
  SweepSummary summary;
  summary.points = static_cast<int>(plan.points.size());
  Outbox out;
  const int size = world.size();
  std::optional<SweepFolder> folder_holder;
  try {
    folder_holder.emplace(plan, options, summary);
  } catch (const std::exception&) {
    world.release(1);
    throw;
  }
  SweepFolder& folder = *folder_holder;
  const std::vector<int> todo = folder.todo();
  summary.one_process_computations = distinct_computations(plan, todo, options);
  std::vector<SweepBatch> planned = plan_batches(plan, todo, options, size);
  log.info(
      "sweep: {} points ({} finished before, {} failed before and run again) over {} ranks in {} batches; one "
      "process would make {} node computations",
      plan.points.size(), summary.resumed, summary.retried, size, planned.size(), summary.one_process_computations);
  BatchDispatcher dispatcher(std::move(planned), size);
  const nlohmann::json setup{{"ok", true},
                             {"arguments", options.arguments},
                             {"out_dir", options.out_dir.string()},
                             {"fingerprint", plan_fingerprint(plan)}};
  for (int r = 1; r < size; ++r) out.send(r, kSetup, setup);
  world.mark_released();

  std::vector<Peer> peers(size);
  summary.ranks.resize(size);
  for (int r = 0; r < size; ++r) summary.ranks[r].rank = r;
  summary.ranks[0].host = host_name();
  std::atomic<bool> halt{false};
  std::atomic<int> busy_elsewhere{0};  // batches out on other ranks, which a death may give back
  std::mutex share_mutex;              // guards summary.ranks[0] against the local batches

  // Rank 0 runs batches too, on a thread of its own, while this thread answers the other ranks.
  std::atomic<bool> local_done{false};
  std::thread local([&] {
    KeptOutputs kept;
    try {
      while (!halt.load()) {
        std::optional<SweepBatch> batch = dispatcher.next(0);
        if (!batch) {
          if (busy_elsewhere.load() == 0) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
          continue;
        }
        const auto start = Clock::now();
        const BatchStats stats = run_points(
            plan, batch->points, options, log, halt,
            [&](nlohmann::json row) {
              folder.add_row(std::move(row));
              std::lock_guard lock(share_mutex);
              ++summary.ranks[0].points;
            },
            &kept);
        std::lock_guard lock(share_mutex);
        RankShare& share = summary.ranks[0];
        ++share.batches;
        share.computed += stats.computed;
        share.reused += stats.reused;
        share.seconds += std::chrono::duration<double>(Clock::now() - start).count();
      }
    } catch (const std::exception& e) {
      log.line(fmt::format("sweep: rank 0's batch failed: {}", e.what()));
      halt.store(true);
    }
    local_done.store(true);
  });

  bool stop_sent = false;
  auto live = [&](int r) { return peers[r].state != Peer::State::gone && peers[r].state != Peer::State::dead; };
  auto hand_out = [&](int r) {
    Peer& peer = peers[r];
    std::optional<SweepBatch> batch = halt.load() ? std::nullopt : dispatcher.next(r);
    if (!batch && !halt.load() && busy_elsewhere.load() > 0) {
      peer.asking = true;  // a rank that dies may give its points back
      return;
    }
    peer.asking = false;
    if (!batch) {
      out.send(r, kBatch, nlohmann::json{{"points", nlohmann::json::array()}});
      peer.state = Peer::State::leaving;
      return;
    }
    out.send(r, kBatch, nlohmann::json{{"group", batch->group}, {"points", batch->points}});
    peer.batch = std::move(batch);
    peer.rows_of_batch.clear();
    ++busy_elsewhere;
    ++summary.ranks[r].batches;
  };
  auto end_batch = [&](int r, bool give_back) {
    Peer& peer = peers[r];
    if (!peer.batch) return;
    if (give_back) {
      SweepBatch rest{peer.batch->group, {}};
      for (int p : peer.batch->points)
        if (!peer.rows_of_batch.count(p)) rest.points.push_back(p);
      if (!rest.points.empty()) dispatcher.give_back(std::move(rest));
    }
    peer.batch.reset();
    --busy_elsewhere;
  };

  auto next_heartbeat = Clock::now();
  auto next_progress =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_every));
  std::optional<Clock::time_point> stopping_since;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rank_timeout));
  while (true) {
    if (options.stop && options.stop->load()) halt.store(true);
    if (halt.load() && !stop_sent) {
      for (int r = 1; r < size; ++r)
        if (live(r)) out.send(r, kStop, std::string());
      stop_sent = true;
      stopping_since = Clock::now();
    }
    bool quiet_now = true;
    while (auto m = poll()) {
      quiet_now = false;
      const int r = m->from;
      Peer& peer = peers[r];
      if (!live(r)) continue;  // a rank taken for dead that speaks again is not trusted with points
      peer.last_heard = Clock::now();
      try {
        switch (m->tag) {
          case kReady: {
            const nlohmann::json j = parse(*m);
            summary.ranks[r].host = j.value("host", "");
            if (const std::string error = j.value("error", ""); !error.empty()) {
              std::cerr << fmt::format("isoring: error: rank {} ({}): {}\n", r, summary.ranks[r].host, error);
              if (summary.first_error.empty()) summary.first_error = fmt::format("rank {}: {}", r, error);
              peer.state = Peer::State::gone;
              halt.store(true);
            } else {
              peer.state = Peer::State::ready;
            }
            break;
          }
          case kAsk:
            hand_out(r);
            break;
          case kRow: {
            nlohmann::json row = parse(*m);
            peer.rows_of_batch.insert(row["point"].get<int>());
            if (options.fail_fast && row["status"] != "ok") halt.store(true);
            ++summary.ranks[r].points;
            folder.add_row(std::move(row));
            break;
          }
          case kBatchDone: {
            const nlohmann::json j = parse(*m);
            summary.ranks[r].computed += j.value("computed", 0);
            summary.ranks[r].reused += j.value("reused", 0);
            summary.ranks[r].seconds += j.value("seconds", 0.0);
            end_batch(r, false);
            break;
          }
          case kBye:  // after its last row: what it did not finish goes to the others
            end_batch(r, true);
            peer.state = Peer::State::gone;
            break;
          default:
            break;  // heartbeats
        }
      } catch (const std::exception& e) {
        log.line(fmt::format("sweep: a garbled message from rank {}: {}", r, e.what()));
      }
    }
    out.progress();
    const auto now = Clock::now();
    if (now >= next_heartbeat) {
      for (int r = 1; r < size; ++r)
        if (live(r)) out.send(r, kHeartbeat, std::string());
      next_heartbeat = now + kHeartbeatEvery;
      for (int r = 1; r < size; ++r)
        if (live(r) && now - peers[r].last_heard > timeout) {
          const std::string what =
              fmt::format("rank {} ({}) has been silent for {:.0f} s; taking it for dead{}", r,
                          summary.ranks[r].host.empty() ? "host unknown" : summary.ranks[r].host, rank_timeout,
                          peers[r].batch ? " and handing its points to the others" : "");
          std::cerr << "isoring: warning: " + what + "\n";
          log.line("sweep: " + what);
          end_batch(r, true);
          peers[r].state = Peer::State::dead;
        }
    }
    for (int r = 1; r < size; ++r)
      if (live(r) && peers[r].asking) hand_out(r);
    if (options.progress_every > 0 && now >= next_progress) {
      std::cerr << "isoring: sweep: " + folder.progress() + "\n" << std::flush;
      next_progress +=
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_every));
    }
    bool others_left = true;
    for (int r = 1; r < size; ++r) others_left = others_left && !live(r);
    if (local_done.load() && others_left) break;
    // A stop waits a while for the ranks' last rows, then gives up on those that do not answer. After a
    // signal not long: mpirun passes SIGINT and SIGTERM on to every rank, and kills them a second later.
    const bool signalled = options.stop && options.stop->load();
    const Clock::duration grace =
        signalled ? std::chrono::milliseconds(300) : std::max(timeout, Clock::duration(std::chrono::seconds(10)));
    if (stopping_since && now - *stopping_since > grace && local_done.load()) break;
    if (quiet_now) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  local.join();
  if (options.progress && !todo.empty()) std::cerr << "\n";
  if (options.progress_every > 0) std::cerr << "isoring: sweep: " + folder.progress() + "\n";
  bool lost = false;
  for (int r = 1; r < size; ++r) lost = lost || live(r) || peers[r].state == Peer::State::dead;
  out.drain(std::chrono::seconds(lost ? 1 : 10));

  for (const auto& share : summary.ranks) summary.computed += share.computed, summary.reused += share.reused;
  summary.unfinished = summary.points - summary.resumed - summary.ok - summary.failed;
  summary.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  log.info("sweep: {} node computations over {} ranks, against {} in one process", summary.computed, size,
           summary.one_process_computations);
  folder.finish();
  // MPI_Finalize waits for every rank, and a rank taken for dead may never come: leave without it once
  // everything is written (mpirun then ends the rest).
  if (lost) world.skip_finalize();
  return summary;
}

int serve_sweep(MpiWorld& world, const std::string& file, SweepOptions options, double rank_timeout) {
  const int rank = world.rank();
  Outbox out;
  // Planned while rank 0 plans and checks the inputs; planned again if rank 0 sends other arguments.
  std::optional<SweepPlan> plan;
  try {
    plan = plan_sweep(file, options.arguments);
  } catch (const std::exception&) {
    // rank 0 reports a bad sweep
  }
  // The go from rank 0, which may take a while (it checks every input first).
  nlohmann::json setup;
  while (true) {
    if (options.stop && options.stop->load()) return 1;
    if (auto m = poll()) {
      if (m->tag != kSetup) continue;
      setup = parse(*m);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!setup.value("ok", false)) return setup.value("exit_code", 1);

  // The same sweep as rank 0's: its arguments (a resume's come from sweep.json) and its folder.
  nlohmann::json ready{{"host", host_name()}};
  try {
    const auto arguments = setup["arguments"].get<std::vector<std::string>>();
    if (!plan || arguments != options.arguments) plan = plan_sweep(file, arguments);
    options.arguments = arguments;
    options.out_dir = setup["out_dir"].get<std::string>();
    if (plan_fingerprint(*plan) != setup.value("fingerprint", ""))
      throw std::runtime_error(
          fmt::format("planned other points than rank 0 from {} (another graph file or input "
                      "files on this host?)",
                      file));
    if (options.log) options.log->open_file(options.out_dir / fmt::format("sweep.rank-{}.log", rank));
  } catch (const std::exception& e) {
    ready["error"] = e.what();
  }
  out.send(0, kReady, ready);
  if (ready.contains("error")) {
    out.drain(std::chrono::seconds(10));
    return 1;
  }

  Log quiet(false);
  Log& log = options.log ? *options.log : quiet;
  std::atomic<bool> halt{false};
  std::mutex rows_mutex;
  std::deque<nlohmann::json> rows;  // finished on the batch thread, sent from this one
  KeptOutputs kept;
  BatchThread batch;
  auto last_heard = Clock::now(), next_heartbeat = Clock::now();
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rank_timeout));
  bool asked = false, leaving = false;
  int code = 0;
  auto send_rows = [&] {
    std::lock_guard lock(rows_mutex);
    for (; !rows.empty(); rows.pop_front()) out.send(0, kRow, rows.front());
  };
  while (true) {
    if (options.stop && options.stop->load()) halt.store(true);
    if (batch.finished()) {
      send_rows();
      try {
        const auto [stats, seconds] = batch.join();
        out.send(0, kBatchDone,
                 nlohmann::json{{"computed", stats.computed}, {"reused", stats.reused}, {"seconds", seconds}});
      } catch (const std::exception& e) {
        log.line(fmt::format("sweep: rank {}'s batch failed: {}", rank, e.what()));
        std::cerr << fmt::format("isoring: error: rank {}: {}\n", rank, e.what());
        halt.store(true);
        code = 1;
      }
    }
    if (!batch.running() && (halt.load() || leaving)) break;
    if (!batch.running() && !asked) {
      out.send(0, kAsk, std::string());
      asked = true;
    }
    bool quiet_now = true;
    while (auto m = poll()) {
      quiet_now = false;
      if (m->from != 0) continue;
      last_heard = Clock::now();
      if (m->tag == kStop) halt.store(true);
      if (m->tag != kBatch) continue;
      asked = false;
      const nlohmann::json j = parse(*m);
      std::vector<int> points = j["points"].get<std::vector<int>>();
      if (points.empty() || halt.load()) {
        leaving = true;
        continue;
      }
      for (int p : points)
        if (p < 0 || p >= static_cast<int>(plan->points.size()))
          throw std::runtime_error(fmt::format("rank 0 sent point {}, which the sweep does not have", p));
      batch.start([&, points = std::move(points)] {
        return run_points(
            *plan, points, options, log, halt,
            [&](nlohmann::json row) {
              std::lock_guard lock(rows_mutex);
              rows.push_back(std::move(row));
            },
            &kept);
      });
    }
    send_rows();
    out.progress();
    const auto now = Clock::now();
    if (now >= next_heartbeat) {
      out.send(0, kHeartbeat, std::string());
      next_heartbeat = now + kHeartbeatEvery;
    }
    if (now - last_heard > timeout) {
      std::cerr << fmt::format("isoring: error: rank {}: rank 0 has been silent for {:.0f} s; stopping\n", rank,
                               rank_timeout);
      halt.store(true);
      if (batch.running()) batch.join();
      std::cerr.flush();
      std::_Exit(1);  // MPI_Finalize would wait for rank 0
    }
    if (quiet_now) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  send_rows();
  out.send(0, kBye, std::string());
  out.drain(std::chrono::seconds(10));
  return halt.load() && code == 0 ? 1 : code;
}

}  // namespace isoring::cli

#endif  // ISORING_HAVE_MPI
