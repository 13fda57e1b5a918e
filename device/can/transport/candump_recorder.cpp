#include "device/can/transport/candump_recorder.h"

#include <time.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "device/can/transport/candump_log.h"

namespace hybridarm::device::can {
namespace {

std::size_t checkedCapacity(std::size_t capacity) {
  if (capacity == 0 || (capacity & (capacity - 1)) != 0) {
    throw std::invalid_argument("candump recorder: the ring capacity " + std::to_string(capacity) +
                                " is not a power of two");
  }
  return capacity;
}

}  // namespace

CandumpRecorder::CandumpRecorder(const std::string& path, std::string interface,
                                 CandumpRecorderOptions options)
    : path_(path),
      interface_(std::move(interface)),
      options_(options),
      ring_(checkedCapacity(options.ring_capacity)) {
  CanFrame probe;
  std::array<char, kCandumpLineMax> buf{};
  if (formatCandumpLine(probe, interface_, buf) == 0) {
    throw std::invalid_argument("candump recorder: '" + interface_ +
                                "' is not an interface name (1 to 15 characters, no blanks)");
  }
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("candump recorder: cannot create '" + path +
                             "': " + std::strerror(errno));
  }
  writer_ = std::thread([this] { run(); });
}

CandumpRecorder::~CandumpRecorder() { stop(); }

bool CandumpRecorder::record(const CanFrame& frame) noexcept {
  if (stopping_.load(std::memory_order_relaxed)) return false;
  if (frame.timestamp_ns != 0) return ring_.push(frame);
  CanFrame stamped = frame;
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  stamped.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  return ring_.push(stamped);
}

void CandumpRecorder::stop() {
  if (stopped_.exchange(true)) return;
  {
    const std::lock_guard<std::mutex> lock(wake_mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  drain();  // whatever the producer queued before it saw stopping_
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0 && write_error_.empty()) {
      write_error_ = "closing '" + path_ + "' failed: " + std::strerror(errno);
    }
    file_ = nullptr;
  }
}

void CandumpRecorder::run() {
  std::unique_lock<std::mutex> lock(wake_mutex_);
  while (!stopping_.load()) {
    lock.unlock();
    drain();
    lock.lock();
    // A period, not a wake-up from the producer: record() must make no syscall. Only stop()
    // notifies, to end the wait early.
    wake_.wait_for(lock, options_.drain_period, [this] { return stopping_.load(); });
  }
}

void CandumpRecorder::drain() {
  std::array<CanFrame, 256> batch{};
  std::array<char, kCandumpLineMax + 1> line{};
  for (;;) {
    const std::size_t n = ring_.popBatch(batch);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t len = formatCandumpLine(
          batch[i], interface_, std::span<char, kCandumpLineMax>(line.data(), kCandumpLineMax));
      if (len == 0) {
        unwritable_.store(unwritable_.load(std::memory_order_relaxed) + 1,
                          std::memory_order_relaxed);
        continue;
      }
      line[len] = '\n';
      if (std::fwrite(line.data(), 1, len + 1, file_) != len + 1) {
        if (write_error_.empty()) {
          write_error_ = "writing '" + path_ + "' failed: " + std::strerror(errno);
        }
        continue;
      }
      written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    if (n < batch.size()) break;
  }
  std::fflush(file_);
}

}  // namespace hybridarm::device::can
