#pragma once
// Ranks as threads of one test (issue 16): a block::Communicator per thread, so that the
// collective steps of a run from the file (code_ranges, gather_rank_share) can be checked
// rank by rank without MPI. Each operation is a rendezvous of all ranks: every rank posts
// its part, a barrier, every rank takes what is its, a barrier. Operations the tests do not
// use throw instead of acting as one process would.

#include <barrier>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "block/communicator.h"

namespace mrfmesh::test_ranks {

class ThreadRanks {
 public:
  explicit ThreadRanks(int ranks) : ranks_(ranks), sync_(ranks), ints_(ranks), doubles_(ranks), texts_(ranks) {}

  class Rank : public block::Communicator {
   public:
    Rank(ThreadRanks& all, int rank) : all_(all), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return all_.ranks_; }
    void exchange(const std::vector<std::vector<int>>& out, std::vector<std::vector<int>>& in) override {
      all_.swap(all_.ints_, rank_, out, in);
    }
    void exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in) override {
      all_.swap(all_.doubles_, rank_, out, in);
    }
    void sum(std::vector<long long>& x) override {
      std::vector<std::vector<double>> in;
      all_.swap(all_.doubles_, rank_, std::vector<std::vector<double>>(size(), std::vector<double>(x.begin(), x.end())), in);
      for (size_t i = 0; i < x.size(); ++i) {
        long long s = 0;
        for (const auto& part : in) s += static_cast<long long>(part[i]);
        x[i] = s;
      }
    }
    void max(std::vector<double>& x) override {
      std::vector<std::vector<double>> in;
      all_.swap(all_.doubles_, rank_, std::vector<std::vector<double>>(size(), x), in);
      for (const auto& part : in)
        for (size_t i = 0; i < x.size(); ++i) x[i] = std::max(x[i], part[i]);
    }
    void agree(std::string& error) override {
      all_.texts_[rank_] = error;
      all_.sync_.arrive_and_wait();
      error.clear();
      for (const std::string& e : all_.texts_)
        if (!e.empty()) {
          error = e;
          break;
        }
      all_.sync_.arrive_and_wait();
    }
    void sum(util::ExactSum&) override { unused(); }
    void gather(std::vector<double>&) override { unused(); }
    void max(std::vector<int>&) override { unused(); }
    void share_rows(std::vector<int>&, std::vector<double>&) override { unused(); }
    void broadcast(std::string&) override { unused(); }

   private:
    [[noreturn]] static void unused() { throw std::logic_error("not in the test's ranks (thread_ranks.h)"); }
    ThreadRanks& all_;
    int rank_;
  };

  /// body(rank) on every rank, each in its own thread; returns when all are done. An
  /// exception in a rank ends the test process (the others would wait for it).
  void run(const std::function<void(Rank&)>& body) {
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks_; ++r)
      threads.emplace_back([this, r, &body] {
        Rank rank(*this, r);
        body(rank);
      });
    for (std::thread& t : threads) t.join();
  }

 private:
  template <class T>
  void swap(std::vector<std::vector<std::vector<T>>>& box, int me, const std::vector<std::vector<T>>& out,
            std::vector<std::vector<T>>& in) {
    box[me] = out;
    sync_.arrive_and_wait();
    in.assign(ranks_, {});
    for (int q = 0; q < ranks_; ++q) in[q] = box[q][me];
    sync_.arrive_and_wait();
  }

  int ranks_;
  std::barrier<> sync_;
  std::vector<std::vector<std::vector<int>>> ints_;
  std::vector<std::vector<std::vector<double>>> doubles_;
  std::vector<std::string> texts_;
};

}  // namespace mrfmesh::test_ranks
