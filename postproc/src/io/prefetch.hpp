// Reads frames of a series on a worker thread, a few frames ahead of the consumer, so
// that parsing atom and contact dumps overlaps with each other and with accumulation.
// Memory stays bounded: `depth` frames in flight. Errors are rethrown to the consumer.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace chutepost {

template <class Frame, class Series> class Prefetcher {
public:
  Prefetcher(Series &series, std::size_t depth = 3) : series_(series), free_(depth) {
    for (auto &f : free_) {
      f = std::make_unique<Frame>();
    }
    worker_ = std::thread([this] { run(); });
  }
  ~Prefetcher() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  Prefetcher(const Prefetcher &) = delete;
  Prefetcher &operator=(const Prefetcher &) = delete;

  // The next frame, or null at the end. The frame stays valid until the next call.
  const Frame *next() {
    std::unique_lock<std::mutex> lock(m_);
    if (current_) {
      free_.push_back(std::move(current_));
      cv_.notify_all();
    }
    cv_.wait(lock, [this] { return !ready_.empty() || done_; });
    if (ready_.empty()) {
      if (error_) {
        std::rethrow_exception(error_);
      }
      return nullptr;
    }
    current_ = std::move(ready_.front());
    ready_.pop_front();
    return current_.get();
  }

  // Progress of the worker (for display only).
  std::uint64_t bytes_done() const { return bytes_; }
  std::size_t files_done() const { return files_; }

private:
  void run() {
    try {
      for (;;) {
        std::unique_ptr<Frame> slot;
        {
          std::unique_lock<std::mutex> lock(m_);
          cv_.wait(lock, [this] { return !free_.empty() || stop_; });
          if (stop_) {
            break;
          }
          slot = std::move(free_.back());
          free_.pop_back();
        }
        const bool got = series_.next(*slot); // outside the lock: the slow part
        bytes_ = series_.bytes_done();
        files_ = series_.files_done();
        std::lock_guard<std::mutex> lock(m_);
        if (!got) {
          break;
        }
        ready_.push_back(std::move(slot));
        cv_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(m_);
      error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
    cv_.notify_all();
  }

  Series &series_;
  std::vector<std::unique_ptr<Frame>> free_;
  std::deque<std::unique_ptr<Frame>> ready_;
  std::unique_ptr<Frame> current_;
  std::mutex m_;
  std::condition_variable cv_;
  std::exception_ptr error_;
  bool stop_ = false, done_ = false;
  std::atomic<std::uint64_t> bytes_{0};
  std::atomic<std::size_t> files_{0};
  std::thread worker_;
};

} // namespace chutepost
