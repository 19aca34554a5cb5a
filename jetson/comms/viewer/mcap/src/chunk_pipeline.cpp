#include "chunk_pipeline.hpp"

#include <utility>

namespace cyclops::comms::viewer::mcap_detail {

ChunkPipeline::ChunkPipeline(McapOutput& output, bool background, std::size_t chunk_reserve_bytes)
    : output_(output), chunk_reserve_bytes_(chunk_reserve_bytes) {
  if (background) {
    worker_ = std::thread([this] { WorkerLoop(); });
  }
}

ChunkPipeline::~ChunkPipeline() {
  Drain();
}

std::unique_ptr<ChunkBuilder> ChunkPipeline::TakeEmptyChunk() {
  {
    const std::lock_guard lock(mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<ChunkBuilder> chunk = std::move(pool_.back());
      pool_.pop_back();
      return chunk;
    }
  }
  return std::make_unique<ChunkBuilder>(chunk_reserve_bytes_);
}

void ChunkPipeline::SubmitChunk(std::unique_ptr<ChunkBuilder> chunk) {
  Job job;
  job.chunk = std::move(chunk);
  Submit(std::move(job));
}

void ChunkPipeline::SubmitRecords(Bytes records) {
  Job job;
  job.records = std::move(records);
  Submit(std::move(job));
}

void ChunkPipeline::SubmitMetadata(Bytes record, std::string name) {
  Job job;
  job.records = std::move(record);
  job.metadata = true;
  job.metadata_name = std::move(name);
  Submit(std::move(job));
}

void ChunkPipeline::Submit(Job job) {
  if (!worker_.joinable()) {
    Run(job);
    return;
  }
  std::unique_lock lock(mutex_);
  if (job.chunk) {
    space_free_.wait(lock, [this] { return pending_chunks_ < kMaxPendingChunks; });
    ++pending_chunks_;
  }
  queue_.push_back(std::move(job));
  lock.unlock();
  work_ready_.notify_one();
}

void ChunkPipeline::Run(Job& job) {
  if (job.chunk) {
    output_.WriteChunk(*job.chunk);
    job.chunk->Clear();
    const std::lock_guard lock(mutex_);
    pool_.push_back(std::move(job.chunk));
  } else if (job.metadata) {
    output_.WriteMetadata(job.records, job.metadata_name);
  } else {
    output_.WriteRecords(job.records);
  }
}

void ChunkPipeline::WorkerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) {
      return;  // stopping, and everything is written
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    const bool was_chunk = job.chunk != nullptr;
    Run(job);
    lock.lock();
    if (was_chunk) {
      --pending_chunks_;
      space_free_.notify_one();
    }
  }
}

void ChunkPipeline::Drain() {
  if (!worker_.joinable()) {
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_one();
  worker_.join();
}

}  // namespace cyclops::comms::viewer::mcap_detail
