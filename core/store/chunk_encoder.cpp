#include "core/store/chunk_encoder.h"

#include "core/store/thread_cpu.h"

namespace hybridarm::core {

struct ChunkEncoder::Helper {
  ColumnEncoder encoder;
  std::thread thread;
  std::atomic<std::int64_t> cpu_time_ns{0};
};

ChunkEncoder::ChunkEncoder(std::size_t threads) {
  const std::size_t helpers = threads > 1 ? threads - 1 : 0;
  try {
    for (std::size_t i = 0; i < helpers; ++i) {
      helpers_.push_back(std::make_unique<Helper>());
      Helper& h = *helpers_.back();
      h.thread = std::thread([this, &h] { helperMain(h); });
    }
  } catch (...) {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    job_ready_.notify_all();
    for (auto& h : helpers_) {
      if (h->thread.joinable()) h->thread.join();
    }
    throw;
  }
}

ChunkEncoder::~ChunkEncoder() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  job_ready_.notify_all();
  for (auto& h : helpers_) h->thread.join();
}

std::int64_t ChunkEncoder::helperCpuTimeNs() const noexcept {
  std::int64_t total = 0;
  for (const auto& h : helpers_) total += h->cpu_time_ns.load();
  return total;
}

std::exception_ptr ChunkEncoder::work(ColumnEncoder& encoder) noexcept {
  std::exception_ptr error;
  const std::size_t columns = out_->columns.size();
  for (;;) {
    const std::size_t c = next_column_.fetch_add(1);
    if (c >= columns) break;
    try {
      // Each column is one thread's alone in a job, its grid step too; the job's hand-over under
      // mutex_ orders one job's writes before the next job's reads.
      encodeChunkColumn(*buffer_, c, from_, to_, encoder, out_->columns[c], &grid_steps_[c]);
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  return error;
}

void ChunkEncoder::helperMain(Helper& helper) noexcept {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    job_ready_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    lock.unlock();
    std::exception_ptr error = work(helper.encoder);
    helper.cpu_time_ns.store(threadCpuNs());
    lock.lock();
    if (error && !error_) error_ = error;
    if (--busy_helpers_ == 0) job_done_.notify_one();
  }
}

void ChunkEncoder::post(const ChunkBuffer& buffer, std::size_t from, std::size_t to,
                        EncodedChunk& out, bool parallel) {
  beginEncodedChunk(buffer, from, to, out);
  if (grid_steps_.size() != out.columns.size()) grid_steps_.assign(out.columns.size(), 0.0);
  {
    std::lock_guard lock(mutex_);
    buffer_ = &buffer;
    out_ = &out;
    from_ = from;
    to_ = to;
    next_column_.store(0);
    error_ = nullptr;
    if (parallel) {
      busy_helpers_ = helpers_.size();
      ++generation_;
    }
  }
  if (parallel) job_ready_.notify_all();
}

void ChunkEncoder::start(const ChunkBuffer& buffer, EncodedChunk& out) {
  wait();
  if (helpers_.empty()) {
    encode(buffer, out);
    return;
  }
  post(buffer, 0, buffer.size(), out, true);
  started_ = true;
}

void ChunkEncoder::wait() {
  if (!started_) return;
  started_ = false;
  std::exception_ptr error = work(encoder_);
  std::unique_lock lock(mutex_);
  job_done_.wait(lock, [&] { return busy_helpers_ == 0; });
  if (!error) error = error_;
  lock.unlock();
  if (error) std::rethrow_exception(error);
}

void ChunkEncoder::encode(const ChunkBuffer& buffer, std::size_t from, std::size_t to,
                          EncodedChunk& out) {
  wait();
  const bool parallel = !helpers_.empty() && to - from >= kMinParallelSamples;
  post(buffer, from, to, out, parallel);
  started_ = parallel;
  if (parallel) {
    wait();
    return;
  }
  if (std::exception_ptr error = work(encoder_)) std::rethrow_exception(error);
}

}  // namespace hybridarm::core
